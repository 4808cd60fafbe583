/* test_arm.c: the arm model (firmware/core/hc_arm) against closed forms and the paper's eq 29. */
#include "fw_test_util.h"

#include <errno.h>
#include <math.h>

#include "hc_arm.h"

#define DEG (3.14159265358979 / 180.0)

static hc_arm_params paper(void)
{
    hc_arm_params p;
    hc_arm_params_default(&p);
    return p;
}

/* A small deterministic set of configurations away from the singularity. */
static const float qs[][2] = {{0.3f, -0.9f}, {1.2f, 1.1f}, {-0.7f, 2.4f}, {2.9f, -0.4f},
                              {(float)(60 * DEG), (float)(-120 * DEG)}, {0.0f, 1.5707963f}};
static const float qds[][2] = {{0.5f, -1.2f}, {-2.0f, 0.7f}, {1.5f, 1.5f}, {0.0f, 3.0f},
                               {-0.3f, -0.8f}, {2.2f, -1.0f}};
#define NQ ((int)(sizeof qs / sizeof qs[0]))

/* eq 29: at q = (60, -120) deg, J = [0 1.7321; 2 1], Lambda = [0.6806 -0.5774; -0.5774 1.0417],
 * end effector at (2, 0). Four digits. */
static void test_eq29(void **state)
{
    (void)state;
    const hc_arm_params p = paper();
    const float q[2] = {(float)(60 * DEG), (float)(-120 * DEG)}, qd[2] = {0, 0};
    hc_arm_eval ev;
    hc_arm_evaluate(&p, q, qd, &ev);
    EXPECT_NEAR(2.0, ev.x_m[0], 5e-5);
    EXPECT_NEAR(0.0, ev.x_m[1], 5e-5);
    EXPECT_NEAR(0.0, ev.j[0][0], 5e-5);
    EXPECT_NEAR(1.7321, ev.j[0][1], 5e-5);
    EXPECT_NEAR(2.0, ev.j[1][0], 5e-5);
    EXPECT_NEAR(1.0, ev.j[1][1], 5e-5);
    /* Lambda = J^-T M J^-1 in double */
    double ji[2][2], det = (double)ev.j[0][0] * ev.j[1][1] - (double)ev.j[0][1] * ev.j[1][0];
    ji[0][0] = ev.j[1][1] / det;
    ji[0][1] = -ev.j[0][1] / det;
    ji[1][0] = -ev.j[1][0] / det;
    ji[1][1] = ev.j[0][0] / det;
    double lam[2][2];
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) {
            double s = 0;
            for (int i = 0; i < 2; ++i)
                for (int k = 0; k < 2; ++k)
                    s += ji[i][r] * ev.m[i][k] * ji[k][c];
            lam[r][c] = s;
        }
    EXPECT_NEAR(0.6806, lam[0][0], 5e-5);
    EXPECT_NEAR(-0.5774, lam[0][1], 5e-5);
    EXPECT_NEAR(-0.5774, lam[1][0], 5e-5);
    EXPECT_NEAR(1.0417, lam[1][1], 5e-5);
}

/* Gravity by hand: at q = 0 the arm lies along +x: g1 = (m1 lc1 + m2 (l1 + lc2)) g = 4 g,
 * g2 = m2 lc2 g = g. Straight up (q = (90 deg, 0)): no gravity torque. */
static void test_gravity_by_hand(void **state)
{
    (void)state;
    const hc_arm_params p = paper();
    const float z[2] = {0, 0};
    hc_arm_eval ev;
    hc_arm_evaluate(&p, z, z, &ev);
    EXPECT_NEAR(4 * 9.81, ev.g_nm[0], 1e-4);
    EXPECT_NEAR(9.81, ev.g_nm[1], 1e-5);
    EXPECT_NEAR(4 * 9.81, ev.v_nm[0], 1e-4);
    const float up[2] = {(float)(90 * DEG), 0};
    hc_arm_evaluate(&p, up, z, &ev);
    EXPECT_NEAR(0, ev.g_nm[0], 1e-5);
    EXPECT_NEAR(0, ev.g_nm[1], 1e-5);
}

/* M symmetric positive definite; and 1/2 qd^T M qd equals the kinetic energy summed link by link
 * from the centre-of-mass velocities (an independent route). */
