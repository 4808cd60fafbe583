/* selftest_core.c: the self-test of the real core (firmware/core), run identically on the
 * host and on the MCU: arm model (eq 1) on a grid and at the paper's configuration (eq 29),
 * the compensator executor against a closed form, guard and mode transitions, and the full
 * control step replaying the recorded sensor sequence. Every number a check depends on is also
 * printed as a value line, so the host and MCU results are compared too. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "hc_arm.h"
#include "hc_comp.h"
#include "hc_ctrl.h"
#include "scenario.h"
#include "selftest_internal.h"
#include "st_design.h"
#include "st_sequence.h"

#define DEG 0.0174532925f

/* ---- arm model --------------------------------------------------------------------------- */
static void selftest_arm(void)
{
    hc_arm_params p;
    hc_arm_params_default(&p);
    unsigned idx = 0, not_spd = 0, not_sym = 0;
    for (int a = -150; a <= 150; a += 30) {
        for (int b = -150; b <= 150; b += 60) {
            const float q[2] = {(float)a * DEG, (float)b * DEG};
            const float qd[2] = {0.5f, -1.2f};
            hc_arm_eval ev;
            hc_arm_evaluate(&p, q, qd, &ev);
            st_value("arm.x", idx, ev.x_m[0]);
            st_value("arm.z", idx, ev.x_m[1]);
            st_value("arm.j00", idx, ev.j[0][0]);
            st_value("arm.j01", idx, ev.j[0][1]);
            st_value("arm.j10", idx, ev.j[1][0]);
            st_value("arm.j11", idx, ev.j[1][1]);
            st_value("arm.det_j", idx, ev.det_j);
            st_value("arm.jdot_qd0", idx, ev.jdot_qd[0]);
            st_value("arm.jdot_qd1", idx, ev.jdot_qd[1]);
            st_value("arm.m00", idx, ev.m[0][0]);
            st_value("arm.m01", idx, ev.m[0][1]);
            st_value("arm.m11", idx, ev.m[1][1]);
            st_value("arm.v0", idx, ev.v_nm[0]);
            st_value("arm.v1", idx, ev.v_nm[1]);
            st_value("arm.g0", idx, ev.g_nm[0]);
            st_value("arm.g1", idx, ev.g_nm[1]);
            not_sym += ev.m[0][1] != ev.m[1][0];
            not_spd += !(ev.m[0][0] > 0.0f && ev.m[0][0] * ev.m[1][1] - ev.m[0][1] * ev.m[1][0] > 0.0f);
            ++idx;
        }
    }
    st_check("arm.mass_matrix_symmetric", not_sym == 0u, "M12 != M21 somewhere on the grid");
    st_check("arm.mass_matrix_positive_definite", not_spd == 0u, "M not positive definite on the grid");

    /* eq 29 at q = (60 deg, -120 deg): J = [0 1.7321; 2 1], Lambda = J^-T M J^-1 =
     * [0.6806 -0.5774; -0.5774 1.0417] (paper, rounded to 4 digits), x = (2, 0). */
    const float q[2] = HC_ST_Q0_RAD, zero[2] = {0.0f, 0.0f};
    hc_arm_eval ev;
    hc_arm_evaluate(&p, q, zero, &ev);
    const float jw[4] = {0.0f, 1.7321f, 2.0f, 1.0f};
    const float j[4] = {ev.j[0][0], ev.j[0][1], ev.j[1][0], ev.j[1][1]};
    float jerr = 0.0f;
    for (int i = 0; i < 4; ++i) {
        jerr = fmaxf(jerr, fabsf(j[i] - jw[i]));
    }
    /* Lambda = (J M^-1 J^T)^-1 */
    const float md = ev.m[0][0] * ev.m[1][1] - ev.m[0][1] * ev.m[1][0];
    const float mi[4] = {ev.m[1][1] / md, -ev.m[0][1] / md, -ev.m[1][0] / md, ev.m[0][0] / md};
    float t[4], w[4];   /* t = J M^-1, w = t J^T */
    for (int r = 0; r < 2; ++r) {
        for (int c = 0; c < 2; ++c) {
            t[2 * r + c] = j[2 * r] * mi[c] + j[2 * r + 1] * mi[2 + c];
        }
    }
    for (int r = 0; r < 2; ++r) {
        for (int c = 0; c < 2; ++c) {
            w[2 * r + c] = t[2 * r] * j[2 * c] + t[2 * r + 1] * j[2 * c + 1];
        }
    }
    const float wd = w[0] * w[3] - w[1] * w[2];
    const float lam[4] = {w[3] / wd, -w[1] / wd, -w[2] / wd, w[0] / wd};
    const float lw[4] = {0.6806f, -0.5774f, -0.5774f, 1.0417f};
    float lerr = 0.0f;
    for (int i = 0; i < 4; ++i) {
        lerr = fmaxf(lerr, fabsf(lam[i] - lw[i]));
        st_value("arm.eq29.lambda", (unsigned)i, lam[i]);
        st_value("arm.eq29.j", (unsigned)i, j[i]);
    }
    st_check("arm.eq29_jacobian", jerr <= 1.0e-4f, "J(60, -120 deg) differs from eq 29 by > 1e-4");
    st_check("arm.eq29_lambda", lerr <= 1.0e-4f, "Lambda differs from eq 29 by > 1e-4");
    st_check("arm.eq29_position", fabsf(ev.x_m[0] - 2.0f) <= 1e-5f && fabsf(ev.x_m[1]) <= 1e-5f,
             "x(60, -120 deg) != (2, 0)");

    hc_st_region_name(HC_ST_REGION_ARM, "arm.evaluate");
    const float qd[2] = {0.3f, -0.2f};
    for (unsigned k = 0; k < 8u; ++k) {
        const float qk[2] = {q[0] + 0.01f * (float)k, q[1] - 0.01f * (float)k};
        hc_probe(2u * HC_ST_REGION_ARM);
        hc_arm_evaluate(&p, qk, qd, &ev);
        hc_probe(2u * HC_ST_REGION_ARM + 1u);
        st_value("arm.region.v0", k, ev.v_nm[0]);
    }
}

