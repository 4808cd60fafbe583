/* test_ramp.c: quintic setpoint ramps (firmware/core/hc_ramp) against their closed form:
 * endpoints, midpoint, zero rate/acceleration at the ends, rate and acceleration consistent
 * with finite differences, continuity when restarted mid-way. */
#include "fw_test_util.h"

#include <math.h>

#include "hc_ramp.h"

static const float ts = 0.001f;

static void test_endpoints_and_midpoint(void **state)
{
    (void)state;
    hc_ramp r;
    const float p0[2] = {2.0f, 0.0f}, p1[2] = {2.2f, -0.1f};
    hc_ramp_hold(&r, p0);
    hc_ramp_start(&r, 100, ts, p1, 1000);   /* T = 1 s */
    float p[2], v[2], a[2];
    hc_ramp_eval(&r, 100, ts, p, v, a);
    EXPECT_NEAR(2.0, p[0], 1e-7);
    EXPECT_NEAR(0, v[0], 1e-7);
    EXPECT_NEAR(0, a[0], 1e-7);
    hc_ramp_eval(&r, 600, ts, p, v, a);     /* r = 1/2: s = 1/2, s' = 15/8, s'' = 0 */
    EXPECT_NEAR(2.1, p[0], 1e-6);
    EXPECT_NEAR(-0.05, p[1], 1e-6);
    EXPECT_NEAR(0.2 * 1.875, v[0], 1e-5);
    EXPECT_NEAR(-0.1 * 1.875, v[1], 1e-5);
    EXPECT_NEAR(0, a[0], 1e-5);
    hc_ramp_eval(&r, 1100, ts, p, v, a);
    EXPECT_NEAR(2.2, p[0], 1e-7);
    EXPECT_NEAR(0, v[0], 0);
    EXPECT_NEAR(0, a[1], 0);
    assert_true(hc_ramp_done(&r, 1100));
    assert_false(hc_ramp_done(&r, 1099));
    hc_ramp_eval(&r, 5000, ts, p, v, a);
    EXPECT_NEAR(-0.1, p[1], 1e-7);
}

static void test_rates_match_differences(void **state)
{
    (void)state;
    hc_ramp r;
    const float p0[2] = {0, 0}, p1[2] = {1.0f, -2.0f};
    hc_ramp_hold(&r, p0);
    hc_ramp_start(&r, 0, ts, p1, 500);
    double max_v = 0;
    for (uint32_t k = 1; k < 500; k += 7) {
        float pm[2], pp[2], vm[2], vp[2], v[2], a[2], p[2];
        hc_ramp_eval(&r, k - 1, ts, pm, vm, NULL);
        hc_ramp_eval(&r, k + 1, ts, pp, vp, NULL);
        hc_ramp_eval(&r, k, ts, p, v, a);
        for (int i = 0; i < 2; ++i) {
            EXPECT_NEAR((pp[i] - pm[i]) / (2 * ts), v[i], 2e-3 * fabs(p1[i]));
            EXPECT_NEAR((vp[i] - vm[i]) / (2 * ts), a[i], 2e-2 * fabs(p1[i]));
        }
        max_v = fmax(max_v, fabs(v[0]));
    }
    EXPECT_NEAR(1.875 / 0.5, max_v, 0.01);   /* peak rate 15/8 dp / T */
}

static void test_restart_and_jump(void **state)
{
    (void)state;
    hc_ramp r;
    const float p0[2] = {0, 0}, p1[2] = {1, 1}, p2[2] = {-1, 0.5f};
    hc_ramp_hold(&r, p0);
    hc_ramp_start(&r, 0, ts, p1, 100);
    float before[2], after[2];
    hc_ramp_eval(&r, 40, ts, before, NULL, NULL);
    hc_ramp_start(&r, 40, ts, p2, 200);
    hc_ramp_eval(&r, 40, ts, after, NULL, NULL);
    EXPECT_NEAR(before[0], after[0], 0);
    EXPECT_NEAR(before[1], after[1], 0);
    hc_ramp_eval(&r, 240, ts, after, NULL, NULL);
    EXPECT_NEAR(-1, after[0], 0);
    /* n = 0 jumps at once with zero rate */
    float v[2], a[2];
    hc_ramp_start(&r, 300, ts, p1, 0);
    hc_ramp_eval(&r, 300, ts, after, v, a);
    EXPECT_NEAR(1, after[0], 0);
    EXPECT_NEAR(0, v[0], 0);
    EXPECT_NEAR(0, a[0], 0);
    /* step counter wrap-around */
    hc_ramp_start(&r, 0xfffffff0u, ts, p2, 0x20u);
    hc_ramp_eval(&r, 0x10u, ts, after, NULL, NULL);
    EXPECT_NEAR(-1, after[0], 0);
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
