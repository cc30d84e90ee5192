/* eos_registry.h - private view of the EOS registry. */
#ifndef SPH_EOS_REGISTRY_H
#define SPH_EOS_REGISTRY_H

#include <stddef.h>
#include "sph/sph_plugin.h"

int eos_table_check(const sph_eos_type *e, char *err, size_t errlen);
/* Comma-separated names of every registered EOS, for error messages. */
void eos_names_list(char *buf, size_t len);
/* Index of parameter key in e's param_names, or -1. */
int eos_param_index(const sph_eos_type *e, const char *key);

/* Whether e is one of libsph's own tables.  Built-in array functions are
 * pure and reentrant, so eos_update may call them on chunks of particles
 * from several threads; a user table is called once with every particle
 * (its functions may not be thread-safe, and a Python callback would
 * serialise on the GIL anyway). */
int eos_is_builtin(const sph_eos_type *e);

#endif
