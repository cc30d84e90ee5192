"""pysph_front.run: a Simulation that runs, and what a run writes.

Layer 5 of 7 (core < cases < analysis < plots < run < validation < cli):
imports every layer below it.

    simulation   Simulation (``pysph_front.Simulation``): core's
                 SimulationBase with run()
    load         load_case: a case file (and overrides) -> Simulation
    runner       the run loop: chunks, snapshots, history, progress, plots,
                 summary, Ctrl-C
    progress     the progress bar, or log lines off a terminal
    summary      the end-of-run summary (summary.json and printed lines,
                 with analysis.analytic's comparison for the classic cases)
    run_folder   which files make up a run in a folder (never mixing or
                 losing one)
    restart      matching a snapshot with the case it is restarted from
"""
