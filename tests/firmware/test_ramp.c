/* test_ramp.c: quintic setpoint ramps (firmware/core/hc_ramp) against their closed form:
 * endpoints, midpoint, zero rate/acceleration at the ends, rate and acceleration consistent
 * with finite differences, continuity when restarted mid-way, step-counter wrap-around. */
#include "fw_test_util.h"

#include <math.h>

#include "hc_ramp.h"

static const float ts = 0.001f;

static void test_endpoints_and_midpoint(void **state)
{
    (void)state;
    hc_ramp r;
    hc_ramp_hold(&r, 2.0f);
    hc_ramp_start(&r, 100, ts, 2.2f, 1000);   /* T = 1 s */
    float p, v, a;
    hc_ramp_eval(&r, 100, ts, &p, &v, &a);
    EXPECT_NEAR(2.0, p, 1e-7);
    EXPECT_NEAR(0, v, 1e-7);
    EXPECT_NEAR(0, a, 1e-7);
    hc_ramp_eval(&r, 600, ts, &p, &v, &a);     /* r = 1/2: s = 1/2, s' = 15/8, s'' = 0 */
    EXPECT_NEAR(2.1, p, 1e-6);
    EXPECT_NEAR(0.2 * 1.875, v, 1e-5);
    EXPECT_NEAR(0, a, 1e-5);
    hc_ramp_eval(&r, 350, ts, &p, &v, &a);     /* r = 1/4: s = 0.103515625, s'' = 60 * 3/32 */
    EXPECT_NEAR(2.0 + 0.2 * 0.103515625, p, 1e-6);
    EXPECT_NEAR(0.2 * 60 * 0.25 * 0.75 * 0.5, a, 1e-4);
    hc_ramp_eval(&r, 1100, ts, &p, &v, &a);
    EXPECT_NEAR(2.2, p, 1e-7);
    EXPECT_NEAR(0, v, 0);
    EXPECT_NEAR(0, a, 0);
    assert_true(hc_ramp_done(&r, 1100));
    assert_false(hc_ramp_done(&r, 1099));
    hc_ramp_eval(&r, 5000, ts, &p, NULL, NULL);
    EXPECT_NEAR(2.2, p, 1e-7);
}

static void test_rates_match_differences(void **state)
{
    (void)state;
    hc_ramp r;
    hc_ramp_hold(&r, 0.0f);
    hc_ramp_start(&r, 0, ts, -2.0f, 500);
    double max_v = 0;
    for (uint32_t k = 1; k < 500; k += 7) {
        float pm, pp, vm, vp, v, a, p;
        hc_ramp_eval(&r, k - 1, ts, &pm, &vm, NULL);
        hc_ramp_eval(&r, k + 1, ts, &pp, &vp, NULL);
        hc_ramp_eval(&r, k, ts, &p, &v, &a);
        EXPECT_NEAR((pp - pm) / (2 * ts), v, 4e-3);
        EXPECT_NEAR((vp - vm) / (2 * ts), a, 4e-2);
        max_v = fmax(max_v, fabs(v));
    }
    EXPECT_NEAR(2 * 1.875 / 0.5, max_v, 0.02);   /* peak rate 15/8 |dp| / T */
}

static void test_restart_and_jump(void **state)
{
    (void)state;
    hc_ramp r;
    hc_ramp_hold(&r, 0.0f);
    hc_ramp_start(&r, 0, ts, 1.0f, 100);
    float before, after, v, a;
    hc_ramp_eval(&r, 40, ts, &before, NULL, NULL);
    hc_ramp_start(&r, 40, ts, -1.0f, 200);
    hc_ramp_eval(&r, 40, ts, &after, NULL, NULL);
    EXPECT_NEAR(before, after, 0);
    hc_ramp_eval(&r, 240, ts, &after, NULL, NULL);
    EXPECT_NEAR(-1, after, 0);
    hc_ramp_start(&r, 300, ts, 1.0f, 0);          /* n = 0 jumps at once with zero rate */
    hc_ramp_eval(&r, 300, ts, &after, &v, &a);
    EXPECT_NEAR(1, after, 0);
    EXPECT_NEAR(0, v, 0);
    EXPECT_NEAR(0, a, 0);
    hc_ramp_start(&r, 0xfffffff0u, ts, -1.0f, 0x20u);   /* step counter wraps */
    hc_ramp_eval(&r, 0x10u, ts, &after, NULL, NULL);
    EXPECT_NEAR(-1, after, 0);
    assert_true(hc_ramp_done(&r, 0x10u));
    assert_false(hc_ramp_done(&r, 0x0fu));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_endpoints_and_midpoint),
        cmocka_unit_test(test_rates_match_differences),
        cmocka_unit_test(test_restart_and_jump),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
