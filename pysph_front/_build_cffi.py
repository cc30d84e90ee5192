"""Generate the C source of the cffi extension pysph_front._libsph.

Run by meson (pysph_front/meson.build) at build time:

    python _build_cffi.py _libsph.cdef OUT.c

API mode, out-of-line: cffi reads the hand-kept declarations in the cdef
file and writes a C file that includes the real public headers, so the C
compiler checks every declaration against sph.h / sph_plugin.h.  Meson then
compiles that file with libsph (static) into the extension module.
"""
import pathlib
import sys

import cffi

SOURCE = "#include <sph/sph.h>\n#include <sph/sph_plugin.h>\n"


def builder(cdef_path):
    ffibuilder = cffi.FFI()
    ffibuilder.cdef(pathlib.Path(cdef_path).read_text())
    ffibuilder.set_source("pysph_front._libsph", SOURCE)
    return ffibuilder


def main(argv):
    if len(argv) != 3:
        sys.exit("usage: _build_cffi.py CDEF OUT.c")
    builder(argv[1]).emit_c_code(argv[2])


if __name__ == "__main__":
    main(sys.argv)
