/*
 * test_faults.c - faults never lose data (issue 7):
 *
 *   - an output folder that does not exist, a path under a regular file:
 *     SPH_ERR_IO naming the path, nothing left behind, the earlier snapshot
 *     intact;
 *   - the process killed (SIGKILL) at random moments while it loops writing
 *     snapshots: the snapshot under the final name is always complete,
 *     readable and resumable (sph_read_snapshot + sph_step);
 *   - blow-ups: the density reaching 1/b, a non-finite velocity, the
 *     adaptive step collapsing below dt_min: SPH_ERR_UNSTABLE whose message
 *     names the step, the particle and the quantity, and the last good state
 *     is kept, writable and reads back.
 *
 * With the argument "tmpfs" (the test faults_tmpfs) it needs root: in a
 * private mount namespace it mounts a small tmpfs and fills it (ENOSPC) and
 * remounts it read-only (EROFS): SPH_ERR_IO, every earlier snapshot intact
 * and readable, no "*.tmp" left.  Without the privilege it exits 77 (meson:
 * skipped) saying why.
 */
#define _GNU_SOURCE
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include "check.h"
#include "sph/sph.h"

/* drop2d's set-up on an ns x ns block */
static sph_sim *make_drop(int ns, double dt)
{
    sph_sim *sim = NULL;
    if (sph_sim_create(2, &sim) != SPH_OK)
        return NULL;
    /* threads = 1: the kill test forks, and OpenMP's pool does not survive
     * a fork */
    const char *keys[] = {"h", "H", "eta", "zeta", "kappa", "dt", "threads"};
    const double vals[] = {1.0, 2.0, 1.0, 0.1, 5.0, dt, 1.0};
    for (int k = 0; k < 7; k++)
        sph_set_param(sim, keys[k], vals[k]);
    size_t n = (size_t)ns * (size_t)ns;
    double *pos = malloc(2 * n * sizeof *pos), *m = malloc(n * sizeof *m),
           *T = malloc(n * sizeof *T);
    for (size_t i = 0; pos && m && T && i < n; i++) {
        pos[2 * i] = (double)(i % (size_t)ns);
        pos[2 * i + 1] = (double)(i / (size_t)ns);
        m[i] = 1.0;
        T[i] = 0.2;
    }
    int rc = pos && m && T ? sph_add_particles(sim, n, pos, NULL, m, T) : SPH_ERR_NOMEM;
    free(pos);
    free(m);
    free(T);
    if (rc == SPH_OK)
        rc = sph_init(sim);
    if (rc != SPH_OK) {
        fprintf(stderr, "make_drop: %s\n", sph_last_error(sim));
        sph_sim_destroy(&sim);
    }
    return sim;
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Read a snapshot back; returns its step, or -1 (and says why). */
static long read_step(const char *path)
{
    sph_sim *s = NULL;
    int rc = sph_read_snapshot(path, &s);
    long step = rc == SPH_OK ? sph_step_count(s) : -1;
    if (rc != SPH_OK)
        fprintf(stderr, "    read %s: %s\n", path, s ? sph_last_error(s) : "no memory");
    sph_sim_destroy(&s);
    return step;
}

/* Files ending in ".tmp" in dir. */
static int count_tmp(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        n += len > 4 && strcmp(e->d_name + len - 4, ".tmp") == 0;
    }
    if (d)
        closedir(d);
    return n;
}

static char scratch[256];

static void make_scratch(void)
{
    snprintf(scratch, sizeof scratch, "%s/sph_faults_XXXXXX",
             getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    if (!mkdtemp(scratch)) {
        perror("mkdtemp");
        exit(1);
    }
}

static void remove_tree(const char *dir)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
}

/* ---- unwritable output ---------------------------------------------------- */

