/* test_closed_loop.c: the whole core (hc_ctrl) against a small C model of the rigid arm (eq 1 in
 * double, RK4 with 10 substeps per 1 ms step) and a frictionless spring wall (E = 1e5 N/m, at a
 * height the controller is not told), with the one-step delay the design assumes: the torque
 * computed from the samples of step k acts during step k+1.
 *
 * Test compensator: a constant gain H = h I. With the wall, G x_e = H (f_s - f_d) gives the loop
 * characteristic s^2 + kv s + kp + h E; kp = 400 /s^2, kv = 60 /s, h = 0.01 m/s^2/N makes it
 * s^2 + 60 s + 1400 (wn = 37 rad/s, zeta = 0.80) in contact and s^2 + 60 s + 400 in free motion.
 *
 * Scenario: start at q = (60, -120) deg (x = (2, 0)) at rest; ramp to (2.2, 0) in free motion
 * (the wall at z_o = -0.1 m is not touched); then ramp x_d to 1 mm below where the wall was
 * guessed and f_d to -10 N: contact, force regulation to the DC prediction
 * f = E (z - z_o) with kp (z_d - z) = h (f - f_d), and no bounce (once in contact, stays). */
#include "fw_test_util.h"

#include <math.h>
#include <string.h>

#include "fw_test_plant.h"
#include "hc_ctrl.h"

#define E_WALL 1e5
#define Z_WALL (-0.1)
#define KP 400.0
#define KV 60.0
#ifndef H_GAIN
#define H_GAIN 0.01
#endif
#define TS 0.001
#define PI 3.14159265358979323846

static void test_free_motion_contact_force(void **state)
{
    (void)state;
    fw_test_design td;
    fw_test_design_init(&td, 0);
    td.d.a = td.d.b = td.d.c = td.d.l = NULL;
    td.dd[0] = td.dd[3] = (float)H_GAIN;
    hc_ctrl_config cfg;
    hc_ctrl_config_default(&cfg, &td.d);
    hc_ctrl ctl;
    assert_int_equal(0, hc_ctrl_init(&ctl, &cfg));

    fw_plant p = {{60 * PI / 180, -120 * PI / 180}, {0, 0}, E_WALL, Z_WALL};
    double tau_applied[2];
    fw_plant_gravity(p.q, tau_applied);   /* held before the first command arrives */
    const float x1[2] = {2.2f, 0.0f}, f0[2] = {0, 0};
    const float x2[2] = {2.2f, (float)(Z_WALL - 0.001)}, f2[2] = {0, -10.0f};
    assert_int_equal(0, hc_ctrl_set_target(&ctl, x1, f0, 0.5f));

    int first_contact = -1, lost_contact = 0;
    double f_peak = 0, free_err = 1, x_err_contact = 1;
    const int n = 4000;
    for (int k = 0; k < n; ++k) {
        double f[2], x[2];
        fw_plant_force(&p, f);
        fw_plant_fk(p.q, x);
        hc_ctrl_input in = {1, (uint8_t)(k & 15),
                            {(float)p.q[0], (float)p.q[1]}, {(float)p.qd[0], (float)p.qd[1]},
                            {(float)f[0], (float)f[1]}};
        hc_ctrl_output out;
        hc_ctrl_step(&ctl, &in, &out);
        if (k == 0) assert_int_equal(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));
        if (k == 1) assert_int_equal(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_RUN));
        if (k == 1000) {
            free_err = hypot(x[0] - 2.2, x[1] - 0.0);
            assert_true(first_contact < 0);
            assert_int_equal(0, hc_ctrl_set_target(&ctl, x2, f2, 1.0f));
        }
        if (k > 1)
            assert_int_equal(HC_CTRL_RUNNING, out.mode);
        if (f[1] < 0 && first_contact < 0)
            first_contact = k;
        if (first_contact >= 0 && f[1] == 0)
            lost_contact++;
        f_peak = fmin(f_peak, f[1]);
        if (k == n - 1)
            x_err_contact = fabs(x[0] - 2.2);
        /* the plant runs this step on the previous command (one step of delay) */
        fw_plant_advance(&p, tau_applied, TS, 10);
        tau_applied[0] = out.tau_nm[0];
        tau_applied[1] = out.tau_nm[1];
    }
    double f_end[2], x_end[2];
    fw_plant_force(&p, f_end);
    fw_plant_fk(p.q, x_end);
    const double zd = Z_WALL - 0.001, fd = -10;
    const double z_pred = (KP * zd + H_GAIN * E_WALL * Z_WALL + H_GAIN * fd) / (KP + H_GAIN * E_WALL);
    const double f_pred = E_WALL * (z_pred - Z_WALL);
    print_message("free motion error at 1 s: %.3g m; first contact at %.3f s; force %.3f N "
                  "(DC prediction %.3f N), peak %.3f N; x error in contact %.3g m; "
                  "steps out of contact after touching: %d\n",
                  free_err, first_contact * TS, f_end[1], f_pred, f_peak, x_err_contact,
                  lost_contact);
    EXPECT_NEAR(0, free_err, 1e-3);
    assert_true(first_contact > 1000);
    EXPECT_NEAR(f_pred, f_end[1], 0.02 * fabs(f_pred));
    EXPECT_NEAR(0, x_err_contact, 1e-3);
    EXPECT_EQ(0, lost_contact);                     /* no bounce */
    assert_true(f_peak > 1.5 * f_pred);             /* overshoot below 50 % */
    EXPECT_EQ(0, ctl.count.saturated);
}

