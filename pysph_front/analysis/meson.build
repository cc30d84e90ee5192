# pysph_front.analysis: numbers from particle arrays and the exact answers (see its __init__.py); its .py files found at configure time.
analysis_sources = files(run_command(python, '-c', py_glob, meson.current_source_dir(),
  check: true).stdout().strip().split('\n'))
python.install_sources(analysis_sources, subdir: 'pysph_front/analysis')
foreach f : analysis_sources
  pysph_build_tree += fs.copyfile(f)
endforeach
