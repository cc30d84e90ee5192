# pysph_front.run: Simulation with run(), load_case and the run loop (see its __init__.py); its .py files found at configure time.
run_sources = files(run_command(python, '-c', py_glob, meson.current_source_dir(),
  check: true).stdout().strip().split('\n'))
python.install_sources(run_sources, subdir: 'pysph_front/run')
foreach f : run_sources
  pysph_build_tree += fs.copyfile(f)
endforeach
