/* hc_ctrl.c: guard, mode machine and the law of eqs 3-4 (documented in hc_ctrl.h). */
#include "hc_ctrl.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>

#define HC_PI_F 3.14159265f

void hc_ctrl_config_default(hc_ctrl_config *cfg, const hc_design *design)
{
    hc_arm_params_default(&cfg->arm);
    cfg->design = design;
    cfg->period_s = design != NULL ? design->ts_s : 0.001f;
    for (int i = 0; i < 2; ++i) {
        cfg->q_min_rad[i] = -HC_PI_F;
        cfg->q_max_rad[i] = HC_PI_F;
    }
    cfg->qd_max_rad_s = 20.0f;
    cfg->f_max_n = 1000.0f;
    cfg->sin_q2_min = 0.05f;
    cfg->max_missed_steps = 2;
    cfg->hold_damping_nms = 25.0f;   /* stops a tool at 85 mm/s within 7.5 mm (firmware/README.md) */
    cfg->ramp_max_s = 60.0f;
    cfg->f_resolution_n = 0.01f;
    cfg->qd_resolution_rad_s = 1e-3f;
    cfg->f_noise_n = 0.0f;
    cfg->qd_noise_rad_s = 0.0f;
    cfg->plaus_margin = 2.0f;
    cfg->q_resolution_rad = 1e-5f;
    cfg->q_noise_rad = 0.0f;
}

static int pos_finite(float v)
{
    return isfinite(v) && v > 0.0f;
}

static void reset_state(hc_ctrl *c)
{
    hc_comp_reset(&c->comp);
    hc_plaus_reset(&c->plaus);
    for (int i = 0; i < 2; ++i) {
        c->contact[i] = 0;
        c->contact_sign[i] = c->x_contact_m[i] = 0.0f;
    }
    c->mode = HC_CTRL_DISABLED;
    c->fault = HC_FAULT_NONE;
    c->last_violation = HC_FAULT_NONE;
    c->have_sample = 0;
    c->have_seq = 0;
    c->last_seq = 0;
    c->missed_run = 0;
    for (int i = 0; i < 2; ++i) {
        c->q_rad[i] = 0.0f;
        c->qd_rad_s[i] = 0.0f;
        c->f_n[i] = 0.0f;
    }
    for (int i = 0; i < HC_SP_COUNT; ++i)
        hc_ramp_hold(&c->sp[i], 0.0f);
}

int hc_ctrl_init(hc_ctrl *c, const hc_ctrl_config *cfg)
{
    if (cfg == NULL || hc_arm_params_check(&cfg->arm) < 0)
        return -EINVAL;
    if (hc_design_check(cfg->design) < 0 || !pos_finite(cfg->period_s))
        return -EINVAL;
    if (!(fabsf(cfg->period_s - cfg->design->ts_s) <= 1e-4f * cfg->period_s))
        return -EINVAL;
    for (int i = 0; i < 2; ++i)
        if (!isfinite(cfg->q_min_rad[i]) || !isfinite(cfg->q_max_rad[i]) ||
            !(cfg->q_min_rad[i] < cfg->q_max_rad[i]))
            return -EINVAL;
    if (!pos_finite(cfg->qd_max_rad_s) || !pos_finite(cfg->f_max_n) ||
        !pos_finite(cfg->sin_q2_min) || !(cfg->sin_q2_min < 1.0f) ||
        !isfinite(cfg->hold_damping_nms) || cfg->hold_damping_nms < 0.0f ||
        !isfinite(cfg->ramp_max_s) || cfg->ramp_max_s < 0.0f)
        return -EINVAL;
    c->cfg = *cfg;
    if (hc_comp_init(&c->comp, cfg->design) < 0)
        return -EINVAL;
    const float kp_z = cfg->design->kp_per_s2[1];
    const hc_plaus_config pc = {cfg->design->stiffness_max_n_per_m, cfg->period_s,
                                cfg->plaus_margin, cfg->f_resolution_n, cfg->qd_resolution_rad_s,
                                cfg->f_noise_n, cfg->qd_noise_rad_s, sqrtf(kp_z)};
    if (hc_plaus_init(&c->plaus, &pc) < 0 || !pos_finite(cfg->q_resolution_rad) ||
        !isfinite(cfg->q_noise_rad) || cfg->q_noise_rad < 0.0f)
        return -EINVAL;
    reset_state(c);
    for (int i = 0; i < HC_SP_COUNT; ++i) {
        c->target_set[i] = 0;
        c->target[i] = 0.0f;
        c->target_steps[i] = 0;
    }
    c->k = 0;
    c->count = (hc_ctrl_counters){0, 0, 0, 0, 0, 0};
    return 0;
}

