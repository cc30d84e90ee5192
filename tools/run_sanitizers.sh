#!/usr/bin/env bash
# The C and Python test suites under AddressSanitizer and
# UndefinedBehaviorSanitizer (CI runs this after tools/run_tests.sh):
#
#     bash tools/run_sanitizers.sh
#
# configures build-asan (-Db_sanitize=address,undefined -Db_lundef=false,
# python on; the .venv of tools/run_tests.sh) and runs
#   - the suite c with leak detection on (ASAN_OPTIONS detect_leaks=1),
#     except c_example_installed: it builds cases/c/drop2d.c with plain cc
#     against the sanitized libsph.so, which needs the runtime preloaded,
#     and so preloaded the program hangs at exit in libp11-kit's destructor
#     (freelocale, pulled in through libhdf5's dependencies) - the same
#     library code runs sanitized in c_user_tables_example and the C tests;
#   - the suite python with the ASan runtime preloaded (LD_PRELOAD: libasan,
#     and libstdc++ so that ASan finds __cxa_throw for matplotlib's C++
#     extensions) and detect_leaks=0 (CPython and numpy keep their
#     allocations until exit: not ours);
# every UBSan finding is fatal (UBSAN_OPTIONS halt_on_error=1).  The fuzz
# replay tests read damaged HDF5 files: HDF5 1.10's own leaks then are
# suppressed by tests/fuzz/lsan.supp (libhdf5 frames only).  Exits non-zero
# on any failure, sanitizer report or leak.
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/setup_env.sh
sph_install_debs
sph_make_venv .venv
echo "== Python tools and dependencies"
.venv/bin/python -m pip install --quiet meson meson-python ninja numpy cffi matplotlib \
    tqdm pytest h5py
export PATH="$PWD/.venv/bin:$PATH"

opts=(-Db_sanitize=address,undefined -Db_lundef=false -Dpython=true -Dtests=true)
if [ -d build-asan/meson-private ]; then
    meson setup --reconfigure build-asan "${opts[@]}" >/dev/null
else
    meson setup build-asan "${opts[@]}" >/dev/null
fi
echo "== building build-asan"
ninja -C build-asan >/dev/null

export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0"
asan_common=halt_on_error=1:abort_on_error=1
rc=0
logs=build-asan/meson-logs
rm -f $logs/testlog*.json
keep_log() { if [ -f $logs/testlog.json ]; then mv $logs/testlog.json "$logs/testlog-$1.json"; fi; }

echo "== suite c under ASan + UBSan, leak detection on"
mapfile -t c_tests < <(meson test -C build-asan --list --suite c 2>/dev/null |
                       sed -n 's/^c - //p' | grep -v ':c_example_installed$')
[ ${#c_tests[@]} -gt 0 ] || { echo "error: no C test found" >&2; exit 1; }
ASAN_OPTIONS="$asan_common:detect_leaks=1" \
    meson test -C build-asan --no-rebuild --print-errorlogs "${c_tests[@]}" || rc=1
keep_log c

echo "== suite python, ASan runtime preloaded"
preload="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libstdc++.so)"
LD_PRELOAD="$preload" ASAN_OPTIONS="$asan_common:detect_leaks=0" \
    meson test -C build-asan --no-rebuild --print-errorlogs --suite python || rc=1
keep_log python

python3 - "$rc" $logs/testlog-*.json <<'PY'
import json, sys
counts = {"OK": 0, "FAIL": 0, "SKIP": 0}
for log in sys.argv[2:]:
    for line in open(log):
        r = json.loads(line)["result"]
        key = "OK" if r in ("OK", "EXPECTEDFAIL") else "SKIP" if r == "SKIP" else "FAIL"
        counts[key] += 1
print(f"sanitizers: {counts['OK']} passed, {counts['FAIL']} failed, {counts['SKIP']} skipped")
if sum(counts.values()) == 0:
    print("error: no test ran", file=sys.stderr)
    sys.exit(1)
sys.exit(1 if counts["FAIL"] or int(sys.argv[1]) else 0)
PY
