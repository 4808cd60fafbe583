/* test_ctrl.c: the control step (firmware/core/hc_ctrl): mode machine, every fault code and its
 * safe output, bridging of missing samples, setpoint validation, torque limits and the
 * anti-windup feedback, and the law at rest against its closed form. */
#include "fw_test_util.h"

#include <errno.h>
#include <math.h>

#include "hc_ctrl.h"

/* q = (0, 90 deg): link 1 along +x, link 2 straight up; gravity by hand g = (3 g, 0). */
#define Q1 0.0f
#define Q2 1.57079633f
#define G1 (3 * 9.81)

static fw_test_design td;
static hc_ctrl ctl;
static uint8_t seq;

static hc_ctrl_input sample(void)
{
    hc_ctrl_input in = {1, seq, {Q1, Q2}, {0, 0}, {0, 0}};
    seq = (uint8_t)((seq + 1) & 15);
    return in;
}

static hc_ctrl_output step(hc_ctrl_input in)
{
    hc_ctrl_output out;
    hc_ctrl_step(&ctl, &in, &out);
    return out;
}

static int setup(void **state)
{
    (void)state;
    fw_test_design_init(&td, 0);
    td.d.a = td.d.b = td.d.c = td.d.l = NULL;
    td.dd[0] = td.dd[3] = 0.01f;
    hc_ctrl_config cfg;
    hc_ctrl_config_default(&cfg, &td.d);
    seq = 0;
    return hc_ctrl_init(&ctl, &cfg) == 0 ? 0 : -1;
}

static void to_running(void)
{
    step(sample());
    assert_int_equal(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));
    step(sample());
    assert_int_equal(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_RUN));
    hc_ctrl_output o = step(sample());
    EXPECT_EQ(HC_CTRL_RUNNING, o.mode);
}

static void expect_fault(hc_ctrl_output o, int code)
{
    EXPECT_EQ(HC_CTRL_FAULT, o.mode);
    EXPECT_EQ(code, o.fault);
    /* safe output: gravity hold at the last valid q, qd = 0 (the bad sample is not used) */
    EXPECT_NEAR(G1, o.tau_nm[0], 1e-4);
    EXPECT_NEAR(0, o.tau_nm[1], 1e-4);
}

static void test_init_rejects(void **state)
{
    (void)state;
    hc_ctrl c;
    hc_ctrl_config cfg;
    hc_ctrl_config_default(&cfg, &td.d);
    cfg.period_s = 0.002f;   /* design is for 1 ms */
    EXPECT_EQ(-EINVAL, hc_ctrl_init(&c, &cfg));
    hc_ctrl_config_default(&cfg, &td.d);
    cfg.q_min_rad[0] = 4.0f;
    EXPECT_EQ(-EINVAL, hc_ctrl_init(&c, &cfg));
    hc_ctrl_config_default(&cfg, &td.d);
    cfg.f_max_n = NAN;
    EXPECT_EQ(-EINVAL, hc_ctrl_init(&c, &cfg));
    hc_ctrl_config_default(&cfg, NULL);
    EXPECT_EQ(-EINVAL, hc_ctrl_init(&c, &cfg));
}

