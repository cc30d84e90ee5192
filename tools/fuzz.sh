#!/usr/bin/env bash
# Build and run the fuzz targets of tests/fuzz/ (clang's libFuzzer with
# AddressSanitizer and UndefinedBehaviorSanitizer; atheris for the Python
# case loader):
#
#     bash tools/fuzz.sh [--seeds] [--time SECONDS] [TARGET...]
#     bash tools/fuzz.sh --random N [--build DIR]
#
# TARGET is snapshot, params, particles (C, libFuzzer), case (the TOML
# case loader) or cli (the sph command line: tests/fuzz/fuzz_cli.py), both
# Python, atheris; default: all five, SECONDS each (default 300), run under
# `nice -n 19`.  --random N needs neither clang nor atheris: N random sph
# argument lists (fuzz_cli.py --random) against the pysph_front of DIR
# (default build), new outcomes to build-fuzz/corpus/cli, findings to
# build-fuzz/crashes/cli.  New inputs that add coverage go to
# build-fuzz/corpus/TARGET (the committed seeds tests/fuzz/corpus/TARGET are
# read, never written);
# crashes, leaks and timeouts to build-fuzz/crashes/TARGET.  To keep a crash
# as a regression test, minimise it (build-fuzz/fuzz_TARGET -minimize_crash=1
# -runs=10000 FILE) and copy it to tests/fuzz/crashes/TARGET/: the meson
# tests fuzz_replay_* (suite c) replay every seed and crash through the same
# entry points, compiled without libFuzzer.  To refresh the committed
# corpus with what a run found: build-fuzz/fuzz_TARGET -merge=1
# tests/fuzz/corpus/TARGET build-fuzz/corpus/TARGET (adds only inputs with
# new coverage; for snapshot keep it small: its inputs are whole files).
# --seeds first rewrites the snapshot seeds (tests/fuzz/make_snapshot_seeds.c).
#
# Environment: ASAN_OPTIONS gets allocator_may_return_null=1 (a damaged size
# field in an HDF5 file may ask for terabytes: that must fail as NULL, not
# abort) and LSAN_OPTIONS the suppressions of tests/fuzz/lsan.supp (HDF5
# 1.10 leaks inside libhdf5 when it gives up on a damaged header).  Needs
# clang (Debian: clang, libclang-rt-dev), libgsl-dev, libhdf5-dev; the case
# and cli targets make .venv-fuzz with atheris and build pysph_front in
# build-rel.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
seconds=300
seeds=0
random=0
build=build
targets=()
while [ $# -gt 0 ]; do
    case $1 in
        --time) seconds=$2; shift ;;
        --seeds) seeds=1 ;;
        --random) random=$2; shift ;;
        --build) build=$2; shift ;;
        snapshot|params|particles|case|cli) targets+=("$1") ;;
        -h|--help) sed -n '2,34p' "$0"; exit 0 ;;
        *) echo "usage: bash tools/fuzz.sh [--seeds] [--time SECONDS] [TARGET...]" >&2; exit 2 ;;
    esac
    shift