static void latch(hc_ctrl *c, int code)
{
    if (c->mode == HC_CTRL_ARMED || c->mode == HC_CTRL_RUNNING) {
        c->mode = HC_CTRL_FAULT;
        c->fault = (uint8_t)code;
        c->count.faults++;
    }
}

void hc_ctrl_report_fault(hc_ctrl *c, hc_fault_code code)
{
    if (code == HC_FAULT_NONE)
        return;
    c->last_violation = (uint8_t)code;
    latch(c, code);
}

/* Value checks of one sample; HC_FAULT_NONE when it may be used. */
static int check_values(const hc_ctrl_config *cfg, const hc_ctrl_input *in)
{
    /* all six finite <=> the sum of v - v (+0 when finite, NaN for inf/NaN) is 0 */
    float z = 0.0f;
    for (int i = 0; i < 2; ++i)
        z += (in->q_rad[i] - in->q_rad[i]) + (in->qd_rad_s[i] - in->qd_rad_s[i]) +
             (in->f_n[i] - in->f_n[i]);
    if (!(z == 0.0f))
        return HC_FAULT_SENSOR_NONFINITE;
    for (int i = 0; i < 2; ++i)
        if (in->q_rad[i] < cfg->q_min_rad[i] || in->q_rad[i] > cfg->q_max_rad[i])
            return HC_FAULT_Q_RANGE;
    for (int i = 0; i < 2; ++i)
        if (fabsf(in->qd_rad_s[i]) > cfg->qd_max_rad_s)
            return HC_FAULT_QD_RANGE;
    for (int i = 0; i < 2; ++i)
        if (fabsf(in->f_n[i]) > cfg->f_max_n)
            return HC_FAULT_F_RANGE;
    float s2, c2;
    hc_sincosf(in->q_rad[1], &s2, &c2);
    if (fabsf(s2) < cfg->sin_q2_min)
        return HC_FAULT_SINGULAR;
    return HC_FAULT_NONE;
}

/* Lost contact (hc_ctrl.h), RUNNING only: 1 when the surface gave way. */
static int contact_lost(hc_ctrl *c, const float f[2], const float fd[2], const float x_m[2],
                        const float j[2][2])
{
    const float unloaded = 2.0f * c->cfg.f_resolution_n + 6.0f * c->cfg.f_noise_n;
    const float dq = c->cfg.q_resolution_rad + 6.0f * c->cfg.q_noise_rad;
    int lost = 0;
    for (int i = 0; i < 2; ++i) {
        if (fabsf(f[i]) > unloaded && fabsf(f[i]) >= 0.5f * fabsf(fd[i]) && f[i] * fd[i] > 0.0f) {
            c->contact[i] = 1;
            c->contact_sign[i] = f[i] > 0.0f ? 1.0f : -1.0f;
            c->x_contact_m[i] = x_m[i];
            continue;
        }
        const float s = c->contact_sign[i];
        const float d = 2.0f * (fabsf(j[i][0]) + fabsf(j[i][1])) * dq;
        if (c->contact[i] && fabsf(f[i]) <= unloaded && s * fd[i] > unloaded &&
            s * (x_m[i] - c->x_contact_m[i]) > d)
            lost = 1;
    }
    return lost;
}

