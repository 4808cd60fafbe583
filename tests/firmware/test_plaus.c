/* test_plaus.c: the force plausibility monitor (firmware/core/hc_plaus). Truth here is a spring
 * wall simulated in double (f = k max(0, z_wall - z), z integrated exactly at constant speed or
 * under a sinusoidal contact oscillation) read through the sensor's resolutions, and the bound
 * of hc_plaus.h recomputed in double: the monitor must accept every physical reading up to the
 * stiffest surface and refuse a step just beyond the bound. */
#include "fw_test_util.h"

#include <errno.h>
#include <math.h>

#include "hc_fault.h"
#include "hc_plaus.h"

#define TS 0.001
#define KMAX 1e6
#define DF 0.01
#define DQ 1e-3

static const float J_ID[2][2] = {{1.0f, 0.0f}, {0.0f, 1.0f}};   /* qd read as tool velocity */

static hc_plaus_config config(double f_noise)
{
    hc_plaus_config c = {(float)KMAX, (float)TS, 2.0f, (float)DF, (float)DQ, (float)f_noise,
                         0.0f, 20.0f};
    return c;
}

static double quant(double v, double q)
{
    return q * floor(v / q + 0.5);
}

static int feed(hc_plaus *p, double f_z, double v_z, double fd_z)
{
    const float f[2] = {0.0f, (float)quant(f_z, DF)};
    const float qd[2] = {0.0f, (float)quant(v_z, DQ)};
    const float fd[2] = {0.0f, (float)fd_z};
    return hc_plaus_step(p, f, qd, J_ID, fd);
}

static void test_init_derives(void **state)
{
    (void)state;
    hc_plaus p;
    hc_plaus_config c = config(0.0);
    assert_int_equal(0, hc_plaus_init(&p, &c));
    EXPECT_EQ(50, p.stuck_steps);                       /* ceil(1 / (20 rad/s * 1 ms)) */
    EXPECT_NEAR(4 * DF / 0.104, p.fd_move_n, 1e-6);
    EXPECT_EQ(0, p.stuck_noisy_steps);
    c = config(DF);                                     /* sigma = one resolution step */
    assert_int_equal(0, hc_plaus_init(&p, &c));
    /* p = 1 / (2 sqrt(pi)) = 0.2821 per axis; p^(2N) < 1e-12 from N = 11 */
    const double pe = 1.0 / (2.0 * sqrt(3.14159265358979323846));
    const int n = (int)ceil(log(1e-12) / (2.0 * log(pe)));
    EXPECT_EQ(11, n);
    EXPECT_EQ(n, p.stuck_noisy_steps);
    c = config(0.0);
    c.k_max_n_per_m = 0.0f;
    EXPECT_EQ(-EINVAL, hc_plaus_init(&p, &c));
    c = config(-1.0);
    EXPECT_EQ(-EINVAL, hc_plaus_init(&p, &c));
    c = config(0.0);
    c.wn_rad_s = NAN;
    EXPECT_EQ(-EINVAL, hc_plaus_init(&p, &c));
}

/* Impacts on the stiffest surface at every speed up to 1 m/s, then a contact oscillation at
 * its mode (sqrt(k / 0.5 kg) = 1414 rad/s): never refused. */
static void test_physical_accepted(void **state)
{
    (void)state;
    hc_plaus p;
    hc_plaus_config c = config(0.0);
    double worst = 0.0;
    for (double v = 0.001; v <= 1.0; v *= 1.3) {
        assert_int_equal(0, hc_plaus_init(&p, &c));
        for (int k = 0; k < 200; ++k) {
            const double z = 0.0005 - v * k * TS;       /* touches the wall z = 0 mid-run */
            const double f = -KMAX * fmax(0.0, -z);      /* f_z < 0: pressing */
            EXPECT_EQ(HC_FAULT_NONE, feed(&p, f, -v, 0.0));
        }
        worst = fmax(worst, p.rate_use_max);
    }
    const double w = sqrt(KMAX / 0.5), amp = 0.001;
    assert_int_equal(0, hc_plaus_init(&p, &c));
    for (int k = 0; k < 2000; ++k) {
        const double t = k * TS;
        const double z = -0.002 + amp * sin(w * t), zd = amp * w * cos(w * t);
        EXPECT_EQ(HC_FAULT_NONE, feed(&p, -KMAX * fmax(0.0, -z), zd, 0.0));
    }
    worst = fmax(worst, p.rate_use_max);
    print_message("largest |df| / bound on physical readings: %.3f\n", worst);
    assert_true(worst <= 1.0 && worst > 0.3);   /* the bound is used, not vacuous */
}

/* The bound of hc_plaus.h in double, at rest after a reading of -10 N: a step just below it
 * passes, just above it is F_RATE; after one missed step the speed term doubles. */
