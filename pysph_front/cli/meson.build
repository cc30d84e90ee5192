# pysph_front.cli: the sph command and the report tool (see its __init__.py); its .py files found at configure time.
cli_sources = files(run_command(python, '-c', py_glob, meson.current_source_dir(),
  check: true).stdout().strip().split('\n'))
python.install_sources(cli_sources, subdir: 'pysph_front/cli')
foreach f : cli_sources
  pysph_build_tree += fs.copyfile(f)
endforeach