static void unwritable_output(void)
{
    sph_sim *sim = make_drop(6, 0.01);
    CHECK(sim != NULL);
    if (!sim)
        return;
    char good[512], path[512];
    snprintf(good, sizeof good, "%s/good.h5", scratch);
    CHECK_OK(sph_write_snapshot(sim, good));
    CHECK_OK(sph_step(sim, 2));

    /* a folder that does not exist */
    snprintf(path, sizeof path, "%s/no/such/folder/snap.h5", scratch);
    int rc = sph_write_snapshot(sim, path);
    CHECK_MSG(rc == SPH_ERR_IO, "rc %d: %s", rc, sph_last_error(sim));
    CHECK_MSG(strstr(sph_last_error(sim), path) != NULL, "message: %s", sph_last_error(sim));
    printf("missing folder: %s\n", sph_last_error(sim));

    /* a path below a regular file (ENOTDIR): also what root meets */
    snprintf(path, sizeof path, "%s/good.h5/snap.h5", scratch);
    rc = sph_write_snapshot(sim, path);
    CHECK_MSG(rc == SPH_ERR_IO, "rc %d: %s", rc, sph_last_error(sim));
    CHECK(strstr(sph_last_error(sim), "good.h5/snap.h5") != NULL);

    /* a folder without write permission: root ignores the mode bits, so
     * this part only runs for other users (faults_tmpfs covers root) */
    char ro[400];
    snprintf(ro, sizeof ro, "%s/readonly", scratch);
    CHECK(mkdir(ro, 0555) == 0);
    snprintf(path, sizeof path, "%s/snap.h5", ro);
    if (geteuid() != 0) {
        rc = sph_write_snapshot(sim, path);
        CHECK_MSG(rc == SPH_ERR_IO, "rc %d: %s", rc, sph_last_error(sim));
        CHECK(strstr(sph_last_error(sim), "snap.h5") != NULL);
    } else {
        printf("read-only folder by mode: skipped as root (faults_tmpfs remounts read-only)\n");
    }
    chmod(ro, 0755);

    /* the earlier snapshot is intact, and no temporary file is left */
    CHECK(read_step(good) == 0);
    CHECK(count_tmp(scratch) == 0);
    /* the simulation is still usable after the failures */
    CHECK_OK(sph_step(sim, 1));
    CHECK(sph_step_count(sim) == 3);
    sph_sim_destroy(&sim);
}

/* ---- killed while writing ------------------------------------------------- */

/* The child: loop { step; write snapshot to path } for ever, telling the
 * parent after the first complete write. */
static void writer_child(const char *path, int fd)
{
    sph_sim *sim = make_drop(16, 0.01);
    if (!sim)
        _exit(3);
    int told = 0;
    for (;;) {
        if (sph_step(sim, 1) != SPH_OK || sph_write_snapshot(sim, path) != SPH_OK)
            _exit(4);
        if (!told) {
            char c = 1;
            if (write(fd, &c, 1) != 1)
                _exit(5);
            told = 1;
        }
    }
}

static void killed_while_writing(void)
{
    char path[512];
    snprintf(path, sizeof path, "%s/loop.h5", scratch);
    srand((unsigned)time(NULL) ^ (unsigned)getpid());
    int rounds = 12, resumed = 0, tmp_left = 0;
    long last_step = 0;
    for (int r = 0; r < rounds; r++) {
        int fds[2];
        if (pipe(fds) != 0) {
            CHECK(0);
            return;
        }
        fflush(NULL);
        pid_t pid = fork();
        if (pid == 0) {
            close(fds[0]);
            writer_child(path, fds[1]);
        }
        close(fds[1]);
        char c;
        CHECK(read(fds[0], &c, 1) == 1); /* the first snapshot is complete */
        close(fds[0]);
        /* kill it at a random moment within the next ~150 ms: most land
         * inside sph_write_snapshot, which is most of the loop's time */
        struct timespec ts = {0, (long)(rand() % 150000) * 1000L};
        nanosleep(&ts, NULL);
        kill(pid, SIGKILL);
        int status;
        waitpid(pid, &status, 0);
        CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
        char tmp[600];
        snprintf(tmp, sizeof tmp, "%s.tmp", path);
        tmp_left += file_exists(tmp);
        /* the final name always holds a complete snapshot ... */
        sph_sim *s = NULL;
        int rc = sph_read_snapshot(path, &s);
        CHECK_MSG(rc == SPH_OK, "round %d: %s", r, s ? sph_last_error(s) : "?");
        if (rc == SPH_OK) {
            /* ... from which the run resumes */
            long step = sph_step_count(s);
            CHECK(step >= 1);
            last_step = step;
            rc = sph_step(s, 3);
            CHECK_MSG(rc == SPH_OK, "resume: %s", sph_last_error(s));
            CHECK(sph_step_count(s) == step + 3);
            /* a stale .tmp does not stop the next write */
            CHECK_OK(sph_write_snapshot(s, path));
            resumed += rc == SPH_OK;
        }
        sph_sim_destroy(&s);
        remove(tmp);
    }
    printf("killed while writing: %d rounds, %d resumed, %d left a .tmp (ignored), last "
           "step %ld\n", rounds, resumed, tmp_left, last_step);
    CHECK(resumed == rounds);
}

