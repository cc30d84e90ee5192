#!/bin/sh
# c_example_installed: README.md's "Using libsph from C", run the way a C user
# runs it.  Its command blocks, as written (all but the Debian set-up, which
# needs root and the network: meson and ninja come from PATH here), run in one
# shell in a scratch copy of the repository, with HOME in a temporary folder so
# that the README's prefix $HOME/opt/libsph is not a system one.  Between the
# blocks it checks what the README says they do: pkg-config finds the prefix's
# libsph.pc, the rpath build loads the prefix's libsph.so.0 by itself, the
# other build only through LD_LIBRARY_PATH.
#   test_c_example.sh SOURCE_ROOT
set -eu
exec 2>&1
source_root=$1
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir "$scratch/repo" "$scratch/home"
# what the C build reads with -Dpython=false -Dtests=false
for f in meson.build meson.options libsph cases tools; do
    cp -R "$source_root/$f" "$scratch/repo/"
done

# The section's indented code blocks, one file each (block_1, block_2, ...).
awk -v out="$scratch/block_" '
    /^## / { inside = ($0 == "## Using libsph from C"); inblock = 0; next }
    !inside { next }
    /^    / { if (!inblock) { n++; inblock = 1 } print substr($0, 5) > (out n); next }
    { inblock = 0 }
' "$source_root/README.md"
blocks=""
for b in "$scratch"/block_*; do
    [ -e "$b" ] || break
    grep -q 'apt-get' "$b" || blocks="$blocks $b"
done
set -- $blocks
[ $# -eq 2 ] || {
    echo "README.md, 'Using libsph from C': expected 2 command blocks after the Debian set-up" \
         "(install + rpath build, LD_LIBRARY_PATH build), found $#: update this test"
    exit 1
}

script=$scratch/run.sh
cat > "$script" <<'SH'
fail() { echo "FAIL: $*"; exit 1; }
check_rpath_build() {
    case $prefix in "$HOME"/*) ;; *) fail "prefix $prefix is not under the scratch HOME" ;; esac
    [ "$(pkg-config --variable=prefix libsph)" = "$prefix" ] ||
        fail "pkg-config found another libsph.pc: $(pkg-config --variable=pcfiledir libsph)"
    readelf -d drop2d | grep -E 'R(UN)?PATH' | grep -qF "[$prefix/lib]" ||
        fail "drop2d records no rpath $prefix/lib"
    ldd ./drop2d | grep -qF "libsph.so.0 => $prefix/lib/libsph.so.0" ||
        fail "drop2d does not load libsph from the prefix: $(ldd ./drop2d | grep libsph)"
}
check_ld_library_path_build() {
    if ./drop2d >/dev/null 2>&1; then
        fail "drop2d linked without rpath ran without LD_LIBRARY_PATH: a libsph outside the prefix?"
    fi
}
set -eux
SH
{
    cat "$1"; echo check_rpath_build
    cat "$2"; echo check_ld_library_path_build
} >> "$script"

log=$scratch/log
rc=0
(cd "$scratch/repo" && HOME="$scratch/home" bash "$script") > "$log" 2>&1 || rc=$?
cat "$log"
[ $rc -eq 0 ] || { echo "the README's commands failed (exit $rc)"; exit 1; }
runs=$(grep -c 'drop2d, 400 particles, 500 steps' "$log" || true)
[ "$runs" -eq 2 ] || { echo "expected 2 runs of drop2d (500 steps each), saw $runs"; exit 1; }
grep -q '^t =    5.00  E = ' "$log" || { echo "drop2d printed no diagnostics at t = 5"; exit 1; }
echo "1 passed, 0 failed"
