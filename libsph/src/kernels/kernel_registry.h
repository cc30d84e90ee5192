/* kernel_registry.h - private view of the kernel registry. */
#ifndef SPH_KERNEL_REGISTRY_H
#define SPH_KERNEL_REGISTRY_H

#include <stddef.h>
#include "sph/sph_plugin.h"

/*
 * f, f', f'' of a table through the version-2 context slots where a table
 * has them, the plain slots otherwise.  Every call libsph makes into a
 * kernel table goes through these (never read a _ctx slot of a version-1
 * table: its struct ends before them).
 */
static inline int kernel_has_ctx(const sph_kernel_type *k)
{
    return k->version >= 2;
}

static inline int kernel_has_f(const sph_kernel_type *k)
{
    return (kernel_has_ctx(k) && k->f_ctx) || k->f;
}

static inline int kernel_has_df(const sph_kernel_type *k)
{
    return (kernel_has_ctx(k) && k->df_ctx) || k->df;
}

static inline int kernel_has_d2f(const sph_kernel_type *k)
{
    return (kernel_has_ctx(k) && k->d2f_ctx) || k->d2f;
}

/* callers check kernel_has_f (kernel_has_df, ...) first */
static inline double kernel_f(const sph_kernel_type *k, double R)
{
    return kernel_has_ctx(k) && k->f_ctx ? k->f_ctx(k, R) : k->f(R);
}

static inline double kernel_df(const sph_kernel_type *k, double R)
{
    return kernel_has_ctx(k) && k->df_ctx ? k->df_ctx(k, R) : k->df(R);
}

static inline double kernel_d2f(const sph_kernel_type *k, double R)
{
    return kernel_has_ctx(k) && k->d2f_ctx ? k->d2f_ctx(k, R) : k->d2f(R);
}

/* Check a table's consistency; on failure write a message into err. */
int kernel_table_check(const sph_kernel_type *k, char *err, size_t errlen);
/* Comma-separated names of every registered kernel, for error messages. */
void kernel_names_list(char *buf, size_t len);

#endif
