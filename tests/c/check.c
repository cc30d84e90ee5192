#include "check.h"
#include <math.h>

static int n_pass, n_fail;

void check_record(int ok, const char *file, int line, const char *what)
{
    if (ok) {
        n_pass++;
    } else {
        n_fail++;
        fprintf(stderr, "FAIL %s:%d: %s\n", file, line, what);
    }
}

int check_close(double got, double want, double rtol, double atol,
                const char *file, int line, const char *what)
{
    int ok = isfinite(got) && fabs(got - want) <= atol + rtol * fabs(want);
    check_record(ok, file, line, what);
    if (!ok)
        fprintf(stderr, "    got %.17g want %.17g (rtol %g atol %g)\n", got,
                want, rtol, atol);
    return ok;
}

int check_summary(void)
{
    printf("%d passed, %d failed\n", n_pass, n_fail);
    return n_fail ? 1 : 0;
}
