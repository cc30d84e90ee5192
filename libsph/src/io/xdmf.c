/*
 * xdmf.c - sph_write_xdmf: an XDMF 3 index over snapshots, so ParaView (or
 * VisIt) opens a whole run as one time series.
 *
 * One temporal collection holds one Uniform grid per snapshot: its Time, a
 * Polyvertex topology (one vertex per particle) and the geometry and
 * attributes as references into the snapshot's /Particles datasets, which
 * stay where they are (nothing is copied).
 *
 * Layout choices, for readers of the file:
 *   - Geometry: XYZ (3D) and XY (2D) from /Particles/position; 1D uses X_Y_Z
 *     with X from /Particles/position and Y, Z from /Xdmf/zeros, the n zeros
 *     sph_write_snapshot stores in 1D files only.
 *   - Attributes: scalars are Scalar (n); vectors are Vector (n x 3) in 3D,
 *     Scalar (n x 1) in 1D, and Matrix (n x 2) in 2D.  XDMF defines Vector
 *     as three components; ParaView's Xdmf3 reader takes the component count
 *     of a Matrix from its dimensions, so a 2D velocity arrives as a
 *     two-component point array (XDMF's JOIN concatenates rather than
 *     interlaces, so it cannot pad a vector to three components).
 *   - Paths: a snapshot in the XDMF file's folder, or below it, is referenced
 *     relative to that folder (the run folder can be moved as a whole);
 *     anything else by its absolute path.
 * Written to "<xdmf_path>.tmp" and renamed, like the snapshots.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "base/hdf5_util.h"
#include "core/sim.h"

typedef struct xdmf_ctx {
    char *err;
    size_t errlen;
} xdmf_ctx;

static int xfail(xdmf_ctx *x, int code, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static int xfail(xdmf_ctx *x, int code, const char *fmt, ...)
{
    if (x->err && x->errlen) {
        va_list ap;
        va_start(ap, fmt);
        if (vsnprintf(x->err, x->errlen, fmt, ap) < 0)
            x->err[0] = '\0';
        va_end(ap);
    }
    return code;
}

/* The folder part of path ("." when there is none), malloc'ed. */
static char *folder_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    size_t len = slash ? (size_t)(slash - path) : 1;
    if (slash && len == 0)
        len = 1; /* "/name": the root */
    char *dir = malloc(len + 1);
    if (!dir)
        return NULL;
    if (slash)
        memcpy(dir, path, len);
    else
        dir[0] = '.';
    dir[len] = '\0';
    return dir;
}

/* The name to write for snapshot real (a resolved absolute path) in an XDMF
 * file whose folder resolves to xdir: relative when inside it. */
static const char *reference_name(const char *xdir, const char *real)
{
    size_t dl = strlen(xdir);
    if (dl == 1 && xdir[0] == '/')
        return real + 1;
    if (strncmp(real, xdir, dl) == 0 && real[dl] == '/')
        return real + dl + 1;
    return real;
}

static void xml_text(FILE *fp, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", fp); break;
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '"': fputs("&quot;", fp); break;
        case '\'': fputs("&apos;", fp); break;
        default: fputc(*s, fp);
        }
    }
}

static void data_item(FILE *fp, size_t n, size_t ncols, size_t precision,
                      const char *file, const char *dataset)
{
    fprintf(fp, "          <DataItem Dimensions=\"%zu", n);
    if (ncols)
        fprintf(fp, " %zu", ncols);
    fprintf(fp, "\" NumberType=\"Float\" Precision=\"%zu\" Format=\"HDF\">", precision);
    xml_text(fp, file);
    fprintf(fp, ":%s</DataItem>\n", dataset);
}

/* Open a float dataset of the expected shape; its element size into *prec.
 * 0: present, 1: absent, -SPH_ERR_FORMAT: anything else (message set). */
static int float_dataset(xdmf_ctx *x, hid_t loc, const char *group, const char *name,
                         size_t n, size_t ncols, size_t *prec, const char *snap)
{
    int st;
    char why[SPH_ERRMSG_LEN];
    hid_t d = h5u_open_dataset_checked(loc, name, n, ncols, 0, 0, &st, why, sizeof why);
    if (d < 0) {
        if (st == H5U_EMISSING)
            return 1;
        return -xfail(x, SPH_ERR_FORMAT, "snapshot '%s': /%s: %s", snap, group, why);
    }
    hid_t t = H5Dget_type(d);
    size_t size = t >= 0 ? H5Tget_size(t) : 0;
    if (t >= 0)
        H5Tclose(t);
    H5Dclose(d);
    if (size != 4 && size != 8)
        return -xfail(x, SPH_ERR_FORMAT,
                      "snapshot '%s': /%s/%s is neither float32 nor float64", snap, group,
                      name);
    *prec = size;
    return 0;
}

/* One Uniform grid for snapshot path (resolved as real); *dim0 is the first
 * snapshot's dimension (0 before it). */
