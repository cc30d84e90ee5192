"""The hand-kept cdef (pysph_front/_libsph.cdef) against the public headers:
the same functions with the same signatures, the same status codes and the
same public struct fields.  (cffi's API mode already makes the compiler
check what the cdef declares; this test also catches what it omits.)"""
import re

from conftest import ROOT

HEADERS = [ROOT / "libsph/include/sph/sph.h", ROOT / "libsph/include/sph/sph_plugin.h"]
CDEF = ROOT / "pysph_front/_libsph.cdef"


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def normalise(decl):
    decl = re.sub(r"\s+", " ", decl).strip()
    decl = re.sub(r"\s*([*(),\[\]])\s*", r"\1", decl)
    return decl


def prototypes(text, prefix=""):
    """{function name: normalised declaration} of the top-level function
    prototypes (those starting with ``prefix`` in a header)."""
    text = strip_comments(text)
    # drop struct/enum bodies so their members are not read as prototypes
    text = re.sub(r"\{[^{}]*\}", "{}", text)
    out = {}
    for m in re.finditer(rf"{prefix}([^;{{}}#]*?\b(sph_\w+)\s*\([^;{{}}]*\))\s*;", text):
        decl, name = m.group(1), m.group(2)
        if "typedef" in decl:
            continue
        out[name] = normalise(decl)
    return out


def header_text():
    return "\n".join(h.read_text() for h in HEADERS)


def test_functions_match():
    header = prototypes(header_text(), prefix=r"SPH_API\s+")
    cdef = prototypes(CDEF.read_text())
    assert len(header) > 50
    missing = sorted(set(header) - set(cdef))
    extra = sorted(set(cdef) - set(header))
    assert not missing, f"functions of sph.h missing from the cdef: {missing}"
    assert not extra, f"functions in the cdef but not in the headers: {extra}"
    differ = {n: (header[n], cdef[n]) for n in header if header[n] != cdef[n]}
    assert not differ, f"signatures differ (header, cdef): {differ}"


def enum_values(text):
    body = re.search(r"enum\s+sph_status\s*\{(.*?)\}", strip_comments(text), re.S).group(1)
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"(SPH_\w+)\s*=\s*(\d+)", body)}


def test_status_codes_match():
    header = enum_values(header_text())
    assert header["SPH_OK"] == 0 and len(header) >= 20
    assert enum_values(CDEF.read_text()) == header


def struct_fields(text, name):
    m = re.search(rf"(?:typedef\s+)?struct\s+{name}\s*\{{(.*?)\}}", strip_comments(text), re.S)
    assert m, f"struct {name} not found"
    return [normalise(f) for f in m.group(1).split(";") if f.strip()]


def test_structs_match():
    for name in ("sph_field_info", "sph_diag", "sph_kernel_type", "sph_eos_type"):
        assert struct_fields(CDEF.read_text(), name) == struct_fields(header_text(), name), name


def test_defines_declared():
    cdef = CDEF.read_text()
    for macro in re.findall(r"#define\s+(SPH_[A-Z_]+(?:VERSION\w*|MAX_PARAMS))\b", header_text()):
        assert re.search(rf"#define\s+{macro}\s+\.\.\.", cdef), macro


def test_parser_sees_a_change():
    """The check is not vacuous: a changed signature is caught."""
    header = prototypes(header_text(), prefix=r"SPH_API\s+")
    changed = prototypes(CDEF.read_text().replace(
        "int sph_step(sph_sim *sim, long nsteps);", "int sph_step(sph_sim *sim, int nsteps);"))
    assert header["sph_step"] != changed["sph_step"]


def test_extension_version_matches_header():
    import pysph_front
    m = re.search(r"#define SPH_VERSION_MAJOR (\d+).*?#define SPH_VERSION_MINOR (\d+).*?"
                  r"#define SPH_VERSION_PATCH (\d+)", header_text(), re.S)
    major, minor, patch = map(int, m.groups())
    assert pysph_front.SPH_VERSION_NUMBER == major * 10000 + minor * 100 + patch
    assert pysph_front.__version__ == f"{major}.{minor}.{patch}"
