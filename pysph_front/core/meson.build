# pysph_front.core: libsph through cffi (see its __init__.py); its .py files found at configure time.
core_sources = files(run_command(python, '-c', py_glob, meson.current_source_dir(),
  check: true).stdout().strip().split('\n'))
python.install_sources(core_sources, subdir: 'pysph_front/core')
foreach f : core_sources
  pysph_build_tree += fs.copyfile(f)
endforeach