/* ---- compensator executor ------------------------------------------------------------------ */
/* The PI design's response to any input, by another route, in double: x_k = ts sum_{j<k} e_j,
 * y_k = hi x_k + hp e_k. The input is processed in two halves (state carries over), the output
 * buffer has canaries on both sides. Stated bounds: relative error <= 1e-5 of the peak, SNR >=
 * 100 dB. */
static void selftest_comp(void)
{
    hc_comp c;
    st_check("comp.init", hc_comp_init(&c, &hc_st_pi_design) == 0, "hc_comp_init refused the design");
    enum { N = 400, CANARY = 4 };
    static float buf[CANARY + 2 * N + CANARY];
    const float canary = -12345.678f;
    for (unsigned i = 0; i < sizeof buf / sizeof buf[0]; ++i) buf[i] = canary;
    float *y = &buf[CANARY];
    double sum[2] = {0.0, 0.0}, err2 = 0.0, sig2 = 0.0, peak = 0.0, worst = 0.0;
    for (int half = 0; half < 2; ++half) {
        for (int k = half * N / 2; k < (half + 1) * N / 2; ++k) {
            const float e[2] = {10.0f * sinf(0.05f * (float)k), -5.0f + 3.0f * cosf(0.031f * (float)k)};
            hc_comp_output(&c, e, &y[2 * k]);
            hc_comp_update(&c, e, &y[2 * k], &y[2 * k]);
            for (int i = 0; i < 2; ++i) {
                const double want = (double)HC_ST_PI_HI * 0.001 * sum[i] + (double)HC_ST_PI_HP * (double)e[i];
                const double d = (double)y[2 * k + i] - want;
                err2 += d * d;
                sig2 += want * want;
                peak = fmax(peak, fabs(want));
                worst = fmax(worst, fabs(d));
                sum[i] += (double)e[i];
            }
        }
    }
    for (int k = 0; k < N; k += 8) {
        st_value("comp.pi.y0", (unsigned)k, y[2 * k]);
        st_value("comp.pi.y1", (unsigned)k, y[2 * k + 1]);
    }
    int canary_ok = 1;
    for (unsigned i = 0; i < CANARY; ++i) {
        canary_ok &= buf[i] == canary && buf[CANARY + 2 * N + i] == canary;
    }
    const double snr_db = 10.0 * log10(sig2 / (err2 > 0.0 ? err2 : 1e-300));
    st_check("comp.pi_closed_form_rel_error", worst <= 1e-5 * peak, "relative error > 1e-5 of peak");
    st_check("comp.pi_closed_form_snr", snr_db >= 100.0, "SNR < 100 dB");
    st_check("comp.canaries", canary_ok, "a write outside the output buffer");

    hc_st_region_name(HC_ST_REGION_COMP, "comp.output+update");
    const hc_design *d = hc_st_design();
    st_check("comp.init_selftest_design", hc_comp_init(&c, d) == 0, "hc_comp_init refused the design");
    for (unsigned k = 0; k < 8u; ++k) {
        const float e[2] = {0.5f * (float)k, -1.0f};
        float yk[2];
        hc_probe(2u * HC_ST_REGION_COMP);
        hc_comp_output(&c, e, yk);
        hc_comp_update(&c, e, yk, yk);
        hc_probe(2u * HC_ST_REGION_COMP + 1u);
        st_value("comp.region.y1", k, yk[1]);
    }
}

