# The pytest suites (suite 'python'; long ones in 'slow'), one meson test per
# file.  They import pysph_front from the build tree (build/pysph_front: the
# extension plus copies of the .py files and the cases), so a plain
# `meson setup build && meson test -C build` needs no install.  pytest exits
# 5 when it collects no test, which meson counts as a failure.
pytest_env = environment()
pytest_env.set('PYTHONPATH', meson.project_build_root())
pytest_env.set('MPLBACKEND', 'Agg')
pytest_env.set('SPH_SOURCE_ROOT', meson.project_source_root())
pytest_args = ['-m', 'pytest', '-q', '-rfEs', '-p', 'no:cacheprovider']

python_tests = {
  'cdef': 'test_cdef.py',
  'lattice': 'test_lattice.py',
  'analysis': 'test_analysis.py',
  'tables': 'test_tables.py',
  'api': 'test_api.py',
  'errors': 'test_errors.py',
  'case': 'test_case.py',
  'cli': 'test_cli.py',
  'packaging': 'test_packaging.py',
  'faults': 'test_faults.py',              # issue 7
  'fuzz_case': 'test_fuzz_case.py',        # issue 7: tests/fuzz/corpus/case replayed
  'run_safety': 'test_run_safety.py',      # issue 11: no run lost or mixed
  'particle_files': 'test_particle_files.py',   # issue 11: [particles] shape = "file"
  'cli_values': 'test_cli_values.py',      # issue 11: bad values are clear errors, exit 2
  'progress': 'test_progress.py',          # issue 11: progress bar or log lines
  'fuzz_cli': 'test_fuzz_cli.py',          # issue 11: tests/fuzz/corpus/cli replayed
  'plots': 'test_plots.py',                # issue 11: plot sets with the analytic answers, movie
  'import_layers': 'test_import_layers.py', # issue 12: no import loop, layers import downward
  'readme_python': 'test_readme_python.py', # issue 12: the README's Python examples run as written
  'keys': 'test_keys.py',                  # issue 12: key tables without a simulation
  'sweep': 'test_sweep.py',                # issue 15: sph sweep (pool, resume, Slurm, Dask)
  'collision_regime': 'test_collision_regime.py',  # issue 15: regime classifier, Ashgriz & Poo
  'walls': 'test_walls.py',                # issue 16: wall particles, the Adami boundary
  'energy_form': 'test_energy_form.py',    # the split of the pair work (method §2.6)
  'shifting': 'test_shifting.py',          # issue 16: particle shifting, the free surface
  'hvar': 'test_hvar.py',                  # issue 16: a smoothing length per particle
  'stress_field': 'test_stress_field.py',  # issue 15: option stress, fields stress, virial_pressure
  'initial_density': 'test_initial_density.py',  # issue 15: [particles] initial_density, the 1/b warning
  'mpi_front': 'test_mpi_front.py',        # issue 14: comm= without MPI, the serial MPI queries
  'deterministic': 'test_deterministic.py', # issue 14: option deterministic from Python and TOML
  'sdpd': 'test_sdpd.py',                  # issue 15: SDPD thermal noise (sdpd_kB), its FDT
}
slow_python_tests = {
  'drop2d_default': 'test_slow_drop2d.py',
  'install': 'test_slow_install.py',
}
named_slow_files = ['test_slow_drop2d.py', 'test_slow_install.py']  # (dict.values needs meson 1.10)

# Validation tests (issue 4, 5): test_validation_*.py run in 'python',
# test_slow_*.py beyond the two above in 'slow'; found at configure time.
extra_tests = run_command(python, '-c',
  'import pathlib, sys; print("\\n".join(sorted(p.name for p in pathlib.Path(sys.argv[1]).glob("test_*.py"))))',
  meson.current_source_dir(), check: true).stdout().strip().split('\n')
foreach file : extra_tests
  stem = file.substring(5, -3)
  if file.startswith('test_validation_')
    python_tests += {stem: file}
  elif file.startswith('test_slow_') and not named_slow_files.contains(file)
    slow_python_tests += {stem: file}
  endif
endforeach

foreach name, file : python_tests
  test('py_' + name, python, args: pytest_args + [files(file)],
       env: pytest_env, suite: 'python', depends: pysph_build_tree,
       workdir: meson.current_build_dir(), timeout: 300)
endforeach
foreach name, file : slow_python_tests
  test('py_' + name, python, args: pytest_args + [files(file)],
       env: pytest_env, suite: 'slow', depends: pysph_build_tree,
       workdir: meson.current_build_dir(), timeout: 1800, is_parallel: false)
endforeach
