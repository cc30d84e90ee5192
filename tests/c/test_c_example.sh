#!/bin/sh
# Build cases/c/drop2d.c against an installed libsph, the way a C user does:
# meson install into a scratch prefix, then cc with pkg-config libsph only.
set -eu
exec 2>&1
build_root=$1
source_root=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
meson install -C "$build_root" --destdir "$prefix" --quiet --no-rebuild >/dev/null
pc=$(find "$prefix" -name libsph.pc | head -n 1)
[ -n "$pc" ] || { echo "libsph.pc not installed"; exit 1; }
pcdir=$(dirname "$pc")
installed_prefix=$(PKG_CONFIG_PATH="$pcdir" pkg-config --variable=prefix libsph)
# the .pc names the real prefix; point it at the scratch copy
PKG_CONFIG_PATH="$pcdir" pkg-config --define-variable=prefix="$prefix$installed_prefix" \
    --cflags --libs libsph > "$prefix/flags"
cc -std=c99 -Wall -Wextra -Wpedantic -Werror "$source_root/cases/c/drop2d.c" \
    $(cat "$prefix/flags") -o "$prefix/drop2d"
libdir=$(dirname "$(find "$prefix" -name 'libsph.so*' | head -n 1)")
LD_LIBRARY_PATH="$libdir" "$prefix/drop2d" 200 "$prefix/drop.h5"
[ -s "$prefix/drop.h5" ] || { echo "no snapshot written"; exit 1; }
echo "1 passed, 0 failed"