done
[ ${#targets[@]} -gt 0 ] || targets=(snapshot params particles case cli)

if [ "$random" != 0 ]; then
    PYTHONPATH="$root/$build" nice -n 19 "${PYTHON:-python3}" -P tests/fuzz/fuzz_cli.py \
        --random "$random" --seed "${SEED:-$RANDOM}" --out build-fuzz/corpus/cli \
        --crashes build-fuzz/crashes/cli
    exit $?
fi

export ASAN_OPTIONS="allocator_may_return_null=1:detect_leaks=1:${ASAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0:${LSAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
export FUZZ_TMPDIR=${FUZZ_TMPDIR:-$(mktemp -d -p /dev/shm 2>/dev/null || mktemp -d)}

command -v clang >/dev/null || { echo "error: clang not found (apt-get install clang)" >&2; exit 1; }
# libsph with the sanitizers and libFuzzer's coverage counters, no OpenMP
if [ ! -d build-fuzz/meson-private ]; then
    CC=clang meson setup build-fuzz -Dpython=false -Dtests=false -Dopenmp=disabled \
        -Db_sanitize=address,undefined -Db_lundef=false \
        -Dc_args='-fsanitize=fuzzer-no-link -fno-sanitize-recover=all' >/dev/null
fi
ninja -C build-fuzz libsph/libsph.a >/dev/null
flags=(-g -O1 -std=c99 -D_POSIX_C_SOURCE=200809L -Ilibsph/include
       -fsanitize=address,undefined -fno-sanitize-recover=all)
libs=(build-fuzz/libsph/libsph.a $(pkg-config --libs gsl hdf5) -lm -lpthread)
cflags_hdf5=$(pkg-config --cflags hdf5)

if [ $seeds = 1 ]; then
    clang "${flags[@]}" tests/fuzz/make_snapshot_seeds.c "${libs[@]}" -o build-fuzz/make_snapshot_seeds
    mkdir -p tests/fuzz/corpus/snapshot
    build-fuzz/make_snapshot_seeds tests/fuzz/corpus/snapshot
fi

status=0
for t in "${targets[@]}"; do
    mkdir -p "build-fuzz/corpus/$t" "build-fuzz/crashes/$t"
    echo "== fuzzing $t for ${seconds}s"
    if [ "$t" = case ] || [ "$t" = cli ]; then
        if [ ! -x .venv-fuzz/bin/python ]; then
            "${PYTHON:-python3}" -m venv .venv-fuzz
            .venv-fuzz/bin/python -m pip install --quiet atheris numpy cffi meson ninja tqdm
        fi
        if [ -d build-rel/meson-private ]; then
            # tools/run_valgrind.sh shares build-rel and makes it with -Dpython=false
            PATH="$root/.venv-fuzz/bin:$PATH" meson setup --reconfigure build-rel \
                -Dpython=true >/dev/null
        else
            PATH="$root/.venv-fuzz/bin:$PATH" meson setup build-rel -Dbuildtype=release \
                -Dpython=true -Dtests=false >/dev/null
        fi
        PATH="$root/.venv-fuzz/bin:$PATH" ninja -C build-rel >/dev/null
        # atheris' own libFuzzer options; -close_fd_mask=3 hides the
        # loader's prints
        rc=0
        PYTHONPATH="$root/build-rel" nice -n 19 .venv-fuzz/bin/python -P \
            "tests/fuzz/fuzz_$t.py" -max_total_time="$seconds" -timeout=60 \
            -rss_limit_mb=4096 -print_final_stats=1 -artifact_prefix="build-fuzz/crashes/$t/" \
            "build-fuzz/corpus/$t" "tests/fuzz/corpus/$t" > "build-fuzz/fuzz_$t.log" 2>&1 || rc=$?
        grep -E "^#[0-9]+[[:space:]]+(INITED|DONE)|stat::number_of_executed|stat::new_units|Uncaught|Error" \
            "build-fuzz/fuzz_$t.log" | tail -n 8
        [ $rc = 0 ] || { echo "fuzz_$t stopped on a finding (exit $rc): build-fuzz/fuzz_$t.log"; status=1; }
        continue
    fi
    clang "${flags[@]}" $cflags_hdf5 -fsanitize=fuzzer "tests/fuzz/fuzz_$t.c" "${libs[@]}" \
        -o "build-fuzz/fuzz_$t"
    # -timeout: a run of init + 3 steps that takes longer is a finding (wall
    # clock: generous, the fuzzers run at nice 19 on a shared machine)
    rc=0
    nice -n 19 "build-fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=60 \
        -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
        -artifact_prefix="build-fuzz/crashes/$t/" \
        "build-fuzz/corpus/$t" "tests/fuzz/corpus/$t" > "build-fuzz/fuzz_$t.log" 2>&1 || rc=$?
    grep -E "^#[0-9]+[[:space:]]+(INITED|DONE)|stat::number_of_executed|stat::new_units|SUMMARY|ERROR" \
        "build-fuzz/fuzz_$t.log" | tail -n 8
    [ $rc = 0 ] || { echo "fuzz_$t stopped on a finding (exit $rc): build-fuzz/fuzz_$t.log"; status=1; }
done
rm -rf "$FUZZ_TMPDIR"
exit $status
