"""pysph_front.core: libsph itself, as Python.

Layer 1 of 7 (core < cases < analysis < plots < run < validation < cli):
everything here talks to the compiled extension (pysph_front._libsph, built
from _libsph.cdef) or to the values it hands back, and imports nothing else
of pysph_front.

    _native       the cffi module, loaded once, with the header/library
                  version check
    errors        libsph's status codes as SphError subclasses; c_words
                  turns C function names in messages into the Python calls
    tables        the registries: kernels, EOS, fields, kernel values, the
                  van der Waals binodal
    keys          parameter and option keys with bounds, defaults and flags,
                  without a simulation (what case files are checked against)
    user_tables   kernels and EOS written in Python (register_kernel,
                  register_eos)
    simulation    SimulationBase: one sph_sim (set-up, stepping, fields,
                  diagnostics, snapshots); pysph_front.Simulation adds run()
    snapshots     a run's HDF5 snapshot series and its XDMF index
    history       the diagnostics of a run, row by row (history.csv)
    run_checks    the checks of values that say how long and how a run goes
    versions      what `sph --version` prints
"""
