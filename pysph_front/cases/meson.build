# pysph_front.cases: the case-file modules (found at configure time) and,
# installed beside them, the case files of the repository's cases/*.toml,
# so `sph run drop2d` works from any folder after `pip install .`
# (case.PACKAGE_CASES is this folder).
cases_sources = files(run_command(python, '-c', py_glob, meson.current_source_dir(),
  check: true).stdout().strip().split('\n'))
python.install_sources(cases_sources, subdir: 'pysph_front/cases')
foreach f : cases_sources
  pysph_build_tree += fs.copyfile(f)
endforeach

# The case files are found at configure time: adding a case is adding a
# file (and `meson setup --reconfigure`).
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