/* Force plausibility of a sample that passed the value checks (hc_plaus.h). */
static int plausible(hc_ctrl *c, const hc_ctrl_input *in)
{
    /* J and x only (as in hc_arm_evaluate): the full model costs ~500 instructions more */
    const float l1 = c->cfg.arm.l_m[0], l2 = c->cfg.arm.l_m[1];
    float s1, c1, s12, c12;
    hc_sincosf(in->q_rad[0], &s1, &c1);
    hc_sincosf(in->q_rad[0] + in->q_rad[1], &s12, &c12);
    const float j[2][2] = {{-l1 * s1 - l2 * s12, -l2 * s12}, {l1 * c1 + l2 * c12, l2 * c12}};
    const float x[2] = {l1 * c1 + l2 * c12, l1 * s1 + l2 * s12};
    float fd[2] = {0.0f, 0.0f};
    if (c->mode == HC_CTRL_RUNNING)
        for (int i = 0; i < 2; ++i)
            hc_ramp_eval(&c->sp[HC_SP_FX + i], c->k, c->cfg.period_s, &fd[i], NULL, NULL);
    const int p = hc_plaus_step(&c->plaus, in->f_n, in->qd_rad_s, j, fd);
    if (p != HC_FAULT_NONE || c->mode != HC_CTRL_RUNNING)
        return p;
    return contact_lost(c, in->f_n, fd, x, j) ? HC_FAULT_CONTACT_LOST : HC_FAULT_NONE;
}

/* The guard: returns the violation (HC_FAULT_NONE if none); sets *use (this step's sample is
 * valid and stored) and *held (bridging a missing sample with the stored one). */
static int guard(hc_ctrl *c, const hc_ctrl_input *in, int *use, int *held)
{
    *use = 0;
    *held = 0;
    if (in->fresh) {
        uint32_t lost = 0;
        if (c->have_seq) {
            const uint32_t gap = (uint32_t)(in->seq - c->last_seq) & (HC_SEQ_MOD - 1u);
            if (gap == 0)
                return HC_FAULT_SENSOR_COUNTER;
            lost = gap - 1u;
        }
        c->have_seq = 1;
        c->last_seq = in->seq & (HC_SEQ_MOD - 1u);
        c->count.missed += lost;
        for (uint32_t i = 0; i < lost; ++i)
            hc_plaus_missed(&c->plaus);
        /* In lockstep, lost samples show only as a gap; in realtime also as steps without data
         * (missed_run): both count the same misses, so take the larger. */
        const uint32_t run = lost > c->missed_run ? lost : c->missed_run;
        if (run > c->cfg.max_missed_steps)
            return HC_FAULT_SENSOR_TIMEOUT;
        const int v = check_values(&c->cfg, in);
        if (v != HC_FAULT_NONE)
            return v;
        const int p = plausible(c, in);
        if (p != HC_FAULT_NONE)
            return p;
        for (int i = 0; i < 2; ++i) {
            c->q_rad[i] = in->q_rad[i];
            c->qd_rad_s[i] = in->qd_rad_s[i];
            c->f_n[i] = in->f_n[i];
        }
        c->have_sample = 1;
        c->missed_run = 0;
        *use = 1;
        return HC_FAULT_NONE;
    }
    c->count.missed++;
    hc_plaus_missed(&c->plaus);
    if (c->missed_run < 0xffffu)
        c->missed_run++;
    if (c->missed_run > c->cfg.max_missed_steps)
        return HC_FAULT_SENSOR_TIMEOUT;
    *held = c->have_sample;
    return HC_FAULT_NONE;
}

static int clip(float *tau, const float lim[2])
{
    int sat = 0;
    for (int i = 0; i < 2; ++i) {
        if (tau[i] > lim[i]) {
            tau[i] = lim[i];
            sat = 1;
        } else if (tau[i] < -lim[i]) {
            tau[i] = -lim[i];
            sat = 1;
        }
    }
    return sat;
}