/* ---- guard and modes ------------------------------------------------------------------------ */
static hc_ctrl g_guard_ctrl;

static hc_ctrl_input valid_input(uint8_t seq)
{
    hc_ctrl_input in;
    const float q[2] = HC_ST_Q0_RAD;
    in.fresh = 1u;
    in.seq = (uint8_t)(seq % 16u);
    in.q_rad[0] = q[0];
    in.q_rad[1] = q[1];
    in.qd_rad_s[0] = in.qd_rad_s[1] = 0.0f;
    in.f_n[0] = in.f_n[1] = 0.0f;
    return in;
}

/* Arms and runs from a clean DISABLED state; returns the next seq to use. */
static uint8_t arm_and_run(hc_ctrl *c, uint8_t seq)
{
    hc_ctrl_output out;
    hc_ctrl_input in = valid_input(seq++);
    hc_ctrl_step(c, &in, &out);
    (void)hc_ctrl_command(c, HC_CTRL_CMD_ARM);
    in = valid_input(seq++);
    hc_ctrl_step(c, &in, &out);
    (void)hc_ctrl_command(c, HC_CTRL_CMD_RUN);
    in = valid_input(seq++);
    hc_ctrl_step(c, &in, &out);
    return seq;
}

static void expect_fault(const char *name, hc_ctrl *c, const hc_ctrl_input *bad, unsigned want)
{
    hc_ctrl_output out;
    hc_ctrl_step(c, bad, &out);
    st_value("guard.fault", want, (float)out.fault);
    st_value("guard.tau0", want, out.tau_nm[0]);
    st_value("guard.tau1", want, out.tau_nm[1]);
    st_check(name, out.fault == want && out.mode == HC_CTRL_FAULT && isfinite(out.tau_nm[0]) &&
                       isfinite(out.tau_nm[1]),
             "fault code, FAULT mode or finite safe torque missing");
    /* latched: a good sample does not leave FAULT, RUN is refused, CLEAR goes to DISABLED */
    hc_ctrl_input good = valid_input((uint8_t)(bad->seq + 1u));
    hc_ctrl_step(c, &good, &out);
    const int run_rc = hc_ctrl_command(c, HC_CTRL_CMD_RUN);
    const int still = out.mode == HC_CTRL_FAULT && out.fault == want;
    const int clear_rc = hc_ctrl_command(c, HC_CTRL_CMD_CLEAR_FAULT);
    good.seq = (uint8_t)((good.seq + 1u) % 16u);
    hc_ctrl_step(c, &good, &out);
    st_check("guard.latched_until_clear", still && run_rc < 0 && clear_rc == 0 &&
                                             out.mode == HC_CTRL_DISABLED && out.fault == 0u,
             "fault not latched, RUN accepted in FAULT, or CLEAR did not disable");
}

