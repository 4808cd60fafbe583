/* fw_test_util.c: helpers shared by the firmware core tests. */
#include "fw_test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void fw_expect_near(double want, double got, double tol, const char *what, const char *file,
                    int line)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%s:%d: %s: expected %.9g, got %.9g (|diff| %.3g > tol %.3g)\n", file, line,
                    what, want, got, fabs(got - want), tol);
        _fail(file, line);
    }
}

void fw_expect_eq(long want, long got, const char *what, const char *file, int line)
{
    if (got != want) {
        print_error("%s:%d: %s: expected %ld, got %ld\n", file, line, what, want, got);
        _fail(file, line);
    }
}

void fw_test_design_init(fw_test_design *t, int nx)
{
    memset(t, 0, sizeof *t);
    t->d.abi = HC_DESIGN_ABI;
    t->d.name = "test";
    t->d.ts_s = 0.001f;
    t->d.delay_steps = 1;
    t->d.nx = (uint16_t)nx;
    t->d.a = t->a;
    t->d.b = t->b;
    t->d.c = t->c;
    t->d.d = t->dd;
    t->d.l = t->l;
    for (int i = 0; i < HC_AXES; ++i) {
        t->d.kp_per_s2[i] = 400.0f;
        t->d.kv_per_s[i] = 60.0f;
    }
    t->d.tau_max_nm[0] = 200.0f;
    t->d.tau_max_nm[1] = 200.0f;
    t->d.stiffness_max_n_per_m = 1.0e6f;
}