/* Hold output: tau = clip(g(q) - d qd), q the latest valid sample, qd = 0 unless fresh. */
static int hold_output(const hc_ctrl *c, int use, float tau[2], float x_m[2])
{
    if (!c->have_sample) {
        tau[0] = tau[1] = 0.0f;
        x_m[0] = x_m[1] = 0.0f;
        return 0;
    }
    const float zero[2] = {0.0f, 0.0f};
    hc_arm_eval ev;
    hc_arm_evaluate(&c->cfg.arm, c->q_rad, zero, &ev);
    for (int i = 0; i < 2; ++i) {
        const float qd = use ? c->qd_rad_s[i] : 0.0f;
        tau[i] = ev.g_nm[i] - c->cfg.hold_damping_nms * qd;
        x_m[i] = ev.x_m[i];
    }
    return clip(tau, c->cfg.design->tau_max_nm);
}

/* The law of eqs 3-4 on the stored sample. Returns 0, or -EDOM when J or M cannot be inverted
 * or a result is non-finite (the caller latches HC_FAULT_OUTPUT_NONFINITE). */
static int law(hc_ctrl *c, hc_ctrl_output *out, int *sat)
{
    const hc_design *d = c->cfg.design;
    const float ts = c->cfg.period_s;
    hc_arm_eval ev;
    hc_arm_evaluate(&c->cfg.arm, c->q_rad, c->qd_rad_s, &ev);

    float x_d[2], xd_d[2], xdd_d[2], fd[2];   /* setpoint position, rate, acceleration */
    for (int i = 0; i < 2; ++i) {
        hc_ramp_eval(&c->sp[HC_SP_X + i], c->k, ts, &x_d[i], &xd_d[i], &xdd_d[i]);
        hc_ramp_eval(&c->sp[HC_SP_FX + i], c->k, ts, &fd[i], NULL, NULL);
    }

    float e[2], y[2], a[2];
    for (int i = 0; i < 2; ++i)
        e[i] = c->f_n[i] - fd[i];
    hc_comp_output(&c->comp, e, y);
    for (int i = 0; i < 2; ++i) {
        const float x_e = x_d[i] - ev.x_m[i];
        const float xd_e = xd_d[i] - ev.xd_m_s[i];
        a[i] = xdd_d[i] + d->kv_per_s[i] * xd_e + d->kp_per_s2[i] * x_e - y[i] - ev.jdot_qd[i];
    }
    float u[2];
    /* eq 4: u = J^-1 [xdd_d + Kv xd_e + Kp x_e - y - Jdot qd] */
    if (hc_mat2_solve(ev.j[0][0], ev.j[0][1], ev.j[1][0], ev.j[1][1], a, 0.0f, u) < 0)
        return -EDOM;
    float tau[2], tau_c[2];
    for (int i = 0; i < 2; ++i)                               /* eq 3 (f by the arm: +J^T f) */
        tau[i] = ev.v_nm[i] + ev.m[i][0] * u[0] + ev.m[i][1] * u[1] + ev.j[0][i] * c->f_n[0] +
                 ev.j[1][i] * c->f_n[1];
    tau_c[0] = tau[0];
    tau_c[1] = tau[1];
    *sat = clip(tau_c, d->tau_max_nm);

    /* anti-windup: y_applied = y - J M^-1 (tau_c - tau) */
    float y_app[2] = {y[0], y[1]};
    if (*sat) {
        const float dtau[2] = {tau_c[0] - tau[0], tau_c[1] - tau[1]};
        float mi[2];
        if (hc_mat2_solve(ev.m[0][0], ev.m[0][1], ev.m[1][0], ev.m[1][1], dtau, 0.0f, mi) < 0)
            return -EDOM;
        for (int i = 0; i < 2; ++i)
            y_app[i] = y[i] - (ev.j[i][0] * mi[0] + ev.j[i][1] * mi[1]);
    }
    if (!isfinite(tau_c[0]) || !isfinite(tau_c[1]) || !isfinite(y_app[0]) || !isfinite(y_app[1]))
        return -EDOM;
    hc_comp_update(&c->comp, e, y, y_app);
    if (!hc_comp_state_finite(&c->comp))
        return -EDOM;
    for (int i = 0; i < 2; ++i) {
        out->tau_nm[i] = tau_c[i];
        out->x_m[i] = ev.x_m[i];
        out->x_d_m[i] = x_d[i];
        out->f_d_n[i] = fd[i];
        out->y[i] = y[i];
        out->f_n[i] = c->f_n[i];
    }
    return 0;
}

