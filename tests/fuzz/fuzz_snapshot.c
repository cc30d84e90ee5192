/*
 * fuzz_snapshot.c - libFuzzer target: the snapshot reader
 * (libsph/src/io/snapshot_read.c) on damaged files.
 *
 * The input is a whole file: seeds are real snapshots (tests/fuzz/corpus/
 * snapshot), which libFuzzer mutates.  The target writes it to a scratch
 * file and calls sph_read_snapshot on it, then on a truncated copy (a
 * prefix whose length depends on the content).  A file that reads back must
 * be a usable simulation: one step, a write and a second read must work or
 * fail with a status.  Every failure must hand back a failed handle with a
 * message (or NULL for out of memory) and the status codes the API
 * documents for files.
 *
 * HDF5 1.10 leaks some of its own allocations when it gives up on a damaged
 * header: tests/fuzz/lsan.supp suppresses leaks inside libhdf5 (never
 * inside libsph), and allocator_may_return_null=1 lets a damaged size field
 * fail an allocation as NULL instead of aborting (see tools/fuzz.sh).
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "sph/sph.h"

static char path_in[512], path_out[512];

static void scratch_paths(void)
{
    if (path_in[0])
        return;
    const char *dir = getenv("FUZZ_TMPDIR");
    if (!dir || !*dir)
        dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(path_in, sizeof path_in, "%s/sph_fuzz_snapshot_%ld.h5", dir, (long)getpid());
    snprintf(path_out, sizeof path_out, "%s/sph_fuzz_snapshot_%ld_out.h5", dir,
             (long)getpid());
}

static int write_file(const char *path, const uint8_t *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    int ok = fwrite(data, 1, size, f) == size;
    return fclose(f) == 0 && ok ? 0 : -1;
}

static void expect_file_status(int rc)
{
    switch (rc) {
    case SPH_OK: case SPH_ERR_IO: case SPH_ERR_FORMAT: case SPH_ERR_NOMEM:
    case SPH_ERR_UNKNOWN_KERNEL: case SPH_ERR_UNKNOWN_EOS:
        return;
    default:
        fprintf(stderr, "sph_read_snapshot returned %d (%s)\n", rc, sph_strerror(rc));
        abort();
    }
}

static void read_one(const uint8_t *data, size_t size)
{
    if (write_file(path_in, data, size))
        return;
    sph_sim *sim = NULL;
    int rc = sph_read_snapshot(path_in, &sim);
    expect_file_status(rc);
    if (rc != SPH_OK) {
        if (rc != SPH_ERR_NOMEM && (!sim || !sph_last_error(sim)[0]))
            abort(); /* a failure carries its message */
        if (sim && sph_step(sim, 1) != SPH_ERR_STATE)
            abort(); /* a failed handle refuses everything */
        sph_sim_destroy(&sim);
        return;
    }
    if (!sim)
        abort();
    /* a snapshot that reads back is a usable simulation */
    size_t n = sph_count(sim);
    if (n <= 4096)
        sph_step(sim, 1);
    sph_diag diag;
    diag.size = sizeof diag;
    sph_diagnostics(sim, &diag);
    if (sph_write_snapshot(sim, path_out) == SPH_OK) {
        sph_sim *again = NULL;
        rc = sph_read_snapshot(path_out, &again);
        if (rc != SPH_OK && rc != SPH_ERR_NOMEM) {
            fprintf(stderr, "re-reading a written snapshot failed: %s\n",
                    again ? sph_last_error(again) : "?");
            abort();
        }
        sph_sim_destroy(&again);
        remove(path_out);
    }
    sph_sim_destroy(&sim);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    scratch_paths();
    read_one(data, size);
    if (size > 1) {
        /* a truncated copy, cut at a point the content picks */
        uint32_t hsh = 2166136261u;
        for (size_t k = 0; k < size; k += 1 + size / 64)
            hsh = (hsh ^ data[k]) * 16777619u;
        read_one(data, (size_t)(hsh % size));
    }
    remove(path_in);
    return 0;
}
