# pysph_front.validation: the cases of the validation report, one module
# each, found at configure time.
validation_sources = files(run_command(python, '-c', py_glob, meson.current_source_dir(),
  check: true).stdout().strip().split('\n'))
python.install_sources(validation_sources, subdir: 'pysph_front/validation')
foreach f : validation_sources
  pysph_build_tree += fs.copyfile(f)
endforeach