static void test_modes(void **state)
{
    (void)state;
    hc_ctrl_output o = step((hc_ctrl_input){0, 0, {0, 0}, {0, 0}, {0, 0}});
    EXPECT_EQ(HC_CTRL_DISABLED, o.mode);
    EXPECT_NEAR(0, o.tau_nm[0], 0);   /* DISABLED: zero torque */
    EXPECT_EQ(-EAGAIN, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));   /* no sample yet */
    EXPECT_EQ(-EPERM, hc_ctrl_command(&ctl, HC_CTRL_CMD_RUN));
    EXPECT_EQ(-EINVAL, hc_ctrl_command(&ctl, 7));
    o = step(sample());
    EXPECT_NEAR(0, o.tau_nm[0], 0);
    EXPECT_EQ(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));
    EXPECT_EQ(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));         /* no-op */
    o = step(sample());
    EXPECT_EQ(HC_CTRL_ARMED, o.mode);
    EXPECT_NEAR(G1, o.tau_nm[0], 1e-4);                            /* ARMED: gravity hold */
    EXPECT_NEAR(0, o.tau_nm[1], 1e-4);
    EXPECT_EQ(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_RUN));
    o = step(sample());
    EXPECT_EQ(HC_CTRL_RUNNING, o.mode);
    /* at rest at the setpoint with no force: u = 0, tau = v(q, 0) = g(q) (eqs 3-4) */
    EXPECT_NEAR(G1, o.tau_nm[0], 1e-3);
    EXPECT_NEAR(0, o.tau_nm[1], 1e-3);
    EXPECT_NEAR(2.0, o.x_m[0], 1e-6);
    EXPECT_NEAR(2.0, o.x_m[1], 1e-6);
    EXPECT_NEAR(2.0, o.x_d_m[1], 1e-6);
    EXPECT_EQ(-EPERM, hc_ctrl_command(&ctl, HC_CTRL_CMD_CLEAR_FAULT));
    EXPECT_EQ(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_DISARM));
    o = step(sample());
    EXPECT_EQ(HC_CTRL_DISABLED, o.mode);
    EXPECT_NEAR(0, o.tau_nm[0], 0);
    EXPECT_EQ(4, ctl.count.rejected);   /* EAGAIN, EPERM, EINVAL, EPERM */
}

/* The law with contact force and a compensator output, against eqs 3-4 computed here. */
static void test_law_closed_form(void **state)
{
    (void)state;
    to_running();
    /* hold the setpoint where we are; press with f = (2, -30) N, moving at qd = (0.1, -0.2) */
    hc_ctrl_input in = sample();
    in.qd_rad_s[0] = 0.1f;
    in.qd_rad_s[1] = -0.2f;
    in.f_n[0] = 2.0f;
    in.f_n[1] = -30.0f;
    hc_ctrl_output o = step(in);
    hc_arm_eval ev;
    hc_arm_evaluate(&ctl.cfg.arm, in.q_rad, in.qd_rad_s, &ev);
    double a[2], y[2];
    for (int i = 0; i < 2; ++i) {
        y[i] = 0.01 * in.f_n[i];                                   /* H = 0.01, f_d = 0 */
        a[i] = 60.0 * (0 - ev.xd_m_s[i]) + 400.0 * (o.x_d_m[i] - ev.x_m[i]) - y[i] - ev.jdot_qd[i];
    }
    const double det = (double)ev.j[0][0] * ev.j[1][1] - (double)ev.j[0][1] * ev.j[1][0];
    const double u0 = (ev.j[1][1] * a[0] - ev.j[0][1] * a[1]) / det;
    const double u1 = (ev.j[0][0] * a[1] - ev.j[1][0] * a[0]) / det;
    for (int i = 0; i < 2; ++i) {
        const double tau = ev.v_nm[i] + ev.m[i][0] * u0 + ev.m[i][1] * u1 +
                           ev.j[0][i] * in.f_n[0] + ev.j[1][i] * in.f_n[1];
        EXPECT_NEAR(tau, o.tau_nm[i], 1e-3 * (1 + fabs(tau)));
        EXPECT_NEAR(y[i], o.y[i], 1e-6);
    }
    EXPECT_EQ(0, o.saturated);
}

static void test_fault_nonfinite_each_field(void **state)
{
    (void)state;
    for (int field = 0; field < 6; ++field) {
        setup(NULL);
        to_running();
        hc_ctrl_input in = sample();
        float *v = field < 2 ? &in.q_rad[field] : field < 4 ? &in.qd_rad_s[field - 2] : &in.f_n[field - 4];
        *v = field % 2 ? INFINITY : NAN;
        hc_ctrl_output o = step(in);
        expect_fault(o, HC_FAULT_SENSOR_NONFINITE);
        assert_true(isfinite(o.tau_nm[0]) && isfinite(o.tau_nm[1]));
        assert_true(hc_comp_state_finite(&ctl.comp));
    }
}

