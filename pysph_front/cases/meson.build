# The case files of cases/*.toml ship inside the package (pysph_front/cases),
# so `sph run drop2d` works from any folder after `pip install .`.  They are
# found at configure time: adding a case is adding a file (and
# `meson setup --reconfigure`).
case_names = run_command(python, '-c',
  'import pathlib, sys; print("\\n".join(sorted(p.name for p in pathlib.Path(sys.argv[1]).glob("*.toml"))))',
  meson.project_source_root() / 'cases', check: true).stdout().strip().split('\n')
case_files = []
foreach name : case_names
  if name != ''
    case_files += meson.project_source_root() / 'cases' / name
  endif
endforeach
python.install_sources(case_files, subdir: 'pysph_front/cases')
foreach f : case_files
  pysph_build_tree += fs.copyfile(f)
endforeach
