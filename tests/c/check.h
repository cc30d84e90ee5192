/* check.h - a minimal assertion harness for the C tests: every CHECK is
 * counted, failures print their location, and check_summary() prints
 * "N passed, N failed" and returns the exit status. */
#ifndef SPH_TEST_CHECK_H
#define SPH_TEST_CHECK_H

#include <stdio.h>

void check_record(int ok, const char *file, int line, const char *what);
int check_summary(void);
int check_close(double got, double want, double rtol, double atol,
                const char *file, int line, const char *what);

#define CHECK(cond) check_record(!!(cond), __FILE__, __LINE__, #cond)
#define CHECK_MSG(cond, ...)                                              \
    do {                                                                  \
        int check_ok_ = !!(cond);                                         \
        check_record(check_ok_, __FILE__, __LINE__, #cond);               \
        if (!check_ok_) {                                                 \
            fprintf(stderr, "    ");                                      \
            fprintf(stderr, __VA_ARGS__);                                 \
            fprintf(stderr, "\n");                                        \
        }                                                                 \
    } while (0)
#define CHECK_CLOSE(got, want, rtol, atol) \
    check_close((got), (want), (rtol), (atol), __FILE__, __LINE__, #got " ~ " #want)
#define CHECK_OK(call)                                                    \
    do {                                                                  \
        int check_rc_ = (call);                                           \
        CHECK_MSG(check_rc_ == 0, "%s returned %d (%s)", #call, check_rc_, \
                  sph_strerror(check_rc_));                               \
    } while (0)

#endif
