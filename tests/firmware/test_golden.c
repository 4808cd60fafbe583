/* test_golden.c: the executor (hc_comp) against a generated design's golden vectors, built once
 * per design in DESIGNS with -DHC_GD_NAME=<name> -DHC_GD_UC=<NAME>. The vectors (codegen: step
 * then chirp inputs, outputs computed in double by another route than the recursion) are run in
 * two halves through one instance (state must carry over), into a buffer with canaries.
 * Pass: max |error| / max |y| <= <NAME>_GOLDEN_TOL_REL and SNR >= <NAME>_GOLDEN_TOL_SNR_DB, the
 * tolerances codegen states in compensator_golden.h from its own float32 measurement (1e-4 and
 * 80 dB if it states none; measured figures are printed), and the design passes hc_comp_init. Then the design
 * closes the loop with the RK4 arm and the 1e5 N/m wall (fw_test_plant.h): free motion, contact
 * at an unknown height, the force settles at the DC prediction computed here from the design's
 * data (H(1) = C (I - A)^-1 B + D, or f_s = f_d when H has an integrator), without bouncing. */
#include "fw_test_util.h"

#include <math.h>
#include <string.h>

#include "fw_test_plant.h"
#include "hc_ctrl.h"

#define HC_GD_CAT2(a, b) a##b
#define HC_GD_CAT(a, b) HC_GD_CAT2(a, b)
#define HC_GD_STR2(x) #x
#define HC_GD_STR(x) HC_GD_STR2(x)
#include HC_GD_STR(HC_GD_NAME/compensator.h)
#include HC_GD_STR(HC_GD_NAME/compensator_golden.h)

#define DESIGN HC_GD_CAT(HC_GD_NAME, _design)
#define G_IN HC_GD_CAT(HC_GD_NAME, _golden_in)
#define G_OUT HC_GD_CAT(HC_GD_NAME, _golden_out)
#define G_N HC_GD_CAT(HC_GD_UC, _GOLDEN_N)
#define G_TOL_REL HC_GD_CAT(HC_GD_UC, _GOLDEN_TOL_REL)
#define G_TOL_SNR HC_GD_CAT(HC_GD_UC, _GOLDEN_TOL_SNR_DB)
#define CANARY 98765.4375f



static float ybuf[G_N + 2][2];

static void test_golden_vectors(void **state)
{
    (void)state;
    hc_comp c;
    assert_int_equal(0, hc_comp_init(&c, &DESIGN));
    ybuf[0][0] = ybuf[0][1] = ybuf[G_N + 1][0] = ybuf[G_N + 1][1] = CANARY;
    const int half = G_N / 2;
    for (int part = 0; part < 2; ++part) {
        const int k0 = part ? half : 0, k1 = part ? G_N : half;
        for (int k = k0; k < k1; ++k) {
            hc_comp_output(&c, G_IN[k], ybuf[1 + k]);
            hc_comp_update(&c, G_IN[k], ybuf[1 + k], ybuf[1 + k]);
        }
    }
    EXPECT_NEAR(CANARY, ybuf[0][0], 0);
    EXPECT_NEAR(CANARY, ybuf[0][1], 0);
    EXPECT_NEAR(CANARY, ybuf[G_N + 1][0], 0);
    EXPECT_NEAR(CANARY, ybuf[G_N + 1][1], 0);
    double err2 = 0, sig2 = 0, peak = 0, maxerr = 0;
    int kmax = 0;
    for (int k = 0; k < G_N; ++k)
        for (int i = 0; i < 2; ++i) {
            const double want = G_OUT[k][i], got = ybuf[1 + k][i];
            err2 += (got - want) * (got - want);
            sig2 += want * want;
            peak = fmax(peak, fabs(want));
            if (fabs(got - want) > maxerr) {
                maxerr = fabs(got - want);
                kmax = k;
            }
        }
    const double snr = err2 > 0 ? 10 * log10(sig2 / err2) : 999;
    print_message("%s: nx %u, %d samples: SNR %.1f dB, max |error| %.3g (%.3g of peak %.3g, "
                  "at k = %d)\n", HC_GD_STR(HC_GD_NAME), (unsigned)DESIGN.nx, G_N, snr, maxerr,
                  maxerr / peak, peak, kmax);
    double tol_rel = 1e-4, tol_snr = 80;
#if defined(HC_GD_TOL_DEFINED)
    tol_rel = G_TOL_REL;
    tol_snr = G_TOL_SNR;
#endif
    print_message("tolerance: max |error| / max |y| <= %.3g, SNR >= %.1f dB\n", tol_rel, tol_snr);
    assert_true(peak > 0);
    assert_true(snr >= tol_snr);
    assert_true(maxerr <= tol_rel * peak);
}