/* ---- blow-ups ----------------------------------------------------------- */

/* Steps until the first failure; checks the message and the kept state. */
static void blow_up_case(const char *what, sph_sim *sim, const char *quantity,
                         int max_steps)
{
    int rc = SPH_OK;
    long good_step = sph_step_count(sim);
    double good_time = sph_time(sim);
    for (int k = 0; k < max_steps && rc == SPH_OK; k++) {
        good_step = sph_step_count(sim);
        good_time = sph_time(sim);
        rc = sph_step(sim, 1);
    }
    const char *msg = sph_last_error(sim);
    printf("%s: %s\n", what, msg);
    CHECK_MSG(rc == SPH_ERR_UNSTABLE, "%s: rc %d: %s", what, rc, msg);
    char step_text[64];
    snprintf(step_text, sizeof step_text, "step %ld ", good_step + 1);
    CHECK_MSG(strstr(msg, step_text) != NULL, "%s: no '%s' in %s", what, step_text, msg);
    CHECK_MSG(strstr(msg, "particle ") != NULL, "%s: no particle in %s", what, msg);
    CHECK_MSG(strstr(msg, quantity) != NULL, "%s: no '%s' in %s", what, quantity, msg);
    /* the last good state is kept, written and read back */
    CHECK(sph_step_count(sim) == good_step);
    CHECK(sph_time(sim) == good_time);
    char path[512];
    snprintf(path, sizeof path, "%s/last_good.h5", scratch);
    CHECK_OK(sph_write_snapshot(sim, path));
    CHECK(read_step(path) == good_step);
    remove(path);
}

static void blow_ups(void)
{
    /* a collapsing block with far too large a fixed step: density at 1/b */
    sph_sim *sim = make_drop(10, 0.6);
    if (sim) {
        /* without conduction the density gets there before the temperature
         * goes negative */
        CHECK_OK(sph_set_param(sim, "kappa", 0.0));
        CHECK_OK(sph_set_param(sim, "zeta", 0.0));
        blow_up_case("density beyond 1/b", sim, "density", 200);
    }
    sph_sim_destroy(&sim);

    /* conduction with far too large a step: the temperature goes negative
     * (once reported as an EOS pressure failure, SPH_ERR_CALLBACK) */
    sim = make_drop(10, 0.6);
    if (sim)
        blow_up_case("temperature below 0", sim, "temperature", 200);
    sph_sim_destroy(&sim);

    /* a body force beyond the doubles: velocity becomes infinite */
    sim = make_drop(4, 0.01);
    if (sim) {
        CHECK_OK(sph_step(sim, 2));
        double v[2 * 16];
        for (int i = 0; i < 2 * 16; i++)
            v[i] = i % 2 ? -1e300 : 1e300;
        CHECK_OK(sph_set_field(sim, "velocity", v, 2 * 16));
        CHECK_OK(sph_set_param(sim, "dt", 1e10));
        blow_up_case("non-finite state", sim, "is not finite", 5);
    }
    sph_sim_destroy(&sim);

    /* the adaptive step collapsing below dt_min */
    sim = make_drop(6, 0.0);
    if (sim) {
        CHECK_OK(sph_step(sim, 2));
        CHECK_OK(sph_set_param(sim, "dt_min", 10.0));
        blow_up_case("time step collapse", sim, "sets it", 5);
        /* with a sensible floor the run goes on from the kept state */
        CHECK_OK(sph_set_param(sim, "dt_min", 1e-12));
        CHECK_OK(sph_step(sim, 1));
    }
    sph_sim_destroy(&sim);
}

