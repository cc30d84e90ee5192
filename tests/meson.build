# C unit tests (suite 'c'), slow physics runs (suite 'slow') and the pytest
# suites (suite 'python', see tests/python/meson.build).
c_tests = {
  'kernels': 'c/test_kernels.c',
  'eos': 'c/test_eos.c',
  'neighbours': 'c/test_neighbours.c',
  'errors': 'c/test_errors.c',
  'conservation': 'c/test_conservation.c',
  'unsplit_eos': 'c/test_unsplit_eos.c',
  'heat_conduction': 'c/test_heat_conduction.c',
  'snapshot': 'c/test_snapshot.c',
  'threads': 'c/test_threads.c',
  'verlet': 'c/test_verlet.c',
  'user_tables': 'c/test_user_tables.c',
  'thermostat_force': 'c/test_thermostat_force.c',
  'key_tables': 'c/test_key_tables.c',
  'stress': 'c/test_stress.c',
  'init_density': 'c/test_init_density.c',
  'walls': 'c/test_walls.c',               # issue 16: wall particles
  'hvar': 'c/test_hvar.c',                 # issue 16: a smoothing length per particle
  'energy_form': 'c/test_energy_form.c',   # the split of the pair work (method §2.6)
  'shifting': 'c/test_shifting.c',         # issue 16: particle shifting, Morris viscosity
  'deterministic': 'c/test_deterministic.c', # issue 14: sums in id order, exact global sums
}
foreach name, src : c_tests
  exe = executable('test_' + name, src, 'c/check.c',
    dependencies: [libsph_private_dep, gsl_dep, hdf5_dep, m_dep, threads_dep])
  test(name, exe, suite: 'c', timeout: 300,
       workdir: meson.current_build_dir())
endforeach

# Faults (issue 7): unwritable output, SIGKILL while writing, blow-ups; and,
# as root, a full and a read-only tmpfs in a private mount namespace
# (faults_tmpfs; skipped, exit 77, without the privilege).
faults_exe = executable('test_faults', 'c/test_faults.c', 'c/check.c',
  dependencies: [libsph_private_dep, gsl_dep, hdf5_dep, m_dep, threads_dep])
test('faults', faults_exe, suite: 'c', timeout: 300, workdir: meson.current_build_dir())
test('faults_tmpfs', faults_exe, args: ['tmpfs'], suite: 'c', timeout: 300,
     is_parallel: false)
# Limits (issue 7): 0, 1, 1e5 particles, dim, h and H, support beyond the
# domain; 1e7 particles (about 5 GB) in the slow suite.
limits_exe = executable('test_limits', 'c/test_limits.c', 'c/check.c',
  dependencies: [libsph_private_dep, gsl_dep, hdf5_dep, m_dep])
test('limits', limits_exe, suite: 'c', timeout: 300)
# Threads (issue 7): four different life cycles at once, snapshot I/O
# included, bit-identical to the same run one after the other.
test('threads_mixed', executable('test_threads_mixed', 'c/test_threads_mixed.c', 'c/check.c',
  dependencies: [libsph_private_dep, gsl_dep, hdf5_dep, m_dep, threads_dep]),
  suite: 'c', timeout: 300)
test('limits_1e7', limits_exe, args: ['many', '1e7', '1'], suite: 'slow', timeout: 1200,
     is_parallel: false)

# The layers of libsph/src (tools/check_layers.py): each file includes, and
# each object file calls, only its own folder and the layers below it; no
# cycle of includes or calls.
test('layers', python,
     args: [files('../tools/check_layers.py'), meson.project_source_root() / 'libsph' / 'src',
            '--objects', meson.project_build_root() / 'libsph' /
              ('libsph.so.' + meson.project_version() + '.p')],
     depends: libsph, suite: 'c', timeout: 60)

# Long physics runs: meson test --suite slow
slow_c_tests = {
  'drop2d_formation': 'c/test_drop2d_formation.c',
}
foreach name, src : slow_c_tests
  exe = executable('test_' + name, src, 'c/check.c',
    dependencies: [libsph_private_dep, gsl_dep, hdf5_dep, m_dep])
  test(name, exe, suite: 'slow', timeout: 1200, workdir: meson.current_build_dir())
endforeach

if get_option('python')
  subdir('python')
endif

# Fuzz corpus and crash replays (issue 7; tools/fuzz.sh fuzzes)
subdir('fuzz')

# README's "Using libsph from C" as written: its own build of libsph in a
# scratch copy, installed into a temporary prefix, drop2d.c linked with an
# rpath and with LD_LIBRARY_PATH (needs nothing built here).
test('c_example_installed', find_program('c/test_c_example.sh'),
     args: [meson.project_source_root()],
     suite: 'c', timeout: 300, is_parallel: false)

# The user-table example (cases/c/user_tables.c), in-tree: it checks itself
# (user tables agree with the built-ins, a failing EOS function surfaces as
# SPH_ERR_CALLBACK naming the EOS) and exits non-zero on a failed check.
test('c_user_tables_example', user_tables_c, suite: 'c', timeout: 300)