static void test_fault_ranges(void **state)
{
    (void)state;
    struct { int field; float value; int code; } cases[] = {
        {0, 3.2f, HC_FAULT_Q_RANGE}, {1, -3.2f, HC_FAULT_Q_RANGE},
        {2, 25.0f, HC_FAULT_QD_RANGE}, {3, -25.0f, HC_FAULT_QD_RANGE},
        {4, 1500.0f, HC_FAULT_F_RANGE}, {5, -1001.0f, HC_FAULT_F_RANGE},
        {1, 0.01f, HC_FAULT_SINGULAR},
    };
    for (size_t n = 0; n < sizeof cases / sizeof cases[0]; ++n) {
        setup(NULL);
        to_running();
        hc_ctrl_input in = sample();
        const int f = cases[n].field;
        float *v = f < 2 ? &in.q_rad[f] : f < 4 ? &in.qd_rad_s[f - 2] : &in.f_n[f - 4];
        *v = cases[n].value;
        expect_fault(step(in), cases[n].code);
    }
}

/* realtime style: steps without data. Two are bridged (held), the third latches TIMEOUT. */
static void test_timeout_realtime(void **state)
{
    (void)state;
    to_running();
    const hc_ctrl_input none = {0, 0, {0, 0}, {0, 0}, {0, 0}};
    hc_ctrl_output o = step(none);
    EXPECT_EQ(HC_CTRL_RUNNING, o.mode);
    EXPECT_EQ(1, o.held);
    o = step(none);
    EXPECT_EQ(HC_CTRL_RUNNING, o.mode);
    EXPECT_EQ(1, o.held);
    expect_fault(step(none), HC_FAULT_SENSOR_TIMEOUT);
    EXPECT_EQ(2, ctl.count.held);
}

/* lockstep style: a counter gap of 2 lost samples is bridged; a gap of 3 latches TIMEOUT. */
static void test_timeout_lockstep(void **state)
{
    (void)state;
    to_running();
    seq = (uint8_t)((seq + 2) & 15);
    hc_ctrl_output o = step(sample());
    EXPECT_EQ(HC_CTRL_RUNNING, o.mode);
    step(sample());
    seq = (uint8_t)((seq + 3) & 15);
    expect_fault(step(sample()), HC_FAULT_SENSOR_TIMEOUT);
}

static void test_counter_repeat(void **state)
{
    (void)state;
    to_running();
    seq = (uint8_t)((seq - 1) & 15);   /* the same counter again */
    expect_fault(step(sample()), HC_FAULT_SENSOR_COUNTER);
}

/* Force plausibility (hc_plaus.h): a -50 N step at rest latches F_RATE in its own step, with
 * the gravity hold at the last valid pose; a loaded reading that stays identical while f_d ramps
 * latches F_STUCK after ceil(1 / (sqrt(kp_z) Ts)) = 50 samples. */
static void test_force_plausibility(void **state)
{
    (void)state;
    to_running();
    hc_ctrl_input in = sample();
    in.f_n[1] = -50.0f;
    expect_fault(step(in), HC_FAULT_F_RATE);
    EXPECT_EQ(HC_FAULT_F_RATE, ctl.last_violation);

    assert_int_equal(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_CLEAR_FAULT));
    in = sample();
    in.f_n[1] = -10.0f;            /* plausible after the clear: the monitor restarts */
    EXPECT_EQ(HC_CTRL_DISABLED, step(in).mode);
    assert_int_equal(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));
    in = sample();
    in.f_n[1] = -10.0f;
    step(in);
    assert_int_equal(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_RUN));
    assert_int_equal(0, hc_ctrl_set_setpoint(&ctl, HC_SP_FZ, -20.0f, 0.2f));
    int k = 0;
    hc_ctrl_output o;
    do {
        in = sample();
        in.f_n[1] = -10.0f;
        o = step(in);
        ++k;
    } while (o.mode == HC_CTRL_RUNNING && k < 1000);
    expect_fault(o, HC_FAULT_F_STUCK);
    /* identical since the reading before RUN: 2 + k samples; f_d moved 0.385 N well before */
    EXPECT_EQ(50, 2 + k);
}