static void test_mass_matrix(void **state)
{
    (void)state;
    const hc_arm_params p = paper();
    for (int n = 0; n < NQ; ++n) {
        hc_arm_eval ev;
        hc_arm_evaluate(&p, qs[n], qds[n], &ev);
        EXPECT_NEAR(ev.m[0][1], ev.m[1][0], 0);
        assert_true(ev.m[0][0] > 0);
        assert_true(ev.m[0][0] * ev.m[1][1] - ev.m[0][1] * ev.m[1][0] > 0);
        const double q1 = qs[n][0], q12 = qs[n][0] + qs[n][1];
        const double w1 = qds[n][0], w12 = qds[n][0] + qds[n][1];
        /* centre-of-mass velocities */
        const double v1x = -1.0 * sin(q1) * w1, v1z = 1.0 * cos(q1) * w1;
        const double v2x = -2.0 * sin(q1) * w1 - 1.0 * sin(q12) * w12;
        const double v2z = 2.0 * cos(q1) * w1 + 1.0 * cos(q12) * w12;
        const double ke = 0.5 * (v1x * v1x + v1z * v1z) + 0.5 / 12 * w1 * w1 +
                          0.5 * (v2x * v2x + v2z * v2z) + 0.5 / 12 * w12 * w12;
        const double w[2] = {w1, qds[n][1]};
        double kem = 0;
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j)
                kem += 0.5 * w[i] * ev.m[i][j] * w[j];
        EXPECT_NEAR(ke, kem, 1e-5 * (1 + ke));
    }
}

/* qd^T (Mdot - 2 C) qd = 0, i.e. qd^T Mdot qd = 2 qd^T c with c = v(q, qd) - v(q, 0) the
 * Coriolis/centrifugal torque and Mdot by central differences along qd. */
static void test_energy_identity(void **state)
{
    (void)state;
    const hc_arm_params p = paper();
    const float h = 1e-3f;
    for (int n = 0; n < NQ; ++n) {
        const float *q = qs[n], *qd = qds[n];
        const float z[2] = {0, 0};
        const float qp[2] = {q[0] + h * qd[0], q[1] + h * qd[1]};
        const float qm[2] = {q[0] - h * qd[0], q[1] - h * qd[1]};
        hc_arm_eval e0, eg, ep, em;
        hc_arm_evaluate(&p, q, qd, &e0);
        hc_arm_evaluate(&p, q, z, &eg);
        hc_arm_evaluate(&p, qp, z, &ep);
        hc_arm_evaluate(&p, qm, z, &em);
        double qmq = 0, qc = 0, scale = 0;
        for (int i = 0; i < 2; ++i) {
            qc += (double)qd[i] * ((double)e0.v_nm[i] - eg.v_nm[i]);
            scale += fabs((double)qd[i] * ((double)e0.v_nm[i] - eg.v_nm[i]));
            for (int j = 0; j < 2; ++j)
                qmq += (double)qd[i] * ((double)ep.m[i][j] - em.m[i][j]) / (2.0 * h) * qd[j];
        }
        EXPECT_NEAR(0, qmq - 2 * qc, 2e-3 * (1 + scale));
    }
}

/* J against central differences of the forward kinematics; Jdot qd against the central
 * difference of J along qd; J qd is the velocity the model reports. */
static void test_jacobian_fd(void **state)
{
    (void)state;
    const hc_arm_params p = paper();
    const float h = 1e-3f;
    for (int n = 0; n < NQ; ++n) {
        const float *q = qs[n], *qd = qds[n];
        hc_arm_eval ev;
        hc_arm_evaluate(&p, q, qd, &ev);
        float x0[2];
        hc_arm_fk(&p, q, x0);
        EXPECT_NEAR(x0[0], ev.x_m[0], 1e-6);
        EXPECT_NEAR(x0[1], ev.x_m[1], 1e-6);
        for (int j = 0; j < 2; ++j) {
            float qp[2] = {q[0], q[1]}, qm[2] = {q[0], q[1]}, xp[2], xm[2];
            qp[j] += h;
            qm[j] -= h;
            hc_arm_fk(&p, qp, xp);
            hc_arm_fk(&p, qm, xm);
            for (int i = 0; i < 2; ++i)
                EXPECT_NEAR((xp[i] - xm[i]) / (2 * h), ev.j[i][j], 2e-3);
        }
        const float qp[2] = {q[0] + h * qd[0], q[1] + h * qd[1]};
        const float qm[2] = {q[0] - h * qd[0], q[1] - h * qd[1]};
        hc_arm_eval ep, em;
        hc_arm_evaluate(&p, qp, qd, &ep);
        hc_arm_evaluate(&p, qm, qd, &em);
        for (int i = 0; i < 2; ++i) {
            EXPECT_NEAR(ev.j[i][0] * qd[0] + ev.j[i][1] * qd[1], ev.xd_m_s[i], 1e-5);
            EXPECT_NEAR((ep.xd_m_s[i] - em.xd_m_s[i]) / (2 * h), ev.jdot_qd[i], 5e-3);
        }
        EXPECT_NEAR(4.0 * sin((double)q[1]), ev.det_j, 1e-5);   /* l1 l2 sin q2 */
    }
}