static void selftest_guard(void)
{
    hc_ctrl_config cfg;
    hc_ctrl_config_default(&cfg, &hc_st_pi_design);
    hc_ctrl *c = &g_guard_ctrl;
    st_check("guard.init", hc_ctrl_init(c, &cfg) == 0, "hc_ctrl_init failed");

    /* DISABLED: zero torque. ARMED: gravity hold; at q0 with qd = 0 the closed form is
     * g1 = (m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1 + q2) = 19.62, g2 = m2 lc2 g cos(q1+q2)
     * = 4.905 N m. */
    hc_ctrl_output out;
    hc_ctrl_input in = valid_input(0);
    hc_ctrl_step(c, &in, &out);
    st_check("mode.disabled_zero_torque", out.mode == HC_CTRL_DISABLED && out.tau_nm[0] == 0.0f &&
                                              out.tau_nm[1] == 0.0f, "DISABLED output not zero");
    st_check("mode.run_refused_when_disabled", hc_ctrl_command(c, HC_CTRL_CMD_RUN) < 0,
             "RUN accepted from DISABLED");
    st_check("mode.arm", hc_ctrl_command(c, HC_CTRL_CMD_ARM) == 0, "ARM refused");
    in = valid_input(1);
    hc_ctrl_step(c, &in, &out);
    st_value("mode.hold.tau0", 0, out.tau_nm[0]);
    st_value("mode.hold.tau1", 0, out.tau_nm[1]);
    st_check("mode.armed_gravity_hold", out.mode == HC_CTRL_ARMED &&
                                            fabsf(out.tau_nm[0] - 19.62f) < 1e-3f &&
                                            fabsf(out.tau_nm[1] - 4.905f) < 1e-3f,
             "ARMED output is not g(q) = (19.62, 4.905) N m");
    st_check("mode.disarm", hc_ctrl_command(c, HC_CTRL_CMD_DISARM) == 0, "DISARM refused");

    uint8_t seq = 2;
    /* codes from hc_fault.h, explicit and never renumbered */
    seq = arm_and_run(c, seq);
    in = valid_input(seq++);
    in.q_rad[0] = NAN;
    expect_fault("guard.nonfinite_q", c, &in, 1u);
    seq = (uint8_t)(seq + 2u);
    seq = arm_and_run(c, seq);
    in = valid_input(seq++);
    in.q_rad[0] = 3.5f;
    expect_fault("guard.q_range", c, &in, 2u);
    seq = (uint8_t)(seq + 2u);
    seq = arm_and_run(c, seq);
    in = valid_input(seq++);
    in.qd_rad_s[1] = 25.0f;
    expect_fault("guard.qd_range", c, &in, 3u);
    seq = (uint8_t)(seq + 2u);
    seq = arm_and_run(c, seq);
    in = valid_input(seq++);
    in.f_n[1] = -2000.0f;
    expect_fault("guard.f_range", c, &in, 4u);
    seq = (uint8_t)(seq + 2u);
    seq = arm_and_run(c, seq);
    in = valid_input((uint8_t)(seq - 1u));    /* the counter repeats */
    expect_fault("guard.counter_repeat", c, &in, 6u);
    seq = (uint8_t)(seq + 2u);
    seq = arm_and_run(c, seq);
    in = valid_input(seq++);
    in.q_rad[1] = 0.01f;                       /* |sin q2| < 0.05 */
    expect_fault("guard.singular", c, &in, 7u);
    seq = (uint8_t)(seq + 2u);
    seq = arm_and_run(c, seq);
    in = valid_input(seq);
    in.fresh = 0u;                             /* 2 misses are bridged, the 3rd latches */
    hc_ctrl_step(c, &in, &out);
    hc_ctrl_step(c, &in, &out);
    st_check("guard.two_misses_bridged", out.mode == HC_CTRL_RUNNING && out.held == 1u,
             "a bridged miss left RUNNING or was not marked held");
    expect_fault("guard.timeout", c, &in, 5u);
}

/* ---- the full control step over the recorded sequence ------------------------------------- */
static hc_ctrl g_replay_ctrl, g_disabled_ctrl;

