"""pysph_front.cases: case files, and the particles they describe.

Layer 2 of 7 (core < cases < analysis < plots < run < validation < cli):
from a TOML file to validated tables and particle arrays; imports only core
(libsph's keys, to check a case before any simulation exists).

    case            finding, reading and checking case files (Case,
                    read_case, peek, run_settings)
    schema          the tables and keys a case may hold, with their types
    param_groups    libsph's parameters grouped by the table they belong in
    particles       a case's [particles] table -> positions, velocities,
                    masses, temperatures
    lattice, shapes the lattices and the shapes cut from them
    velocity        initial velocity fields
    profiles        initial temperature profiles
    particle_files  particles read from CSV, HDF5 or a libsph snapshot

The packaged case files (the repository's cases/*.toml) are installed into
this folder too (meson.build here), so `sph run drop2d` finds them from any
folder; case.PACKAGE_CASES points here.  Building a Simulation from a case
is run.load's (``pysph_front.load_case``): the Simulation's run() needs the
layers above this one.
"""