static void test_solve_and_params(void **state)
{
    (void)state;
    const float a[2][2] = {{2, 1}, {1, 3}}, b[2] = {3, 5};
    float x[2] = {0, 0};
    EXPECT_EQ(0, hc_mat2_solve(a[0][0], a[0][1], a[1][0], a[1][1], b, 0, x));
    EXPECT_NEAR(0.8, x[0], 1e-6);   /* 2x + y = 3, x + 3y = 5 */
    EXPECT_NEAR(1.4, x[1], 1e-6);
    const float s[2][2] = {{1, 2}, {2, 4}};
    x[0] = x[1] = 7;
    EXPECT_EQ(-EDOM, hc_mat2_solve(s[0][0], s[0][1], s[1][0], s[1][1], b, 0, x));
    EXPECT_NEAR(7, x[0], 0);
    hc_arm_params p = paper();
    EXPECT_EQ(0, hc_arm_params_check(&p));
    p.lc_m[1] = 3.0f;   /* centre of mass beyond the link */
    EXPECT_EQ(-EINVAL, hc_arm_params_check(&p));
    p = paper();
    p.m_kg[0] = NAN;
    EXPECT_EQ(-EINVAL, hc_arm_params_check(&p));
    p = paper();
    p.l_m[0] = 0;
    EXPECT_EQ(-EINVAL, hc_arm_params_check(&p));
}

/* hc_sincosf against double sin/cos: on 2e6 + 1 points of [-64, 64] rad (the fast path) the
 * error must stay within 1.5 ulp of 1 (1.8e-7; a correctly rounded float is within 0.5 ulp, and
 * the polynomials' truncation is below 2e-9); outside it and for NaN/inf both are NaN. */
static void test_sincosf(void **state)
{
    (void)state;
    double maxerr = 0, worst_x = 0;
    for (int i = -1000000; i <= 1000000; ++i) {
        const float x = (float)i * (64.0f / 1000000.0f);
        float s, c;
        hc_sincosf(x, &s, &c);
        const double es = fabs(s - sin((double)x)), ec = fabs(c - cos((double)x));
        const double e = es > ec ? es : ec;
        if (e > maxerr) {
            maxerr = e;
            worst_x = x;
        }
    }
    print_message("hc_sincosf: max abs error %.3g at x = %.7g\n", maxerr, worst_x);
    EXPECT_NEAR(0, maxerr, 1.5 * 0x1p-23);
    const float special[] = {0.0f, -0.0f, 0.785398163f, 3.14159274f, -3.14159274f, 63.9999962f,
                             64.0f, -64.0f};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; ++i) {
        float s, c;
        hc_sincosf(special[i], &s, &c);
        EXPECT_NEAR(sin((double)special[i]), s, 1.8e-7);
        EXPECT_NEAR(cos((double)special[i]), c, 1.8e-7);
    }
    /* beyond the fast range, inf and NaN: NaN, never a wrong finite value */
    const float outside[] = {64.0001f, -100.0f, 1e30f, INFINITY, -INFINITY};
    for (size_t i = 0; i < sizeof outside / sizeof outside[0]; ++i) {
        float s, c;
        hc_sincosf(outside[i], &s, &c);
        assert_true(isnan(s) && isnan(c));
    }
    float s, c;
    hc_sincosf(NAN, &s, &c);
    assert_true(isnan(s) && isnan(c));
    hc_sincosf(INFINITY, &s, &c);
    assert_true(isnan(s) && isnan(c));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eq29),
        cmocka_unit_test(test_gravity_by_hand),
        cmocka_unit_test(test_mass_matrix),
        cmocka_unit_test(test_energy_identity),
        cmocka_unit_test(test_jacobian_fd),
        cmocka_unit_test(test_solve_and_params),
        cmocka_unit_test(test_sincosf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