static void selftest_replay(void)
{
    const hc_design *d = hc_st_design();
    hc_ctrl_config cfg;
    hc_ctrl_config_default(&cfg, d);
    st_check("replay.init", hc_ctrl_init(&g_replay_ctrl, &cfg) == 0 &&
                                hc_ctrl_init(&g_disabled_ctrl, &cfg) == 0, "hc_ctrl_init failed");
    hc_st_info(hc_st_sequence_design);
    hc_st_region_name(HC_ST_REGION_STEP, "ctrl.step(RUNNING)");
    hc_st_region_name(HC_ST_REGION_STEP_DISABLED, "ctrl.step(DISABLED:guard+zero)");
    int refused = 0;
    float worst = 0.0f, peak = 0.0f;
    unsigned running_steps = 0;
    hc_st_region_name(HC_ST_REGION_UNPACK, "can.unpack_sensor+map(2_frames)");
    hc_st_region_name(HC_ST_REGION_PACK, "can.pack_torque");
    hc_st_region_name(HC_ST_REGION_FULL, "full_step(unpack+ctrl.step+pack)");
    unsigned bad_frames = 0, bad_torque_frames = 0;
    for (unsigned k = 0; k < hc_st_sequence_len; ++k) {
        const hc_st_sample *s = &hc_st_sequence[k];
        refused += hc_st_scenario_apply(&g_replay_ctrl, k);
        const int running = g_replay_ctrl.mode == HC_CTRL_RUNNING;
        hc_ctrl_input in;
        hc_ctrl_output out;
        hc_can_frame tx;
        int urc, prc;
        /* Even steps: the whole step as one region; odd steps: its parts, one region each. */
        if (running && (k & 1u) == 0u) {
            hc_probe(2u * HC_ST_REGION_FULL);
            urc = hc_st_input_from_frames(s->sensor, &in);
            hc_ctrl_step(&g_replay_ctrl, &in, &out);
            prc = hc_st_torque_frame(&out, (uint8_t)k, &tx);
            hc_probe(2u * HC_ST_REGION_FULL + 1u);
        } else if (running) {
            hc_probe(2u * HC_ST_REGION_UNPACK);
            urc = hc_st_input_from_frames(s->sensor, &in);
            hc_probe(2u * HC_ST_REGION_UNPACK + 1u);
            hc_probe(2u * HC_ST_REGION_STEP);
            hc_ctrl_step(&g_replay_ctrl, &in, &out);
            hc_probe(2u * HC_ST_REGION_STEP + 1u);
            hc_probe(2u * HC_ST_REGION_PACK);
            prc = hc_st_torque_frame(&out, (uint8_t)k, &tx);
            hc_probe(2u * HC_ST_REGION_PACK + 1u);
        } else {
            urc = hc_st_input_from_frames(s->sensor, &in);
            hc_ctrl_step(&g_replay_ctrl, &in, &out);
            prc = hc_st_torque_frame(&out, (uint8_t)k, &tx);
        }
        running_steps += (unsigned)running;
        bad_frames += (urc != 0) + (prc <= 0);
        hc_ctrl_output out_dis;
        hc_probe(2u * HC_ST_REGION_STEP_DISABLED);
        hc_ctrl_step(&g_disabled_ctrl, &in, &out_dis);
        hc_probe(2u * HC_ST_REGION_STEP_DISABLED + 1u);
        /* The torque frame as the plant reads it (can/proto's table: 0.005 N m per LSB,
         * rounded): it must unpack, echo the sample's counter, carry the mode, and hold the
         * torque to half an LSB. (Its bytes are not compared host vs MCU: a 1e-5 difference in
         * tau can round to the next LSB and change the CRC.) */
        hc_msg_torque back;
        if (prc > 0 && hc_can_unpack_torque(&tx, &back) == 0) {
            bad_torque_frames += back.echo_seq != in.seq || back.mode != out.mode ||
                                 !(fabsf(back.tau_nm[0] - out.tau_nm[0]) <= 0.0025f + 1e-5f) ||
                                 !(fabsf(back.tau_nm[1] - out.tau_nm[1]) <= 0.0025f + 1e-5f);
        } else {
            ++bad_torque_frames;
        }
        for (int i = 0; i < 2; ++i) {
            worst = fmaxf(worst, fabsf(out.tau_nm[i] - s->tau_nm[i]));
            peak = fmaxf(peak, fabsf(s->tau_nm[i]));
        }
        if (k % 4u == 0u) {
            st_value("step.tau0", k, out.tau_nm[0]);
            st_value("step.tau1", k, out.tau_nm[1]);
            st_value("step.y1", k, out.y[1]);
            st_value("step.mode", k, (float)out.mode);
        }
    }
    st_check("replay.scenario_accepted", refused == 0, "a scenario command was refused");
    st_check("replay.frames_ok", bad_frames == 0u, "a sensor frame was refused or a torque frame not packed");
    st_check("replay.torque_frames_decode", bad_torque_frames == 0u,
             "a torque frame did not unpack to the step's echo, mode and torque (+-half LSB)");
    st_check("replay.ran", running_steps + 3u >= hc_st_sequence_len, "the replay left RUNNING");
    /* the recording is the host build of this core: the host must reproduce it exactly, the MCU
     * within the float tolerance of the comparison (stated in tests/firmware/mcu_selftest.sh) */
    hc_st_uint("replay.worst_tau_diff_vs_recording_uNm", (unsigned long)(worst * 1.0e6f + 0.5f));
    st_check("replay.matches_recording", worst <= 1e-4f * (peak > 1.0f ? peak : 1.0f),
             "torques differ from the recording by more than 1e-4 of the peak");
}

void hc_selftest_core(void)
{
    selftest_arm();
    selftest_comp();
    if (hc_st_golden_available()) {
        hc_st_golden();
    } else {
        hc_st_info("golden vectors: no generated design in this build (codegen emitter absent)");
    }
    selftest_guard();
    selftest_replay();
}
