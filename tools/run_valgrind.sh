#!/usr/bin/env bash
# The C suite under valgrind memcheck (about 30x slower than native: not
# part of CI; run it before a release or after touching memory handling):
#
#     bash tools/run_valgrind.sh [TEST...]
#
# builds build-rel (the ordinary -O3 -g build, no sanitizers) and
# runs every test of the suite c (or the named ones) as
#   valgrind --error-exitcode=9 --leak-check=full
#            --errors-for-leak-kinds=definite --suppressions=tests/valgrind.supp
# so any invalid read/write, use of uninitialised memory or definite leak
# fails the test (exit 9).  c_example_installed is left out (a shell script
# that compiles and installs: valgrind would only watch /bin/sh).  OpenMP is
# limited to 2 threads (OMP_NUM_THREADS) and libgomp's thread pool shows up
# only as "possibly lost", which does not fail.  Needs valgrind
# (apt-get install valgrind).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "error: valgrind not found" >&2; exit 1; }
if [ -x .venv/bin/meson ]; then export PATH="$PWD/.venv/bin:$PATH"; fi
if [ -d build-rel/meson-private ]; then
    # tools/fuzz.sh shares build-rel and may have made it with -Dtests=false,
    # which would leave nothing to run
    meson setup --reconfigure build-rel -Dtests=true >/dev/null
else
    meson setup build-rel -Dpython=false -Dtests=true >/dev/null
fi
ninja -C build-rel >/dev/null
tests=("$@")
if [ ${#tests[@]} -eq 0 ]; then
    mapfile -t tests < <(meson test -C build-rel --list --suite c 2>/dev/null |
                         sed -n 's/^c - //p' | grep -v ':c_example_installed$')
fi
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
vg="valgrind --error-exitcode=9 --leak-check=full --errors-for-leak-kinds=definite"
vg+=" --suppressions=$PWD/tests/valgrind.supp --num-callers=30"
meson test -C build-rel --no-rebuild --print-errorlogs --timeout-multiplier 30 \
    --wrapper "$vg" "${tests[@]}"
