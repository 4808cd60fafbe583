/* fw_test_util.h: helpers shared by the firmware core tests (cmocka). */
#ifndef FW_TEST_UTIL_H
#define FW_TEST_UTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "hc_design.h"

/* Fails (printing expected vs got and the tolerance) unless |got - want| <= tol. */
#define EXPECT_NEAR(want, got, tol) \
    fw_expect_near((double)(want), (double)(got), (double)(tol), #got, __FILE__, __LINE__)
void fw_expect_near(double want, double got, double tol, const char *what, const char *file,
                    int line);

/* Fails unless got == want (integers), printing both. */
#define EXPECT_EQ(want, got) \
    fw_expect_eq((long)(want), (long)(got), #got, __FILE__, __LINE__)
void fw_expect_eq(long want, long got, const char *what, const char *file, int line);

/* A test design built in test code: storage for matrices up to order nx_max. */
typedef struct fw_test_design {
    hc_design d;
    float a[HC_COMP_MAX_NX * HC_COMP_MAX_NX];
    float b[HC_COMP_MAX_NX * HC_AXES];
    float c[HC_AXES * HC_COMP_MAX_NX];
    float dd[HC_AXES * HC_AXES];
    float l[HC_COMP_MAX_NX * HC_AXES];
} fw_test_design;

/* Zero matrices of order nx, ts = 1 ms, delay 1, kp = 400, kv = 60, tau_max = 200 N m,
 * pointers wired to the storage. */
void fw_test_design_init(fw_test_design *t, int nx);

#endif