void hc_ctrl_step(hc_ctrl *c, const hc_ctrl_input *in, hc_ctrl_output *out)
{
    int use = 0, held = 0, sat = 0;
    const int v = guard(c, in, &use, &held);
    c->last_violation = (uint8_t)v;
    if (v != HC_FAULT_NONE)
        latch(c, v);
    c->count.steps++;
    if (held)
        c->count.held++;

    out->echo_seq = c->last_seq;
    out->held = (uint8_t)held;

    int ran = 0;   /* law() wrote every output field (it writes none when it fails) */
    if (c->mode == HC_CTRL_RUNNING) {
        if (law(c, out, &sat) < 0) {
            hc_comp_reset(&c->comp);
            latch(c, HC_FAULT_OUTPUT_NONFINITE);
            c->last_violation = HC_FAULT_OUTPUT_NONFINITE;
            sat = 0;
        } else {
            ran = 1;
        }
    }
    if (!ran) {
        for (int i = 0; i < 2; ++i) {
            out->tau_nm[i] = 0.0f;
            out->x_m[i] = out->x_d_m[i] = out->f_d_n[i] = out->y[i] = 0.0f;
            out->f_n[i] = c->f_n[i];
        }
    }
    if (c->mode == HC_CTRL_ARMED || c->mode == HC_CTRL_FAULT)
        sat = hold_output(c, use, out->tau_nm, out->x_m);
    /* DISABLED: zero torque, set above. */
    if (sat)
        c->count.saturated++;
    out->saturated = (uint8_t)sat;
    out->mode = c->mode;
    out->fault = c->fault;
    c->k++;
}

static int reachable(const hc_ctrl *c, float x, float z);

int hc_ctrl_command(hc_ctrl *c, int cmd)
{
    int rc = 0;
    switch (cmd) {
    case HC_CTRL_CMD_ARM:
        if (c->mode == HC_CTRL_ARMED)
            break;
        if (c->mode != HC_CTRL_DISABLED)
            rc = -EPERM;
        else if (!c->have_sample || c->missed_run != 0 || c->last_violation != HC_FAULT_NONE)
            rc = -EAGAIN;
        else
            c->mode = HC_CTRL_ARMED;
        break;
    case HC_CTRL_CMD_RUN:
        if (c->mode == HC_CTRL_RUNNING)
            break;
        if (c->mode != HC_CTRL_ARMED) {
            rc = -EPERM;
            break;
        }
        {
            float x[2];
            hc_arm_fk(&c->cfg.arm, c->q_rad, x);
            const float gx = c->target_set[HC_SP_X] ? c->target[HC_SP_X] : x[0];
            const float gz = c->target_set[HC_SP_Z] ? c->target[HC_SP_Z] : x[1];
            if (!reachable(c, gx, gz)) {   /* a pending pair set before any sample */
                rc = -EINVAL;
                break;
            }
            for (int i = 0; i < HC_SP_COUNT; ++i) {
                hc_ramp_hold(&c->sp[i], i < 2 ? x[i] : 0.0f);
                if (c->target_set[i])
                    hc_ramp_start(&c->sp[i], c->k, c->cfg.period_s, c->target[i],
                                  c->target_steps[i]);
            }
            hc_comp_reset(&c->comp);
            c->contact[0] = c->contact[1] = 0;
            c->mode = HC_CTRL_RUNNING;
        }
        break;
    case HC_CTRL_CMD_DISARM:
        if (c->mode == HC_CTRL_FAULT)
            rc = -EPERM;
        else
            c->mode = HC_CTRL_DISABLED;
        break;
    case HC_CTRL_CMD_CLEAR_FAULT:
        if (c->mode == HC_CTRL_ARMED || c->mode == HC_CTRL_RUNNING)
            rc = -EPERM;
        else if (c->mode == HC_CTRL_FAULT)
            reset_state(c);
        break;
    default:
        rc = -EINVAL;
        break;
    }
    if (rc < 0)
        c->count.rejected++;
    return rc;
}