/* An output that overflows (H = 1e38) latches OUTPUT_NONFINITE and never reaches the torque. */
static void test_output_nonfinite(void **state)
{
    (void)state;
    td.dd[3] = 1e38f;
    td.d.stiffness_max_n_per_m = 1e15f;   /* any force step plausible: this tests the output */
    hc_ctrl_config cfg;
    hc_ctrl_config_default(&cfg, &td.d);
    assert_int_equal(0, hc_ctrl_init(&ctl, &cfg));
    to_running();
    hc_ctrl_input in = sample();
    in.f_n[1] = -900.0f;
    hc_ctrl_output o = step(in);
    EXPECT_EQ(HC_CTRL_FAULT, o.mode);
    EXPECT_EQ(HC_FAULT_OUTPUT_NONFINITE, o.fault);
    assert_true(isfinite(o.tau_nm[0]) && isfinite(o.tau_nm[1]));
    assert_true(fabsf(o.tau_nm[0]) <= 200.0f && fabsf(o.tau_nm[1]) <= 200.0f);
}

static void test_platform_faults_and_clear(void **state)
{
    (void)state;
    const int codes[] = {HC_FAULT_BUS_OFF, HC_FAULT_OVERRUN, HC_FAULT_PLATFORM};
    for (int n = 0; n < 3; ++n) {
        setup(NULL);
        to_running();
        hc_ctrl_report_fault(&ctl, (hc_fault_code)codes[n]);
        hc_ctrl_output o = step(sample());
        expect_fault(o, codes[n]);
        /* latched: valid samples and other commands do not leave FAULT */
        o = step(sample());
        expect_fault(o, codes[n]);
        EXPECT_EQ(-EPERM, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));
        EXPECT_EQ(-EPERM, hc_ctrl_command(&ctl, HC_CTRL_CMD_RUN));
        EXPECT_EQ(-EPERM, hc_ctrl_command(&ctl, HC_CTRL_CMD_DISARM));
        EXPECT_EQ(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_CLEAR_FAULT));
        o = step(sample());
        EXPECT_EQ(HC_CTRL_DISABLED, o.mode);
        EXPECT_EQ(HC_FAULT_NONE, o.fault);
        EXPECT_EQ(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));
    }
}

/* While DISABLED a violation is not latched, but it blocks ARM until a valid sample arrives. */
static void test_disabled_does_not_latch(void **state)
{
    (void)state;
    hc_ctrl_input in = sample();
    in.q_rad[0] = NAN;
    hc_ctrl_output o = step(in);
    EXPECT_EQ(HC_CTRL_DISABLED, o.mode);
    EXPECT_EQ(HC_FAULT_NONE, o.fault);
    EXPECT_EQ(HC_FAULT_SENSOR_NONFINITE, ctl.last_violation);
    EXPECT_EQ(-EAGAIN, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));
    step(sample());
    EXPECT_EQ(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));
    assert_string_equal("SENSOR_TIMEOUT", hc_fault_name(HC_FAULT_SENSOR_TIMEOUT));
    assert_string_equal("UNKNOWN", hc_fault_name(200));
}

