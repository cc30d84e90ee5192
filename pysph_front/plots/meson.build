# pysph_front.plots: one module per plot set (see its __init__.py), found at
# configure time.
plots_sources = files(run_command(python, '-c', py_glob, meson.current_source_dir(),
  check: true).stdout().strip().split('\n'))
python.install_sources(plots_sources, subdir: 'pysph_front/plots')
foreach f : plots_sources
  pysph_build_tree += fs.copyfile(f)
endforeach