/* DC gain H(1) = C (I - A)^-1 B + D in double; returns 0 when I - A is singular (integrator). */
static int dc_gain(const hc_design *d, double h[2][2])
{
    const int n = d->nx;
    double m[HC_COMP_MAX_NX][HC_COMP_MAX_NX + 2];
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j)
            m[i][j] = (i == j) - (double)d->a[i * n + j];
        m[i][n] = d->b[i * 2];
        m[i][n + 1] = d->b[i * 2 + 1];
    }
    for (int col = 0; col < n; ++col) {   /* Gauss-Jordan with partial pivoting */
        int piv = col;
        for (int r = col + 1; r < n; ++r)
            if (fabs(m[r][col]) > fabs(m[piv][col]))
                piv = r;
        if (fabs(m[piv][col]) < 1e-9)
            return 0;
        for (int j = 0; j < n + 2; ++j) {
            const double t = m[col][j];
            m[col][j] = m[piv][j];
            m[piv][j] = t;
        }
        for (int r = 0; r < n; ++r) {
            if (r == col)
                continue;
            const double f = m[r][col] / m[col][col];
            for (int j = 0; j < n + 2; ++j)
                m[r][j] -= f * m[col][j];
        }
    }
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
            double s = d->d[i * 2 + j];
            for (int k = 0; k < n; ++k)
                s += d->c[i * n + k] * m[k][n + j] / m[k][k];
            h[i][j] = s;
        }
    return 1;
}

static void test_closed_loop_generated(void **state)
{
    (void)state;
    const double e_wall = 1e5, z_wall = -0.1, ts = DESIGN.ts_s;
    const float z_d = (float)(z_wall - 0.0002), f_dz = -10.0f;
    hc_ctrl_config cfg;
    hc_ctrl_config_default(&cfg, &DESIGN);
    static hc_ctrl ctl;
    assert_int_equal(0, hc_ctrl_init(&ctl, &cfg));
    fw_plant p = {{60 * 3.14159265358979 / 180, -120 * 3.14159265358979 / 180}, {0, 0},
                  e_wall, z_wall};
    double tau[2];
    fw_plant_gravity(p.q, tau);
    const float x1[2] = {2.2f, 0.0f}, f0[2] = {0, 0};
    const float x2[2] = {2.2f, z_d}, f2[2] = {0, f_dz};
    assert_int_equal(0, hc_ctrl_set_target(&ctl, x1, f0, 0.5f));
    const int n = (int)(5.0 / ts);
    const int k_contact = (int)(1.0 / ts);
    int touched = -1, lost = 0;
    double free_err = 1, f_peak = 0;
    for (int k = 0; k < n; ++k) {
        double f[2], x[2];
        fw_plant_force(&p, f);
        fw_plant_fk(p.q, x);
        hc_ctrl_input in = {1, (uint8_t)(k & 15), {(float)p.q[0], (float)p.q[1]},
                            {(float)p.qd[0], (float)p.qd[1]}, {(float)f[0], (float)f[1]}};
        hc_ctrl_output out;
        hc_ctrl_step(&ctl, &in, &out);
        if (k == 0) assert_int_equal(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));
        if (k == 1) assert_int_equal(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_RUN));
        if (k > 1 && out.mode != HC_CTRL_RUNNING)
            fail_msg("left RUNNING at step %d: mode %d fault %s", k, out.mode, hc_fault_name(out.fault));
        if (k == k_contact) {
            free_err = hypot(x[0] - 2.2, x[1]);
            assert_int_equal(0, hc_ctrl_set_target(&ctl, x2, f2, 1.0f));
        }
        if (f[1] < 0 && touched < 0)
            touched = k;
        if (touched >= 0 && f[1] == 0)
            lost++;
        f_peak = fmin(f_peak, f[1]);
        fw_plant_advance(&p, tau, ts, 10);
        tau[0] = out.tau_nm[0];
        tau[1] = out.tau_nm[1];
    }
    double f[2], x[2];
    fw_plant_force(&p, f);
    fw_plant_fk(p.q, x);
    /* DC prediction: kp (x_d - x) = H(1) (f - f_d) per axis, f_x = 0, f_z = E (z - z_o) */
    double h[2][2], f_pred, x_pred;
    const double kpx = DESIGN.kp_per_s2[0], kpz = DESIGN.kp_per_s2[1];
    if (dc_gain(&DESIGN, h)) {
        /* unknowns x, z:  kpx (2.2 - x) = h00 (0) + h01 (E (z - zo) - fdz)
         *                 kpz (zd - z)  = h10 (0) + h11 (E (z - zo) - fdz) */
        const double a11 = kpz + h[1][1] * e_wall;
        const double z = (kpz * z_d + h[1][1] * (e_wall * z_wall + f_dz)) / a11;
        f_pred = e_wall * (z - z_wall);
        x_pred = 2.2 - h[0][1] * (f_pred - f_dz) / kpx;
    } else {
        f_pred = f_dz;
        x_pred = 2.2;
    }
    print_message("%s closed loop: free-motion error %.3g m; contact at %.3f s; force %.4f N, DC "
                  "prediction %.4f N (f_d %.1f N); peak %.3f N; x %.5f (predicted %.5f); lost "
                  "contact %d steps; saturated %u steps\n", HC_GD_STR(HC_GD_NAME), free_err,
                  touched * ts, f[1], f_pred, (double)f_dz, f_peak, x[0], x_pred, lost,
                  ctl.count.saturated);
    EXPECT_NEAR(0, free_err, 2e-3);
    assert_true(touched > k_contact);
    EXPECT_NEAR(f_pred, f[1], 0.05 * fabs(f_pred) + 0.1);   /* 4 s after contact */
    EXPECT_NEAR(x_pred, x[0], 2e-3);
    EXPECT_EQ(0, lost);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_golden_vectors),
        cmocka_unit_test(test_closed_loop_generated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
