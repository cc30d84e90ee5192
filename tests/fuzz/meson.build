# Fuzz regression tests (suite c): every committed seed and every crash the
# fuzzers found (tests/fuzz/corpus/TARGET, tests/fuzz/crashes/TARGET) goes
# through the target's LLVMFuzzerTestOneInput, compiled with the ordinary
# compiler and a main() that reads the files (replay_main.c), so CI needs no
# clang.  Fuzzing itself is tools/fuzz.sh.  The Python case loader's inputs
# are replayed by tests/python/test_fuzz_case.py.
fuzz_fs = import('fs')
foreach target : ['snapshot', 'params', 'particles']
  inputs = []
  foreach kind : ['corpus', 'crashes']
    if fuzz_fs.is_dir(kind / target)
      inputs += meson.current_source_dir() / kind / target
    endif
  endforeach
  exe = executable('fuzz_replay_' + target, 'fuzz_' + target + '.c', 'replay_main.c',
    dependencies: [libsph_static_dep])
  test('fuzz_replay_' + target, exe, args: inputs, suite: 'c', timeout: 600,
       env: {'LSAN_OPTIONS': 'suppressions=' + meson.current_source_dir() / 'lsan.supp'})
endforeach
