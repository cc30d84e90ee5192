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

#endif
