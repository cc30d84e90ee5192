/*
 * fuzz_params.c - libFuzzer target: the parameter and option setters.
 *
 * The input is a dimension (1..3 mostly, sometimes 0 or 4) and a list of
 * operations: sph_set_param / sph_get_param / sph_param_info by a known key
 * (index into sph_param_key) or a fuzzed string, with a fuzzed double;
 * sph_set_option / sph_get_option by known or fuzzed key and value (and a
 * fuzzed buffer length); sph_set_kernel / sph_set_eos by known or fuzzed
 * name.  Then a small lattice is added, sph_init runs, the same operations
 * are applied again (after init: the frozen keys must be refused) and a few
 * steps are taken.  Every call must return a status; nothing may crash,
 * leak or be undefined, and the error text must be NUL-terminated.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fuzz_input.h"
#include "sph/sph.h"

static const char *const option_values[] = {
    "continuity", "summation", "normalized", "single_step", "two_step", "none",
    "leapfrog", "midpoint", "scaling", "absolute", "short", "long",
    "x", "y", "z", "xy", "yz", "xz", "xyz", "zyx", "", "xx"};
#define NVALUES (sizeof option_values / sizeof option_values[0])

static void check_message(const sph_sim *sim)
{
    const char *msg = sph_last_error(sim);
    if (!msg || strlen(msg) >= 4096)
        abort();
}

static void apply_ops(sph_sim *sim, fuzz_input in)
{
    char key[40], value[40], buf[40];
    int nops = 0;
    while (fi_left(&in) && nops++ < 64) {
        unsigned op = fi_u8(&in);
        const char *k;
        size_t nkeys = 0;
        while (sph_param_key(sim, nkeys))
            nkeys++;
        switch (op % 9u) {
        case 0: /* known parameter key, fuzzed value */
            k = sph_param_key(sim, fi_u8(&in) % (nkeys ? nkeys : 1));
            if (k) {
                snprintf(key, sizeof key, "%s", k);
                sph_set_param(sim, key, fi_double(&in));
            }
            break;
        case 1: /* fuzzed key */
            sph_set_param(sim, fi_string(&in, key, sizeof key), fi_double(&in));
            break;
        case 2: { /* get / info */
            k = (fi_u8(&in) & 1u) ? sph_param_key(sim, fi_u8(&in) % (nkeys ? nkeys : 1))
                                  : fi_string(&in, key, sizeof key);
            if (!k)
                break;
            snprintf(buf, sizeof buf, "%s", k);
            double v, lo, hi, def;
            const char *desc;
            sph_get_param(sim, buf, &v);
            if (sph_param_info(sim, buf, &lo, &hi, &def, &desc) == SPH_OK && !desc)
                abort();
            break;
        }
        case 3: { /* known option key, known or fuzzed value */
            const char *ok = sph_option_key(fi_u8(&in) % 6u);
            unsigned sel = fi_u8(&in);
            const char *v = (sel & 1u) ? option_values[(sel >> 1) % NVALUES]
                                       : fi_string(&in, value, sizeof value);
            if (ok)
                sph_set_option(sim, ok, v);
            break;
        }
        case 4: /* fuzzed option key and value */
            fi_string(&in, key, sizeof key);
            sph_set_option(sim, key, fi_string(&in, value, sizeof value));
            break;
        case 5: { /* get_option with a fuzzed buffer length */
            const char *ok = (fi_u8(&in) & 1u) ? sph_option_key(fi_u8(&in) % 7u)
                                               : fi_string(&in, key, sizeof key);
            size_t len = fi_u8(&in) % sizeof buf;
            memset(buf, 'Z', sizeof buf);
            if (ok && sph_get_option(sim, ok, buf, len) == SPH_OK &&
                memchr(buf, '\0', len) == NULL)
                abort(); /* success must leave a terminated string in len */
            break;
        }
        case 6: { /* kernel by registry index or fuzzed name */
            unsigned sel = fi_u8(&in);
            const sph_kernel_type *kt = sph_kernel_at(sel % (sph_kernel_count() + 1));
            sph_set_kernel(sim, (sel & 128u) || !kt ? fi_string(&in, key, sizeof key)
                                                    : sph_kernel_type_name(kt));
            break;
        }
        case 7: { /* EOS by registry index or fuzzed name */
            unsigned sel = fi_u8(&in);
            const sph_eos_type *et = sph_eos_at(sel % (sph_eos_count() + 1));
            sph_set_eos(sim, (sel & 128u) || !et ? fi_string(&in, key, sizeof key)
                                                 : sph_eos_type_name(et));
            break;
        }
        default: /* NULL arguments */
            sph_set_param(sim, NULL, 1.0);
            sph_set_option(sim, "density", NULL);
            sph_get_option(sim, "density", NULL, 4);
            break;
        }
        check_message(sim);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    unsigned head = fi_u8(&in);
    int dim = (head & 0x80u) ? (int)(head % 5u) : (int)(head % 3u) + 1;
    unsigned steps = fi_u8(&in) % 4u;
    sph_sim *sim = NULL;
    int rc = sph_sim_create(dim, &sim);
    if (rc != SPH_OK) {
        if (sim) {
            check_message(sim);
            apply_ops(sim, in);      /* a failed handle refuses everything */
        }
        sph_sim_destroy(&sim);
        return 0;
    }
    sph_set_param(sim, "h", 1.0);    /* a default the ops may override */
    apply_ops(sim, in);
    /* 3^dim particles, spacing 1 (the drop2d spacing) */
    enum { NS = 3 };
    double pos[27 * 3], m[27], T[27];
    size_t n = 0;
    for (int i = 0; i < (dim > 2 ? NS : 1); i++)
        for (int j = 0; j < (dim > 1 ? NS : 1); j++)
            for (int k = 0; k < NS; k++) {
                double c[3] = {k, j, i};
                for (int d = 0; d < dim; d++)
                    pos[n * (size_t)dim + (size_t)d] = c[d];
                m[n] = 1.0;
                T[n] = 0.2;
                n++;
            }
    sph_add_particles(sim, n, pos, NULL, m, T);
    check_message(sim);
    if (sph_init(sim) == SPH_OK) {
        apply_ops(sim, in);
        if (sph_step(sim, (long)steps) != SPH_OK)
            check_message(sim);
        sph_diag diag;
        diag.size = sizeof diag;
        sph_diagnostics(sim, &diag);
    }
    check_message(sim);
    sph_sim_destroy(&sim);
    return 0;
}
