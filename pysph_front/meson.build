# pysph_front: the Python package over libsph.
#
# The cffi extension is built in API mode, out of line: _build_cffi.py turns
# the hand-kept _libsph.cdef into C source, which is compiled together with
# the static libsph, so the installed module needs no rpath and no
# environment variable to find the library.
#
# For `meson test` the package is also assembled in the build tree
# (build/pysph_front/: the extension next to copies of the .py files and the
# case files), so PYTHONPATH=build imports it without installing.
fs = import('fs')

py_sources = files(
  '__init__.py',
  '__main__.py',
  '_native.py',
  'analysis.py',
  'case.py',
  'case_build.py',
  'case_schema.py',
  'cli.py',
  'errors.py',
  'history.py',
  'lattice.py',
  'plots.py',
  'progress.py',
  'runner.py',
  'shapes.py',
  'simulation.py',
  'snapshots.py',
  'summary.py',
  'tables.py',
  'velocity.py',
)

cffi_c = custom_target('libsph_cffi_c',
  input: ['_build_cffi.py', '_libsph.cdef'],
  output: '_libsph.c',
  command: [python, '@INPUT0@', '@INPUT1@', '@OUTPUT@'],
)

pysph_ext = python.extension_module('_libsph', cffi_c,
  dependencies: [libsph_static_dep, python.dependency()],
  # cffi's generated code is not ours to keep warning-free (-Wpedantic,
  # -Werror in CI); Python's headers want C11.
  c_args: ['-w'],
  override_options: ['c_std=c11', 'warning_level=0'],
  install: true,
  install_tag: 'python-runtime',   # the wheel installs only this tag
  subdir: 'pysph_front',
)

python.install_sources(py_sources, subdir: 'pysph_front')

pysph_build_tree = [pysph_ext]
foreach f : py_sources
  pysph_build_tree += fs.copyfile(f)
endforeach

subdir('cases')
