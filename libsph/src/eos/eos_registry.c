/*
 * eos_registry.c - the process-wide list of equation-of-state tables.
 *
 * Built-in tables come first, in the order of the generated
 * sph_builtin_eoss[] (tools/build/gen_registry.py); user tables registered
 * with sph_eos_register follow in registration order.  The user list is
 * append-only and tables must outlive the process, so a pointer handed out
 * by sph_eos_at/find stays valid forever; the mutex only guards the slots
 * and the count against concurrent registration.
 */
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "eos/eos_registry.h"
#include "base/message.h"

#define EOS_USER_MAX 64

extern const sph_eos_type *const sph_builtin_eoss[];
extern const size_t sph_builtin_eos_count;

/* The only mutable state: guarded by eos_lock. */
static pthread_mutex_t eos_lock = PTHREAD_MUTEX_INITIALIZER;
static const sph_eos_type *eos_user[EOS_USER_MAX];
static size_t eos_user_count;

/* message_set into the caller's optional buffer err / errlen. */
#define EOS_ERR(...) message_set(err, errlen, __VA_ARGS__)

/* Registry keys share the vocabulary of the TOML files and the Python
 * front end, so they are restricted like kernel names: [a-z0-9_]+. */
static int eos_name_ok(const char *name)
{
    const char *s;
    if (!name || !*name)
        return 0;
    for (s = name; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') ||
              *s == '_'))
            return 0;
    return 1;
}

/* Parameter names must be present, non-empty and distinct, or a key would
 * be unreachable through sph_set_param. */
static int eos_params_check(const sph_eos_type *e, char *err, size_t errlen)
{
    int i, j;
    if (e->nparams == 0)
        return 0;
    if (!e->param_names || !e->param_defaults || !e->param_min ||
        !e->param_max) {
        EOS_ERR("EOS '%s': nparams = %d but a parameter array is NULL",
                e->name, e->nparams);
        return SPH_ERR_TABLE;
    }
    for (i = 0; i < e->nparams; i++) {
        const char *key = e->param_names[i];
        double lo = e->param_min[i], hi = e->param_max[i];
        double def = e->param_defaults[i];
        if (!key || !*key) {
            EOS_ERR("EOS '%s': parameter %d has no name", e->name, i);
            return SPH_ERR_TABLE;
        }
        for (j = 0; j < i; j++)
            if (strcmp(key, e->param_names[j]) == 0) {
                EOS_ERR("EOS '%s': parameter name '%s' appears twice",
                        e->name, key);
                return SPH_ERR_TABLE;
            }
        /* Written so that NaN anywhere fails too. */
        if (!(lo <= def && def <= hi)) {
            EOS_ERR("EOS '%s': default of parameter '%s' (%g) is outside "
                    "its range [%g, %g]", e->name, key, def, lo, hi);
            return SPH_ERR_TABLE;
        }
    }
    return 0;
}

int eos_table_check(const sph_eos_type *e, char *err, size_t errlen)
{
    if (!e) {
        EOS_ERR("EOS table is NULL");
        return SPH_ERR_NULL;
    }
    /* Older versions stay valid (slots are only appended); a newer one has
     * slots this library would ignore. */
    if (e->version < 1 || e->version > SPH_EOS_TABLE_VERSION) {
        EOS_ERR("EOS table version %d not supported (this libsph reads 1..%d)",
                e->version, SPH_EOS_TABLE_VERSION);
        return SPH_ERR_TABLE;
    }
    if (!eos_name_ok(e->name)) {
        EOS_ERR("EOS name '%s' is invalid: it must be non-empty [a-z0-9_]+",
                e->name ? e->name : "(null)");
        return SPH_ERR_TABLE;
    }
    if (e->nparams < 0 || e->nparams > SPH_EOS_MAX_PARAMS) {
        EOS_ERR("EOS '%s': nparams = %d, must be 0..%d", e->name, e->nparams,
                SPH_EOS_MAX_PARAMS);
        return SPH_ERR_TABLE;
    }
    if (!e->pressure || !e->temperature || !e->energy) {
        EOS_ERR("EOS '%s': the pressure, temperature and energy functions "
                "are required", e->name);
        return SPH_ERR_TABLE;
    }
    return eos_params_check(e, err, errlen);
}