/* ---- full and read-only file system (root, private mount namespace) ---- */

static int tmpfs_faults(void)
{
    if (unshare(CLONE_NEWNS) != 0) {
        printf("SKIP: cannot make a private mount namespace (%s): needs root / "
               "CAP_SYS_ADMIN\n", strerror(errno));
        return 77;
    }
    if (mount("none", "/", "none", MS_REC | MS_PRIVATE, NULL) != 0 ||
        mount("sph_faults", scratch, "tmpfs", 0, "size=400k") != 0) {
        printf("SKIP: cannot mount a tmpfs on %s (%s)\n", scratch, strerror(errno));
        return 77;
    }
    sph_sim *sim = make_drop(12, 0.01);
    CHECK(sim != NULL);
    if (!sim)
        return check_summary();
    /* full: write numbered snapshots until the space runs out */
    char path[512];
    int k, rc = SPH_OK;
    for (k = 0; k < 200; k++) {
        snprintf(path, sizeof path, "%s/snap_%03d.h5", scratch, k);
        rc = sph_write_snapshot(sim, path);
        if (rc != SPH_OK)
            break;
        CHECK_OK(sph_step(sim, 1));
    }
    printf("full file system after %d snapshots: %s\n", k, sph_last_error(sim));
    CHECK_MSG(rc == SPH_ERR_IO, "rc %d after %d snapshots", rc, k);
    CHECK(strstr(sph_last_error(sim), "No space left on device") != NULL);
    CHECK(strchr(sph_last_error(sim), '\n') == NULL);
    CHECK(k >= 2);
    CHECK(strstr(sph_last_error(sim), path) != NULL);
    CHECK(!file_exists(path));
    CHECK(count_tmp(scratch) == 0);
    /* overwriting an existing snapshot on the full disk keeps the old one */
    char first[512];
    snprintf(first, sizeof first, "%s/snap_000.h5", scratch);
    int orc = sph_write_snapshot(sim, first);
    if (orc != SPH_OK)
        CHECK(orc == SPH_ERR_IO);
    CHECK(count_tmp(scratch) == 0);
    for (int j = 0; j < k; j++) {
        snprintf(path, sizeof path, "%s/snap_%03d.h5", scratch, j);
        long step = read_step(path);
        CHECK_MSG(step == j || (j == 0 && orc == SPH_OK && step == k),
                  "snapshot %d reads as step %ld", j, step);
    }
    /* read-only: remount and try a new file and an overwrite */
    if (mount("sph_faults", scratch, "tmpfs", MS_REMOUNT | MS_RDONLY, NULL) == 0) {
        snprintf(path, sizeof path, "%s/new.h5", scratch);
        rc = sph_write_snapshot(sim, path);
        printf("read-only file system: %s\n", sph_last_error(sim));
        CHECK_MSG(rc == SPH_ERR_IO, "rc %d", rc);
        CHECK(strstr(sph_last_error(sim), "Read-only file system") != NULL);
        snprintf(path, sizeof path, "%s/snap_001.h5", scratch);
        CHECK(sph_write_snapshot(sim, path) == SPH_ERR_IO);
        CHECK(read_step(path) == 1);
    } else {
        printf("read-only remount failed (%s): part skipped\n", strerror(errno));
    }
    sph_sim_destroy(&sim);
    umount(scratch);
    return -1;
}

int main(int argc, char **argv)
{
    make_scratch();
    if (argc > 1 && strcmp(argv[1], "tmpfs") == 0) {
        int rc = tmpfs_faults();
        remove_tree(scratch);
        return rc >= 0 ? rc : check_summary();
    }
    unwritable_output();
    killed_while_writing();
    blow_ups();
    remove_tree(scratch);
    return check_summary();
}