/* Setpoints before any sample: one axis is checked alone, RUN checks the pair. */
static void test_setpoint_before_sample(void **state)
{
    (void)state;
    EXPECT_EQ(0, hc_ctrl_set_setpoint(&ctl, HC_SP_Z, 3.9f, 0.0f));
    EXPECT_EQ(-EINVAL, hc_ctrl_set_setpoint(&ctl, HC_SP_Z, 4.1f, 0.0f));
    step(sample());                                  /* x = (2, 2): pair (2, 3.9) out of reach */
    EXPECT_EQ(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_ARM));
    EXPECT_EQ(-EINVAL, hc_ctrl_command(&ctl, HC_CTRL_CMD_RUN));
    EXPECT_EQ(HC_CTRL_ARMED, ctl.mode);
    EXPECT_EQ(0, hc_ctrl_set_setpoint(&ctl, HC_SP_Z, 1.0f, 0.0f));
    EXPECT_EQ(0, hc_ctrl_command(&ctl, HC_CTRL_CMD_RUN));
    hc_ctrl_output o = step(sample());
    EXPECT_NEAR(1.0, o.x_d_m[1], 1e-6);
    EXPECT_NEAR(1.0, hc_ctrl_setpoint(&ctl, HC_SP_Z), 1e-6);
}

static void test_setpoints(void **state)
{
    (void)state;
    const float f0[2] = {0, 0};
    const float far[2] = {4.1f, 0}, near0[2] = {0.05f, 0}, ok[2] = {2.2f, 1.0f}, nan2[2] = {NAN, 0};
    const float fbig[2] = {0, -2000};
    EXPECT_EQ(-EINVAL, hc_ctrl_set_target(&ctl, far, f0, 1));
    EXPECT_EQ(-EINVAL, hc_ctrl_set_target(&ctl, near0, f0, 1));
    EXPECT_EQ(-EINVAL, hc_ctrl_set_target(&ctl, nan2, f0, 1));
    EXPECT_EQ(-EINVAL, hc_ctrl_set_target(&ctl, ok, fbig, 1));
    EXPECT_EQ(-EINVAL, hc_ctrl_set_target(&ctl, ok, f0, -1));
    EXPECT_EQ(-EINVAL, hc_ctrl_set_target(&ctl, ok, f0, 61));
    EXPECT_EQ(0, hc_ctrl_set_target(&ctl, ok, f0, 0.1f));
    to_running();   /* starts from the measured x = (2, 2), ramps to ok over 100 steps */
    hc_ctrl_output o;
    for (int k = 0; k < 200; ++k)
        o = step(sample());
    EXPECT_NEAR(2.2, o.x_d_m[0], 1e-6);
    EXPECT_NEAR(1.0, o.x_d_m[1], 1e-6);
    /* one axis at a time, each with its own ramp: z over 0.2 s, f_z over 0.05 s */
    EXPECT_EQ(0, hc_ctrl_set_setpoint(&ctl, HC_SP_Z, 0.5f, 0.2f));
    EXPECT_EQ(0, hc_ctrl_set_setpoint(&ctl, HC_SP_FZ, -20.0f, 0.05f));
    EXPECT_EQ(-EINVAL, hc_ctrl_set_setpoint(&ctl, HC_SP_X, 5.0f, 0.1f));   /* out of reach */
    EXPECT_EQ(-EINVAL, hc_ctrl_set_setpoint(&ctl, HC_SP_FX, 1500.0f, 0.1f));
    EXPECT_EQ(-EINVAL, hc_ctrl_set_setpoint(&ctl, 4, 0.0f, 0.1f));
    for (int k = 0; k < 100; ++k)
        o = step(sample());
    EXPECT_NEAR(-20.0, o.f_d_n[1], 1e-5);
    EXPECT_NEAR(0.75, o.x_d_m[1], 0.01);      /* half way: (1.0 + 0.5) / 2 */
    EXPECT_NEAR(2.2, o.x_d_m[0], 1e-6);       /* x untouched */
    for (int k = 0; k < 100; ++k)
        o = step(sample());
    EXPECT_NEAR(0.5, o.x_d_m[1], 1e-6);
    EXPECT_NEAR(0.5, hc_ctrl_setpoint(&ctl, HC_SP_Z), 1e-6);
}

/* Torque limits: the command is clipped, flagged, and the compensator sees y_applied =
 * y - J M^-1 (tau_c - tau) through L (here L = I on a 2-state integrator). */