int eos_is_builtin(const sph_eos_type *e)
{
    for (size_t i = 0; i < sph_builtin_eos_count; i++)
        if (sph_builtin_eoss[i] == e)
            return 1;
    return 0;
}

/* Lookup by name among built-ins and user tables; the caller holds
 * eos_lock. */
static const sph_eos_type *eos_find_locked(const char *name)
{
    size_t i;
    for (i = 0; i < sph_builtin_eos_count; i++)
        if (strcmp(sph_builtin_eoss[i]->name, name) == 0)
            return sph_builtin_eoss[i];
    for (i = 0; i < eos_user_count; i++)
        if (strcmp(eos_user[i]->name, name) == 0)
            return eos_user[i];
    return NULL;
}

SPH_API const sph_eos_type *sph_eos_find(const char *name)
{
    const sph_eos_type *e;
    if (!name)
        return NULL;
    pthread_mutex_lock(&eos_lock);
    e = eos_find_locked(name);
    pthread_mutex_unlock(&eos_lock);
    return e;
}

SPH_API size_t sph_eos_count(void)
{
    size_t n;
    pthread_mutex_lock(&eos_lock);
    n = sph_builtin_eos_count + eos_user_count;
    pthread_mutex_unlock(&eos_lock);
    return n;
}

SPH_API const sph_eos_type *sph_eos_at(size_t index)
{
    const sph_eos_type *e = NULL;
    if (index < sph_builtin_eos_count)
        return sph_builtin_eoss[index];
    index -= sph_builtin_eos_count;
    pthread_mutex_lock(&eos_lock);
    if (index < eos_user_count)
        e = eos_user[index];
    pthread_mutex_unlock(&eos_lock);
    return e;
}

SPH_API const char *sph_eos_type_name(const sph_eos_type *e)
{
    return e ? e->name : NULL;
}

SPH_API int sph_eos_register(const sph_eos_type *eos, char *err,
                             size_t errlen)
{
    int rc = eos_table_check(eos, err, errlen);
    if (rc)
        return rc;
    pthread_mutex_lock(&eos_lock);
    if (eos_find_locked(eos->name)) {
        rc = SPH_ERR_TABLE;
        EOS_ERR("an EOS named '%s' is already registered", eos->name);
    } else if (eos_user_count == EOS_USER_MAX) {
        rc = SPH_ERR_TABLE;
        EOS_ERR("cannot register EOS '%s': at most %d user EOS tables",
                eos->name, EOS_USER_MAX);
    } else {
        eos_user[eos_user_count++] = eos;
    }
    pthread_mutex_unlock(&eos_lock);
    if (rc == 0 && err && errlen)
        err[0] = '\0';
    return rc;
}

/* Appends s to buf (capacity len, currently used *pos), truncating. */
static void eos_append(char *buf, size_t len, size_t *pos, const char *s)
{
    size_t room = len - *pos - 1, n = strlen(s);
    if (n > room)
        n = room;
    memcpy(buf + *pos, s, n);
    *pos += n;
    buf[*pos] = '\0';
}

void eos_names_list(char *buf, size_t len)
{
    size_t i, n, pos = 0;
    if (!buf || len == 0)
        return;
    buf[0] = '\0';
    n = sph_eos_count();
    for (i = 0; i < n; i++) {
        const sph_eos_type *e = sph_eos_at(i);
        if (!e)
            break;
        if (i)
            eos_append(buf, len, &pos, ", ");
        eos_append(buf, len, &pos, e->name);
    }
}

int eos_param_index(const sph_eos_type *e, const char *key)
{
    int i;
    if (!e || !key || !e->param_names)
        return -1;
    for (i = 0; i < e->nparams; i++)
        if (e->param_names[i] && strcmp(e->param_names[i], key) == 0)
            return i;
    return -1;
}