static int reachable(const hc_ctrl *c, float x, float z)
{
    /* reachable with |sin q2| >= s_min  <=>  |cos q2| <= sqrt(1 - s_min^2) */
    const hc_arm_params *p = &c->cfg.arm;
    const float s = c->cfg.sin_q2_min;
    const float cmax = sqrtf(1.0f - s * s);
    const float l1 = p->l_m[0], l2 = p->l_m[1];
    const float r2 = x * x + z * z;
    const float base = l1 * l1 + l2 * l2;
    return r2 >= base - 2.0f * l1 * l2 * cmax && r2 <= base + 2.0f * l1 * l2 * cmax;
}

static int ramp_ok(const hc_ctrl *c, float ramp_s)
{
    return isfinite(ramp_s) && ramp_s >= 0.0f && ramp_s <= c->cfg.ramp_max_s;
}

static void apply(hc_ctrl *c, int axis, float value, float ramp_s)
{
    c->target[axis] = value;
    c->target_steps[axis] = (uint32_t)(ramp_s / c->cfg.period_s + 0.5f);
    c->target_set[axis] = 1;
    if (c->mode == HC_CTRL_RUNNING)
        hc_ramp_start(&c->sp[axis], c->k, c->cfg.period_s, value, c->target_steps[axis]);
}

/* The final position target of a position axis: its target, else where the arm is. Returns 0
 * when neither is known yet (no target and no valid sample). */
static int position_goal(const hc_ctrl *c, int axis, float *goal)
{
    if (c->mode == HC_CTRL_RUNNING) {
        *goal = c->sp[axis].p1;
        return 1;
    }
    if (c->target_set[axis]) {
        *goal = c->target[axis];
        return 1;
    }
    if (!c->have_sample)
        return 0;
    float x[2];
    hc_arm_fk(&c->cfg.arm, c->q_rad, x);
    *goal = x[axis];
    return 1;
}

float hc_ctrl_setpoint(const hc_ctrl *c, int axis)
{
    if (axis < 0 || axis >= HC_SP_COUNT)
        return 0.0f;
    if (c->mode == HC_CTRL_RUNNING) {
        float p;
        hc_ramp_eval(&c->sp[axis], c->k, c->cfg.period_s, &p, NULL, NULL);
        return p;
    }
    if (c->target_set[axis])
        return c->target[axis];
    float g = 0.0f;
    if (axis < 2)
        (void)position_goal(c, axis, &g);
    return g;
}

int hc_ctrl_set_setpoint(hc_ctrl *c, int axis, float value, float ramp_s)
{
    int ok = axis >= 0 && axis < HC_SP_COUNT && isfinite(value) && ramp_ok(c, ramp_s);
    if (ok && axis < 2) {
        float other;
        if (position_goal(c, 1 - axis, &other))
            ok = axis == HC_SP_X ? reachable(c, value, other) : reachable(c, other, value);
        else   /* the other axis is not known yet: RUN checks the pair */
            ok = fabsf(value) <= c->cfg.arm.l_m[0] + c->cfg.arm.l_m[1];
    } else if (ok) {
        ok = fabsf(value) <= c->cfg.f_max_n;
    }
    if (!ok) {
        c->count.rejected++;
        return -EINVAL;
    }
    apply(c, axis, value, ramp_s);
    return 0;
}

int hc_ctrl_set_target(hc_ctrl *c, const float x_m[2], const float f_n[2], float ramp_s)
{
    const int ok = isfinite(x_m[0]) && isfinite(x_m[1]) && isfinite(f_n[0]) && isfinite(f_n[1]) &&
                   ramp_ok(c, ramp_s) && reachable(c, x_m[0], x_m[1]) &&
                   fabsf(f_n[0]) <= c->cfg.f_max_n && fabsf(f_n[1]) <= c->cfg.f_max_n;
    if (!ok) {
        c->count.rejected++;
        return -EINVAL;
    }
    for (int i = 0; i < 2; ++i) {
        apply(c, HC_SP_X + i, x_m[i], ramp_s);
        apply(c, HC_SP_FX + i, f_n[i], ramp_s);
    }
    return 0;
}
