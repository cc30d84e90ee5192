/*
 * versions.c - the versions of HDF5 and GSL that libsph was compiled against
 * and runs with (sph_dependency_version), for `sph --version` and bug
 * reports: a shared HDF5 or GSL upgraded under an installed libsph shows as
 * a header/library difference.
 */
#include <stdio.h>
#include <string.h>
#include <gsl/gsl_version.h>
#include "sph/sph.h"
#include "base/hdf5_util.h"

#define SPH_STR2(x) #x
#define SPH_STR(x) SPH_STR2(x)

static int copy_out(const char *text, char *buf, size_t size)
{
    size_t len = strlen(text);
    if (len + 1 > size)
        return SPH_ERR_SIZE;
    memcpy(buf, text, len + 1);
    return SPH_OK;
}

SPH_API int sph_dependency_version(const char *name, int which, char *buf, size_t size)
{
    if (!name || !buf)
        return SPH_ERR_NULL;
    if (which != 0 && which != 1)
        return SPH_ERR_RANGE;
    if (strcmp(name, "gsl") == 0)
        return copy_out(which == 0 ? GSL_VERSION : gsl_version, buf, size);
    if (strcmp(name, "hdf5") != 0)
        return SPH_ERR_UNKNOWN_KEY;
    if (which == 0)
        return copy_out(SPH_STR(H5_VERS_MAJOR) "." SPH_STR(H5_VERS_MINOR) "." SPH_STR(
                            H5_VERS_RELEASE),
                        buf, size);
    unsigned major = 0, minor = 0, release = 0;
    h5u_guard guard;
    h5u_lock(&guard);     /* the HDF5 build may not be thread-safe */
    herr_t rc = H5get_libversion(&major, &minor, &release);
    h5u_unlock(&guard);
    if (rc < 0)
        return copy_out("unknown", buf, size);
    char text[48];
    snprintf(text, sizeof text, "%u.%u.%u", major, minor, release);
    return copy_out(text, buf, size);
}