static void test_rate_bound(void **state)
{
    (void)state;
    hc_plaus p;
    hc_plaus_config c = config(0.0);
    const double v = 0.002;
    const double bound = 2.0 * KMAX * TS * (v + DQ) + 2.0 * DF;   /* 6.02 N */
    for (int sign = -1; sign <= 1; sign += 2) {
        assert_int_equal(0, hc_plaus_init(&p, &c));
        EXPECT_EQ(HC_FAULT_NONE, feed(&p, -10.0, v, 0.0));
        EXPECT_EQ(HC_FAULT_NONE, feed(&p, -10.0 + sign * (bound - 0.02), v, 0.0));
        assert_int_equal(0, hc_plaus_init(&p, &c));
        EXPECT_EQ(HC_FAULT_NONE, feed(&p, -10.0, v, 0.0));
        EXPECT_EQ(HC_FAULT_F_RATE, feed(&p, -10.0 + sign * (bound + 0.02), v, 0.0));
    }
    /* the spike: -50 N at rest is refused at its first sample and at its end */
    assert_int_equal(0, hc_plaus_init(&p, &c));
    EXPECT_EQ(HC_FAULT_NONE, feed(&p, -10.0, 0.0, 0.0));
    EXPECT_EQ(HC_FAULT_F_RATE, feed(&p, -60.0, 0.0, 0.0));
    EXPECT_EQ(HC_FAULT_NONE, feed(&p, -60.0, 0.0, 0.0));   /* the new reference */
    EXPECT_EQ(HC_FAULT_F_RATE, feed(&p, -10.0, 0.0, 0.0));
    /* one missed step: 2 n Ts k (v + dq) with n = 2 */
    const double bound2 = 2.0 * KMAX * 2 * TS * (v + DQ) + 2.0 * DF;
    assert_int_equal(0, hc_plaus_init(&p, &c));
    EXPECT_EQ(HC_FAULT_NONE, feed(&p, -10.0, v, 0.0));
    hc_plaus_missed(&p);
    EXPECT_EQ(HC_FAULT_NONE, feed(&p, -10.0 - (bound2 - 0.02), v, 0.0));
    assert_true(bound2 - 0.02 > bound);
}

/* Stuck: a loaded reading identical while f_d ramps is refused after exactly stuck_steps
 * samples; at rest, in free space (0 N), or with f_d moving less than fd_move_n it is not. */
static void test_stuck(void **state)
{
    (void)state;
    hc_plaus p;
    hc_plaus_config c = config(0.0);
    assert_int_equal(0, hc_plaus_init(&p, &c));
    int k_trip = -1;
    for (int k = 0; k < 200 && k_trip < 0; ++k)
        if (feed(&p, -10.0, 0.0, -10.0 - 0.05 * k) == HC_FAULT_F_STUCK)   /* 50 N/s */
            k_trip = k;
    /* the run is k + 1 samples long; f_d must have moved 0.385 N first (8 steps) */
    EXPECT_EQ(49, k_trip);
    assert_int_equal(0, hc_plaus_init(&p, &c));
    for (int k = 0; k < 500; ++k) {
        EXPECT_EQ(HC_FAULT_NONE, feed(&p, -10.0, 0.0, -10.0));          /* hold at rest */
    }
    assert_int_equal(0, hc_plaus_init(&p, &c));
    for (int k = 0; k < 500; ++k)
        EXPECT_EQ(HC_FAULT_NONE, feed(&p, 0.0, 0.0, -0.05 * k));       /* free space */
    assert_int_equal(0, hc_plaus_init(&p, &c));
    for (int k = 0; k < 500; ++k)
        EXPECT_EQ(HC_FAULT_NONE, feed(&p, -10.0, 0.0, -10.0 - 0.0007 * k)); /* 0.35 N in 500 */
    /* a change of one resolution step restarts the run */
    assert_int_equal(0, hc_plaus_init(&p, &c));
    for (int k = 0; k < 500; ++k)
        EXPECT_EQ(HC_FAULT_NONE, feed(&p, -10.0 - DF * (k / 40), 0.0, -10.0 - 0.05 * k));
    /* a declared noisy sensor: 11 identical readings are stuck whatever the setpoint */
    c = config(DF);
    assert_int_equal(0, hc_plaus_init(&p, &c));
    for (int k = 0; k < 10; ++k)
        EXPECT_EQ(HC_FAULT_NONE, feed(&p, -10.0, 0.0, -10.0));
    EXPECT_EQ(HC_FAULT_F_STUCK, feed(&p, -10.0, 0.0, -10.0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_derives),
        cmocka_unit_test(test_physical_accepted),
        cmocka_unit_test(test_rate_bound),
        cmocka_unit_test(test_stuck),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
