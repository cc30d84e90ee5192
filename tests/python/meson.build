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
}
slow_python_tests = {
  'drop2d_default': 'test_slow_drop2d.py',
  'install': 'test_slow_install.py',
}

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
