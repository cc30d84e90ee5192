/* kernel_registry.h - private view of the kernel registry. */
#ifndef SPH_KERNEL_REGISTRY_H
#define SPH_KERNEL_REGISTRY_H

#include <stddef.h>
#include "sph/sph_plugin.h"

/* Check a table's consistency; on failure write a message into err. */
int kernel_table_check(const sph_kernel_type *k, char *err, size_t errlen);
/* Comma-separated names of every registered kernel, for error messages. */
void kernel_names_list(char *buf, size_t len);

#endif