# MPI (issue 14, -Dmpi=enabled): the MPI backend against the serial library
# and collective errors, under mpirun with 1, 2, 3 and 4 processes (more
# than the cores: --oversubscribe; as root OpenMPI needs the two ALLOW
# variables).  Suite mpi.
if have_mpi
  mpirun = find_program('mpirun', 'mpiexec', required: true)
  mpi_test_exe = executable('test_mpi', 'mpi/test_mpi.c',
    dependencies: [libsph_dep, mpi_dep, m_dep])
  mpi_env = environment({'OMPI_ALLOW_RUN_AS_ROOT': '1', 'OMPI_ALLOW_RUN_AS_ROOT_CONFIRM': '1',
                         'OMPI_MCA_rmaps_base_oversubscribe': '1'})
  foreach np : [1, 2, 3, 4]
    foreach what : ['match', 'deterministic', 'overlap', 'overlap_deterministic', 'faults']
      test('mpi_@0@_@1@'.format(what, np), mpirun,
           args: ['--oversubscribe', '-np', np.to_string(), mpi_test_exe, what],
           env: mpi_env, suite: 'mpi', timeout: 600, is_parallel: false)
    endforeach
  endforeach
  # the decomposition at many processes (8 and 16 on this 2-core machine:
  # thin slabs, processes whose box another's halos cross entirely)
  foreach np : [8, 16]
    test('mpi_match_@0@'.format(np), mpirun,
         args: ['--oversubscribe', '-np', np.to_string(), mpi_test_exe, 'match'],
         env: mpi_env, suite: 'mpi', timeout: 900, is_parallel: false)
  endforeach
  test('mpi_faults_8', mpirun, args: ['--oversubscribe', '-np', '8', mpi_test_exe, 'faults'],
       env: mpi_env, suite: 'mpi', timeout: 600, is_parallel: false)
  # the load balance: a drop travelling through a periodic box, repartitioned
  # only when the pair work's imbalance reaches imbalance_threshold
  mpi_balance_exe = executable('test_mpi_balance', 'mpi/test_mpi_balance.c',
    dependencies: [libsph_dep, mpi_dep, m_dep])
  foreach np : [2, 3, 4]
    test('mpi_balance_@0@'.format(np), mpirun,
         args: ['--oversubscribe', '-np', np.to_string(), mpi_balance_exe],
         env: mpi_env, suite: 'mpi', timeout: 600, is_parallel: false)
  endforeach
  # snapshots: written on N, read on N, N - 1 and 1 processes, and serially
  foreach np : [1, 2, 4]
    test('mpi_snapshot_@0@'.format(np), mpirun,
         args: ['--oversubscribe', '-np', np.to_string(), mpi_test_exe, 'snapshot'],
         env: mpi_env, suite: 'mpi', timeout: 600, is_parallel: false,
         workdir: meson.current_build_dir())
  endforeach
  # collective snapshot writes against the gathered way (white box):
  # written on 1, 2, 3 and 4 processes (4: one owns no particle)
  mpi_snapio_exe = executable('test_mpi_snapio', 'mpi/test_mpi_snapio.c',
    dependencies: [libsph_private_dep, mpi_dep, hdf5_dep, m_dep])
  foreach np : [1, 2, 3, 4]
    test('mpi_snapio_@0@'.format(np), mpirun,
         args: ['--oversubscribe', '-np', np.to_string(), mpi_snapio_exe, 'layout',
                meson.current_build_dir()],
         env: mpi_env, suite: 'mpi', timeout: 300, is_parallel: false)
  endforeach
  # pysph_front: Simulation(..., comm=MPI.COMM_WORLD) (mpi4py)
  if get_option('python')
    mpi_py_env = environment({'OMPI_ALLOW_RUN_AS_ROOT': '1', 'OMPI_ALLOW_RUN_AS_ROOT_CONFIRM': '1',
                              'PYTHONPATH': meson.project_build_root(), 'MPLBACKEND': 'Agg'})
    foreach np : [1, 2, 3]
      test('mpi_python_@0@'.format(np), mpirun,
           args: ['--oversubscribe', '-np', np.to_string(), python, '-P',
                  files('mpi/test_mpi_python.py')],
           env: mpi_py_env, depends: pysph_build_tree, suite: 'mpi', timeout: 300,
           is_parallel: false)
    endforeach
    # `mpirun -np N sph run CASE` against `sph run CASE`: summary, history,
    # files, a restart on another process count (the script starts mpirun)
    mpi_cli_env = environment({'OMPI_ALLOW_RUN_AS_ROOT': '1', 'OMPI_ALLOW_RUN_AS_ROOT_CONFIRM': '1',
                               'PYTHONPATH': meson.project_build_root(), 'MPLBACKEND': 'Agg',
                               'SPH_SOURCE_ROOT': meson.project_source_root()})
    foreach np : [1, 2, 3]
      test('mpi_cli_@0@'.format(np), python,
           args: ['-P', files('mpi/test_mpi_cli.py'), mpirun, np.to_string()],
           env: mpi_cli_env, depends: pysph_build_tree, suite: 'mpi', timeout: 600,
           is_parallel: false)
    endforeach
    # option deterministic from a case file: every number of the summary
    # and history (and a restart's on another process count) and every
    # snapshot dataset the serial run's, bit for bit
    test('mpi_cli_deterministic_3', python,
         args: ['-P', files('mpi/test_mpi_cli.py'), mpirun, '3', '--bits'],
         env: mpi_cli_env, depends: pysph_build_tree, suite: 'mpi', timeout: 600,
         is_parallel: false)
    test('mpi_cli_deterministic_collision3d_2', python,
         args: ['-P', files('mpi/test_mpi_cli.py'), mpirun, '2', '--bits', 'collision3d',
                '--set', 'particles.radius=3'],
         env: mpi_cli_env, depends: pysph_build_tree, suite: 'mpi', timeout: 600,
         is_parallel: false)
    # SIGKILL of process 1 (computes) or 0 (writes) of 3 mid-run: every
    # snapshot left is readable, the last restarts on 2 as a serial run
    foreach victim : [1, 0]
      test('mpi_kill_@0@'.format(victim), python,
           args: ['-P', files('mpi/test_mpi_kill.py'), mpirun, victim.to_string()],
           env: mpi_cli_env, depends: pysph_build_tree, suite: 'mpi', timeout: 600,
           is_parallel: false)
    endforeach
    # collective snapshots read by h5py and a serial `sph info`; h5py and the
    # parallel HDF5 in one process
    test('mpi_snapio_h5py', python,
         args: ['-P', files('mpi/test_mpi_snapio.py'), mpirun, mpi_snapio_exe],
         env: mpi_cli_env, depends: pysph_build_tree, suite: 'mpi', timeout: 600,
         is_parallel: false)
    # the benchmarks' tools on a 10^3 block: tools/bench --mpi and
    # tools/scaling_model.py (mpi_bench), tools/bench_overlap.py (option
    # halo_overlap off against on), tools/bench_mpi_work.py (instructions
    # under callgrind, serial against 2 processes): name, script, timeout
    foreach t : [['mpi_bench', 'test_mpi_bench.py', 600],
                 ['mpi_bench_overlap', 'test_mpi_bench_overlap.py', 600],
                 ['mpi_bench_work', 'test_mpi_bench_work.py', 900]]
      test(t[0], python,
           args: ['-P', files('mpi' / t[1]), meson.project_build_root()],
           env: mpi_cli_env, depends: pysph_build_tree, suite: 'mpi', timeout: t[2],
           is_parallel: false)
    endforeach
    # the case collision3d (two 3D drops of 1e5 particles each, for MPI),
    # its drops shrunk to radius 3 (406 particles): 2 processes as serial
    test('mpi_cli_collision3d_2', python,
         args: ['-P', files('mpi/test_mpi_cli.py'), mpirun, '2', 'collision3d', '--set',
                'particles.radius=3'],
         env: mpi_cli_env, depends: pysph_build_tree, suite: 'mpi', timeout: 600,
         is_parallel: false)
    # wall particles split over the processes as the fluid's: the 2D drop on
    # a wall (radius 4 on a wall of half-width 10: 259 particles; also with
    # option deterministic, bit for bit) and the dam break (a 10 x 20
    # column in its box: 953 particles)
    test('mpi_cli_drop_on_wall2d_2', python,
         args: ['-P', files('mpi/test_mpi_cli.py'), mpirun, '2', 'drop_on_wall2d', '--set',
                'particles.radius=4', '--set', 'walls.extent=[10.0]', '--set',
                'output.plots=true'],
         env: mpi_cli_env, depends: pysph_build_tree, suite: 'mpi', timeout: 600,
         is_parallel: false)
    test('mpi_cli_deterministic_drop_on_wall2d_3', python,
         args: ['-P', files('mpi/test_mpi_cli.py'), mpirun, '3', '--bits', 'drop_on_wall2d',
                '--set', 'particles.radius=4', '--set', 'walls.extent=[10.0]', '--set',
                'output.plots=true'],
         env: mpi_cli_env, depends: pysph_build_tree, suite: 'mpi', timeout: 600,
         is_parallel: false)
    test('mpi_cli_dam_break2d_3', python,
         args: ['-P', files('mpi/test_mpi_cli.py'), mpirun, '3', 'dam_break2d', '--set',
                'particles.n=[10, 20]', '--set', 'output.plots=true'],
         env: mpi_cli_env, depends: pysph_build_tree, suite: 'mpi', timeout: 600,
         is_parallel: false)
  endif
  # the C example cases/c/drop3d_mpi.c runs (8^3 particles, 3 processes)
  test('mpi_example', mpirun, args: ['--oversubscribe', '-np', '3', drop3d_mpi_c, '8', '5'],
       env: mpi_env, suite: 'mpi', timeout: 300, is_parallel: false)
endif