static void test_saturation_antiwindup(void **state)
{
    (void)state;
    fw_test_design_init(&td, 2);
    td.a[0] = td.a[3] = 1.0f;     /* x+ = x + 0.001 e + (y_app - y); y = x */
    td.b[0] = td.b[3] = 0.001f;
    td.c[0] = td.c[3] = 1.0f;
    td.l[0] = td.l[3] = 1.0f;
    td.d.tau_max_nm[0] = td.d.tau_max_nm[1] = 10.0f;   /* below gravity: always clipping */
    td.d.stiffness_max_n_per_m = 1e15f;   /* the -50 N step below is plausible */
    hc_ctrl_config cfg;
    hc_ctrl_config_default(&cfg, &td.d);
    assert_int_equal(0, hc_ctrl_init(&ctl, &cfg));
    to_running();
    hc_ctrl_input in = sample();
    in.f_n[1] = -50.0f;
    hc_ctrl_output o = step(in);
    EXPECT_EQ(1, o.saturated);
    EXPECT_NEAR(-10.0, o.tau_nm[0], 0);   /* g1 - 2 * 50 N m, clipped */
    /* recompute tau unclipped (eqs 3-4) and y_applied here, in double */
    hc_arm_eval ev;
    hc_arm_evaluate(&cfg.arm, in.q_rad, in.qd_rad_s, &ev);
    double a[2], y[2] = {0, 0};   /* state was 0 before this step: y = C x = 0 */
    for (int i = 0; i < 2; ++i)
        a[i] = 400.0 * (o.x_d_m[i] - ev.x_m[i]) - y[i];
    const double det = (double)ev.j[0][0] * ev.j[1][1] - (double)ev.j[0][1] * ev.j[1][0];
    const double u[2] = {(ev.j[1][1] * a[0] - ev.j[0][1] * a[1]) / det,
                         (ev.j[0][0] * a[1] - ev.j[1][0] * a[0]) / det};
    double dtau[2];
    for (int i = 0; i < 2; ++i) {
        double tau = ev.v_nm[i] + ev.m[i][0] * u[0] + ev.m[i][1] * u[1] + ev.j[1][i] * in.f_n[1];
        dtau[i] = fmax(-10.0, fmin(10.0, tau)) - tau;
    }
    const double mdet = (double)ev.m[0][0] * ev.m[1][1] - (double)ev.m[0][1] * ev.m[1][0];
    const double mi[2] = {(ev.m[1][1] * dtau[0] - ev.m[0][1] * dtau[1]) / mdet,
                          (ev.m[0][0] * dtau[1] - ev.m[1][0] * dtau[0]) / mdet};
    const double e[2] = {0.0, -50.0};
    for (int i = 0; i < 2; ++i) {
        const double yapp = y[i] - (ev.j[i][0] * mi[0] + ev.j[i][1] * mi[1]);
        EXPECT_NEAR(0.001 * e[i] + (yapp - y[i]), ctl.comp.x[i], 1e-3 * (1 + fabs(yapp)));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_init_rejects, setup),
        cmocka_unit_test_setup(test_modes, setup),
        cmocka_unit_test_setup(test_law_closed_form, setup),
        cmocka_unit_test_setup(test_fault_nonfinite_each_field, setup),
        cmocka_unit_test_setup(test_fault_ranges, setup),
        cmocka_unit_test_setup(test_timeout_realtime, setup),
        cmocka_unit_test_setup(test_timeout_lockstep, setup),
        cmocka_unit_test_setup(test_counter_repeat, setup),
        cmocka_unit_test_setup(test_force_plausibility, setup),
        cmocka_unit_test_setup(test_output_nonfinite, setup),
        cmocka_unit_test_setup(test_platform_faults_and_clear, setup),
        cmocka_unit_test_setup(test_disabled_does_not_latch, setup),
        cmocka_unit_test_setup(test_setpoints, setup),
        cmocka_unit_test_setup(test_setpoint_before_sample, setup),
        cmocka_unit_test_setup(test_saturation_antiwindup, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