/* The surface gives way while pressing 10 N (at 3 s the wall drops by drop_m at once, or
 * retreats at wall_speed_m_s): the controller latches F_RATE (at once: 10 N gone in one step at
 * rest) or CONTACT_LOST (retreating) and gives the hold output. Reports the overshoot past the old
 * surface height, the peak speed and the time to rest (|v| < 1 mm/s from then on). */
static void surface_drop(double drop_m, double wall_speed_m_s, double *overshoot_m, double *peak_v, double *rest_s,
                         int *fault, int *steps_to_fault)
{
    fw_test_design td;
    fw_test_design_init(&td, 0);
    td.d.a = td.d.b = td.d.c = td.d.l = NULL;
    td.dd[0] = td.dd[3] = (float)H_GAIN;
    hc_ctrl_config cfg;
    hc_ctrl_config_default(&cfg, &td.d);
    hc_ctrl ctl;
    assert_int_equal(0, hc_ctrl_init(&ctl, &cfg));
    fw_plant p = {{60 * PI / 180, -120 * PI / 180}, {0, 0}, E_WALL, -0.01};
    double x0[2];
    fw_plant_fk(p.q, x0);
    p.z_wall = x0[1] - 0.002;                       /* 2 mm below the start */
    const double z_old = p.z_wall;
    double tau_applied[2];
    fw_plant_gravity(p.q, tau_applied);
    const float xt[2] = {(float)x0[0], (float)(z_old - 0.001)}, ft[2] = {0, -10.0f};
    assert_int_equal(0, hc_ctrl_set_target(&ctl, xt, ft, 1.0f));
    const int n = 8000, k_drop = 3000;
    *overshoot_m = 0;
    *peak_v = 0;
    *rest_s = -1;
    *fault = 0;
    *steps_to_fault = -1;
    int last_moving = k_drop;
    for (int k = 0; k < n; ++k) {
        if (k >= k_drop)   /* instantly (speed 0) or retreating at wall_speed_m_s */
            p.z_wall = wall_speed_m_s > 0
                           ? fmax(z_old - drop_m, z_old - wall_speed_m_s * (k - k_drop + 1) * TS)
                           : z_old - drop_m;
        double f[2], x[2], j[2][2];
        fw_plant_force(&p, f);
        fw_plant_fk(p.q, x);
        fw_plant_jac(p.q, j);
        const double vz = j[1][0] * p.qd[0] + j[1][1] * p.qd[1];
        const double vx = j[0][0] * p.qd[0] + j[0][1] * p.qd[1];
        hc_ctrl_input in = {1, (uint8_t)(k & 15),
                            {(float)p.q[0], (float)p.q[1]}, {(float)p.qd[0], (float)p.qd[1]},
                            {(float)f[0], (float)f[1]}};
        hc_ctrl_output out;
        hc_ctrl_step(&ctl, &in, &out);
        if (k == 0) assert_int_equal(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));
        if (k == 1) assert_int_equal(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_RUN));
        if (k > 1 && k < k_drop)
            assert_int_equal(HC_CTRL_RUNNING, out.mode);
        if (k >= k_drop) {
            /* the tool centre against the old surface: the wall model's contact point */
            *overshoot_m = fmax(*overshoot_m, z_old - x[1]);
            *peak_v = fmax(*peak_v, hypot(vx, vz));
            if (hypot(vx, vz) >= 1e-3)
                last_moving = k;
            if (out.mode == HC_CTRL_FAULT && *steps_to_fault < 0) {
                *steps_to_fault = k - k_drop;
                *fault = out.fault;
            }
        }
        fw_plant_advance(&p, tau_applied, TS, 10);
        tau_applied[0] = out.tau_nm[0];
        tau_applied[1] = out.tau_nm[1];
    }
    if (last_moving < n - 1)
        *rest_s = (last_moving + 1 - k_drop) * TS;
    EXPECT_EQ(HC_CTRL_FAULT, ctl.mode);
}

static void test_surface_drop(void **state)
{
    (void)state;
    const double drops[4] = {0.005, 0.050, 0.005, 0.050};
    const double speeds[4] = {0.0, 0.0, 0.01, 0.01};
    for (int i = 0; i < 4; ++i) {
        double over, vmax, rest;
        int fault, steps;
        surface_drop(drops[i], speeds[i], &over, &vmax, &rest, &fault, &steps);
        print_message("surface drop %.0f mm at %.0f mm/s (0: at once): %s after %d steps, overshoot "
                      "past the old surface %.2f mm, peak speed %.1f mm/s, at rest after %.3f s\n",
                      drops[i] * 1000, speeds[i] * 1000, hc_fault_name(fault), steps, over * 1000,
                      vmax * 1000, rest);
        /* at once: 10 N gone in one step at rest is beyond any 1e6 N/m spring (F_RATE) */
        EXPECT_EQ(speeds[i] > 0 ? HC_FAULT_CONTACT_LOST : HC_FAULT_F_RATE, fault);
        /* at once: in the step of the drop; retreating: 80 steps measured (the force loop follows
         * the wall until it separates), 100 allowed */
        assert_true(steps >= 0 && steps <= (speeds[i] > 0 ? 100 : 0));
        /* The pressing torque of the step before the latch (eq 3's J^T f and M u against a wall
         * that is gone) gives the tool 85 mm/s in that one step; the hold (d_hold = 25 N m s/rad)
         * stops it: measured 5.04 / 7.48 mm past the old surface (5 / 50 mm at once), 1.70 mm
         * (at 10 mm/s). The target is 10 mm. */
        assert_true(over < 0.010);
        assert_true(rest > 0 && rest < 1.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_motion_contact_force),
        cmocka_unit_test(test_surface_drop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
