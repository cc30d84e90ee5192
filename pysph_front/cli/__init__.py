"""pysph_front.cli: the ``sph`` command (also ``python -m pysph_front``).

Layer 7 of 7 (core < cases < analysis < plots < run < validation < cli):
the top; imports any layer below.

    main          the argument parser and the commands (run, list, info,
                  plot, report)
    report        `sph report`: every validation, written as report/README.md
    case_show     `sph run --dry-run`: each value of a case and its source
    snapshot_info `sph info`: what a snapshot holds

``pysph_front.cli:main`` is the ``sph`` entry point (pyproject.toml).
"""
from .main import COMMANDS, build_parser, main

__all__ = ["COMMANDS", "build_parser", "main"]
