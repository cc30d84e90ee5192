"""The versions `sph --version` prints, for bug reports: pysph_front, libsph
(the sph.h the extension was compiled with and the library it runs), HDF5
and GSL (headers and libraries, from libsph), numpy, cffi and Python."""
import platform

from ._native import ffi, lib, text


def _number_text(number):
    return f"{number // 10000}.{number // 100 % 100}.{number % 100}"


def dependency(name, which):
    """The version of libsph's dependency ``name`` ("hdf5", "gsl"): which 0
    the headers libsph was built with, 1 the library it runs with."""
    buf = ffi.new("char[]", 64)
    rc = lib.sph_dependency_version(name.encode(), which, buf, 64)
    return text(buf) if rc == lib.SPH_OK else "unknown"


def _package(name):
    try:
        from importlib.metadata import PackageNotFoundError, version
        return version(name)
    except PackageNotFoundError:
        return None


def versions():
    """{component: version text}."""
    import numpy
    try:
        import _cffi_backend          # what the extension runs on
        cffi = _cffi_backend.__version__
    except ImportError:
        cffi = _package("cffi") or "unknown"
    out = {"pysph_front": text(lib.sph_version_string()),
           "libsph": text(lib.sph_version_string()),
           "libsph sph.h": _number_text(lib.SPH_VERSION_NUMBER)}
    for name, label in (("hdf5", "HDF5"), ("gsl", "GSL")):
        out[label] = dependency(name, 1)
        out[f"{label} headers"] = dependency(name, 0)
    out.update({"numpy": numpy.__version__, "cffi": cffi,
                "Python": platform.python_version()})
    return out


def version_lines():
    """`sph --version`: one component per line, the library first and the
    headers it was compiled against in parentheses."""
    v = versions()
    return [f"sph (pysph_front) {v['pysph_front']}",
            f"libsph   {v['libsph']} (sph.h {v['libsph sph.h']})",
            f"HDF5     {v['HDF5']} (headers {v['HDF5 headers']})",
            f"GSL      {v['GSL']} (headers {v['GSL headers']})",
            f"numpy    {v['numpy']}",
            f"cffi     {v['cffi']}",
            f"Python   {v['Python']}"]