static int write_grid(xdmf_ctx *x, FILE *fp, size_t index, const char *path,
                      const char *ref, int *dim0)
{
    char why[SPH_ERRMSG_LEN];
    int rc = SPH_OK;
    hid_t file = H5I_INVALID_HID, hg = H5I_INVALID_HID, pg = H5I_INVALID_HID;
    hid_t zg = H5I_INVALID_HID;
    int chk = h5u_check_file(path, why, sizeof why);
    if (chk)
        return xfail(x, chk, "snapshot '%s': %s", path, why);
    hid_t fapl = h5u_fapl();
    if (fapl >= 0)
        file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
    if (file < 0)
        h5u_error_text(why, sizeof why); /* before H5Pclose clears the stack */
    if (fapl >= 0)
        H5Pclose(fapl);
    if (file < 0) {
        return xfail(x, SPH_ERR_FORMAT, "snapshot '%s': damaged HDF5 file: %s", path, why);
    }
    long version = 0, dim = 0, n = 0;
    double time = 0.0;
    hg = h5u_open_group(file, SNAP_HEADER, why, sizeof why);
    if (hg < 0 ||
        h5u_read_attr_long(hg, "format_version", &version, why, sizeof why) != H5U_OK ||
        h5u_read_attr_long(hg, "dim", &dim, why, sizeof why) != H5U_OK ||
        h5u_read_attr_long(hg, "n", &n, why, sizeof why) != H5U_OK ||
        h5u_read_attr_double(hg, "time", &time, why, sizeof why) != H5U_OK) {
        rc = xfail(x, SPH_ERR_FORMAT, "snapshot '%s' is not a libsph snapshot: %s", path, why);
        goto done;
    }
    if (version != SNAP_FORMAT_VERSION || dim < 1 || dim > 3 || n < 0) {
        rc = xfail(x, SPH_ERR_FORMAT,
                   "snapshot '%s': unsupported header (format_version %ld, dim %ld, n %ld)",
                   path, version, dim, n);
        goto done;
    }
    if (*dim0 && dim != *dim0) {
        rc = xfail(x, SPH_ERR_FORMAT,
                   "snapshot '%s' has dim %ld, but the first snapshot has dim %d", path, dim,
                   *dim0);
        goto done;
    }
    *dim0 = (int)dim;
    size_t un = (size_t)n, ud = (size_t)dim, prec = 8;
    pg = h5u_open_group(file, SNAP_PARTICLES, why, sizeof why);
    if (pg < 0) {
        rc = xfail(x, SPH_ERR_FORMAT, "snapshot '%s' is not a libsph snapshot: %s", path, why);
        goto done;
    }
    int got = float_dataset(x, pg, SNAP_PARTICLES, "position", un, ud, &prec, path);
    if (got != 0) {
        rc = got < 0 ? -got : xfail(x, SPH_ERR_FORMAT, "snapshot '%s' has no /%s/position",
                                    path, SNAP_PARTICLES);
        goto done;
    }

    fprintf(fp, "      <Grid Name=\"snapshot_%06zu\" GridType=\"Uniform\">\n", index);
    fprintf(fp, "        <Time Value=\"%.17g\"/>\n", time);
    fprintf(fp,
            "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" "
            "NodesPerElement=\"1\"/>\n",
            un);
    if (dim == 1) {
        size_t zprec = 8;
        zg = h5u_open_group(file, SNAP_XDMF, why, sizeof why);
        got = zg < 0 ? 1
                     : float_dataset(x, zg, SNAP_XDMF, SNAP_XDMF_ZEROS, un, 0, &zprec, path);
        if (got != 0) {
            rc = got < 0 ? -got
                         : xfail(x, SPH_ERR_FORMAT, "1D snapshot '%s' has no /%s/%s", path,
                                 SNAP_XDMF, SNAP_XDMF_ZEROS);
            goto done;
        }
        fprintf(fp, "        <Geometry GeometryType=\"X_Y_Z\">\n");
        data_item(fp, un, 1, prec, ref, "/" SNAP_PARTICLES "/position");
        data_item(fp, un, 0, zprec, ref, "/" SNAP_XDMF "/" SNAP_XDMF_ZEROS);
        data_item(fp, un, 0, zprec, ref, "/" SNAP_XDMF "/" SNAP_XDMF_ZEROS);
    } else {
        fprintf(fp, "        <Geometry GeometryType=\"%s\">\n", dim == 2 ? "XY" : "XYZ");
        data_item(fp, un, ud, prec, ref, "/" SNAP_PARTICLES "/position");
    }
    fprintf(fp, "        </Geometry>\n");

    for (size_t f = 0; f < sph_field_count(); f++) {
        const sph_field_info *info = sph_field_at(f);
        int vector = info->components == 0;
        size_t nc = vector ? ud : (size_t)info->components;
        size_t cols = (vector || nc > 1) ? nc : 0;
        got = float_dataset(x, pg, SNAP_PARTICLES, info->name, un, cols, &prec, path);
        if (got < 0) {
            rc = -got;
            goto done;
        }
        if (got > 0)
            continue; /* a field this snapshot does not have */
        const char *type = nc == 1 ? "Scalar" : nc == 3 ? "Vector" : "Matrix";
        fprintf(fp, "        <Attribute Name=\"");
        xml_text(fp, info->name);
        fprintf(fp, "\" AttributeType=\"%s\" Center=\"Node\">\n", type);
        char dataset[320];
        snprintf(dataset, sizeof dataset, "/%s/%s", SNAP_PARTICLES, info->name);
        data_item(fp, un, cols, prec, ref, dataset);
        fprintf(fp, "        </Attribute>\n");
    }
    fprintf(fp, "      </Grid>\n");
done:
    if (zg >= 0)
        H5Gclose(zg);
    if (pg >= 0)
        H5Gclose(pg);
    if (hg >= 0)
        H5Gclose(hg);
    H5Fclose(file);
    return rc;
}

