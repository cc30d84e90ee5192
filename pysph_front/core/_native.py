"""The compiled cffi module, loaded once, with the header/library check.

``ffi`` and ``lib`` come from the extension built from _libsph.cdef.  The
extension was compiled against sph.h (``lib.SPH_VERSION_NUMBER``) and links
libsph (``lib.sph_version_number()``); they must agree, or the front end
would misread the library's structures.
"""
import pathlib

try:
    from .._libsph import ffi, lib  # noqa: F401  (re-exported)
except ImportError as exc:
    _here = pathlib.Path(__file__).resolve().parent
    raise ImportError(
        f"pysph_front's compiled extension _libsph is missing from {_here}: "
        "this is the source folder, or a build that did not finish.  Install the "
        "package (pip install .), or build it (meson setup build && ninja -C build) and "
        "run with PYTHONPATH=build and python3 -P (so the current folder's source copy "
        f"is not imported first).  ({exc})") from exc


def _text(ptr):
    """A C string as str ("" for NULL)."""
    return "" if ptr == ffi.NULL else ffi.string(ptr).decode("utf-8", "replace")


def _version_text(number):
    return f"{number // 10000}.{number // 100 % 100}.{number % 100}"


def check_version():
    header = lib.SPH_VERSION_NUMBER
    library = lib.sph_version_number()
    if header != library:
        raise ImportError(
            f"pysph_front was built against sph.h {_version_text(header)} "
            f"(SPH_VERSION_NUMBER {header}) but the libsph it loaded is "
            f"{_version_text(library)} ({library}): rebuild pysph_front "
            "(pip install . or ninja -C build)")


check_version()
text = _text