SPH_API int sph_write_xdmf(const char *xdmf_path, size_t nsnapshots,
                           const char *const *snapshot_paths, char *err, size_t errlen)
{
    xdmf_ctx x = {err, errlen};
    if (err && errlen)
        err[0] = '\0';
    if (!xdmf_path || (nsnapshots > 0 && !snapshot_paths))
        return xfail(&x, SPH_ERR_NULL, "sph_write_xdmf: xdmf_path and snapshot_paths must "
                                       "not be NULL");
    for (size_t k = 0; k < nsnapshots; k++)
        if (!snapshot_paths[k])
            return xfail(&x, SPH_ERR_NULL, "sph_write_xdmf: snapshot_paths[%zu] is NULL", k);
    if (!xdmf_path[0])
        return xfail(&x, SPH_ERR_IO, "sph_write_xdmf: empty path");

    int rc = SPH_OK, created = 0;
    FILE *fp = NULL;
    char *xdir = NULL, *real = NULL;
    size_t plen = strlen(xdmf_path);
    char *tmp = malloc(plen + 5);
    char *dir = folder_of(xdmf_path);
    if (!tmp || !dir) {
        free(tmp);
        free(dir);
        return xfail(&x, SPH_ERR_NOMEM, "sph_write_xdmf: out of memory");
    }
    memcpy(tmp, xdmf_path, plen);
    memcpy(tmp + plen, ".tmp", 5);
    xdir = realpath(dir, NULL);
    if (!xdir) {
        rc = xfail(&x, SPH_ERR_IO, "XDMF file '%s': folder '%s': %s", xdmf_path, dir,
                   strerror(errno));
        goto out;
    }
    fp = fopen(tmp, "w");
    if (!fp) {
        rc = xfail(&x, SPH_ERR_IO, "XDMF file '%s': cannot create '%s': %s", xdmf_path, tmp,
                   strerror(errno));
        goto out;
    }
    created = 1;
    fprintf(fp, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
                "  <Domain>\n"
                "    <Grid Name=\"particles\" GridType=\"Collection\" "
                "CollectionType=\"Temporal\">\n");
    h5u_guard guard;
    h5u_lock(&guard);
    int dim0 = 0;
    for (size_t k = 0; k < nsnapshots && rc == SPH_OK; k++) {
        const char *path = snapshot_paths[k];
        real = realpath(path, NULL);
        if (!real) {
            rc = xfail(&x, SPH_ERR_IO, "snapshot '%s': cannot open: %s", path, strerror(errno));
            break;
        }
        rc = write_grid(&x, fp, k, path, reference_name(xdir, real), &dim0);
        free(real);
        real = NULL;
    }
    h5u_unlock(&guard);
    if (rc)
        goto out;
    fprintf(fp, "    </Grid>\n  </Domain>\n</Xdmf>\n");
    if (fflush(fp) != 0 || ferror(fp)) {
        rc = xfail(&x, SPH_ERR_IO, "XDMF file '%s': writing '%s' failed: %s", xdmf_path, tmp,
                   strerror(errno));
        goto out;
    }
    if (fsync(fileno(fp)) != 0 && errno != EINVAL) {
        rc = xfail(&x, SPH_ERR_IO, "XDMF file '%s': syncing '%s' failed: %s", xdmf_path, tmp,
                   strerror(errno));
        goto out;
    }
    int cerr = fclose(fp);
    fp = NULL;
    if (cerr != 0) {
        rc = xfail(&x, SPH_ERR_IO, "XDMF file '%s': closing '%s' failed: %s", xdmf_path, tmp,
                   strerror(errno));
        goto out;
    }
    if (rename(tmp, xdmf_path) != 0) {
        rc = xfail(&x, SPH_ERR_IO, "XDMF file '%s': rename from '%s' failed: %s", xdmf_path,
                   tmp, strerror(errno));
        goto out;
    }
out:
    if (fp)
        fclose(fp);
    if (rc && created)
        remove(tmp); /* never leave a half or orphaned index behind */
    free(real);
    free(xdir);
    free(dir);
    free(tmp);
    return rc;
}
