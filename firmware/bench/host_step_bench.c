/* host_step_bench.c: fw-step-bench [STEPS] -- nanoseconds per firmware control step on the host.
 *
 * The host build of the firmware core runs in closed loop with the MCU self-test's plant
 * (firmware/platform/stm32f4/selftest/plant.h: the arm of eq 1 against a 1e5 N/m wall, eq 5)
 * through the self-test's operator script (scenario.h: ARM, RUN, a 0.4 s ramp into contact at
 * f_d = -10 N) and then STEPS - 1200 more steps of force regulation, with the self-test's design
 * (st_design.h), so the same work is measured here as on the Cortex-M4F under QEMU.
 *
 * Like the MCU self-test, even steps time the full step (unpack the two sensor frames + the
 * control step + pack the torque frame) as one region and odd steps time its parts one by one;
 * each step also times the arm model (hc_arm_evaluate), the compensator (output + update) on a
 * copy of the controller's state, and the guard (a second controller kept DISABLED: guard +
 * zero output). Each region is bracketed by clock_gettime(CLOCK_MONOTONIC); the bracket's own
 * cost (an empty region) is measured the same way and printed, not subtracted.
 * The plant runs between steps and is not timed.
 *
 * Prints one line per figure: "KEY VALUE UNIT", keys as in build/bench/results.json, then the
 * final mode/fault so a run that left RUNNING is visible. Exit 1 when the loop faulted. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hc_arm.h"
#include "hc_cli.h"
#include "hc_comp.h"
#include "hc_ctrl.h"
#include "plant.h"
#include "scenario.h"
#include "st_design.h"

enum { R_FULL, R_UNPACK, R_STEP, R_PACK, R_ARM, R_COMP, R_GUARD, R_EMPTY, R_COUNT };
static const char *const g_key[R_COUNT] = {
    "host_ns_per_step", "host_ns_unpack", "host_ns_ctrl_step", "host_ns_pack",
    "host_ns_arm_model", "host_ns_compensator", "host_ns_guard", "host_ns_timer_overhead"};

static uint32_t *g_ns[R_COUNT];
static size_t g_n[R_COUNT];

static inline uint64_t now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

static inline void rec(int r, uint64_t t0, uint64_t t1)
{
    const uint64_t d = t1 - t0;
    g_ns[r][g_n[r]++] = d > UINT32_MAX ? UINT32_MAX : (uint32_t)d;
}

static int cmp_u32(const void *a, const void *b)
{
    const uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

/* Nearest-rank quantile of a sorted array. */
static uint32_t quantile(const uint32_t *v, size_t n, double q)
{
    size_t i = (size_t)(q * (double)n);
    return v[i >= n ? n - 1 : i];
}

static volatile float g_sink;

int main(int argc, char **argv)
{
    static const char usage[] =
        "usage: fw-step-bench [STEPS >= 2400] (default 1000000)\n"
        "  host nanoseconds per control step of the firmware core (tests/bench/README.md)\n";
    unsigned long steps = 1000000ul;
    if (hc_cli_info(argc, argv, "fw-step-bench", usage)) return 0;
    if (argc > 2 || (argc == 2 && (steps = strtoul(argv[1], NULL, 10)) < 2400ul))
        return hc_cli_usage_error("fw-step-bench", usage, argc > 2 ? "too many arguments" : "STEPS must be a number >= 2400");
    for (int r = 0; r < R_COUNT; ++r) {
        g_ns[r] = malloc(steps * sizeof(uint32_t));
        if (!g_ns[r]) {
            fprintf(stderr, "%s:%d: out of memory for %lu samples\n", __FILE__, __LINE__, steps);
            return 1;
        }
    }
    const hc_design *design = hc_st_design();
    hc_ctrl_config cfg;
    hc_ctrl_config_default(&cfg, design);
    static hc_ctrl ctrl, disabled;
    if (hc_ctrl_init(&ctrl, &cfg) != 0 || hc_ctrl_init(&disabled, &cfg) != 0) {
        fprintf(stderr, "%s:%d: hc_ctrl_init failed for design %s\n", __FILE__, __LINE__, design->name);
        return 1;
    }
    hc_st_plant plant;
    const float q0[2] = HC_ST_Q0_RAD;
    hc_st_plant_init(&plant, q0, HC_ST_Z_SURFACE_M, HC_ST_WALL_E_N_M);

    float tau_applied[2] = {0.0f, 0.0f};
    unsigned long running = 0, refused = 0, bad_frames = 0;
    hc_ctrl_output out = {0};
    for (unsigned long k = 0; k < steps; ++k) {
        hc_msg_sensor_a a;
        hc_msg_sensor_b b;
        hc_can_frame sensor[2], tx;
        a.seq = b.seq = (uint8_t)(k % 16u);
        memcpy(a.q_rad, plant.q_rad, sizeof a.q_rad);
        memcpy(b.qd_rad_s, plant.qd_rad_s, sizeof b.qd_rad_s);
        hc_st_plant_force(&plant, a.f_n);
        if (hc_can_pack_sensor(&a, &b, sensor) != 2) {
            fprintf(stderr, "%s:%d: hc_can_pack_sensor failed at step %lu\n", __FILE__, __LINE__, k);
            return 1;
        }
        refused += (unsigned long)hc_st_scenario_apply(&ctrl, (uint32_t)k);
        hc_ctrl_input in;
        int urc, prc;
        uint64_t t0, t1, t2, t3;
        if ((k & 1u) == 0u) {
            t0 = now_ns();
            urc = hc_st_input_from_frames(sensor, &in);
            hc_ctrl_step(&ctrl, &in, &out);
            prc = hc_st_torque_frame(&out, (uint8_t)k, &tx);
            t1 = now_ns();
            rec(R_FULL, t0, t1);
        } else {
            t0 = now_ns();
            urc = hc_st_input_from_frames(sensor, &in);
            t1 = now_ns();
            hc_ctrl_step(&ctrl, &in, &out);
            t2 = now_ns();
            prc = hc_st_torque_frame(&out, (uint8_t)k, &tx);
            t3 = now_ns();
            rec(R_UNPACK, t0, t1);
            rec(R_STEP, t1, t2);
            rec(R_PACK, t2, t3);
        }
        bad_frames += (unsigned long)((urc != 0) + (prc <= 0));
        running += out.mode == HC_CTRL_RUNNING;

        /* the parts inside the control step, on this step's sample and a copy of the state */
        hc_arm_eval ev;
        t0 = now_ns();
        hc_arm_evaluate(&cfg.arm, in.q_rad, in.qd_rad_s, &ev);
        t1 = now_ns();
        rec(R_ARM, t0, t1);
        hc_comp comp = ctrl.comp;
        float e[HC_AXES], y[HC_AXES];
        for (int i = 0; i < HC_AXES; ++i) {
            e[i] = out.f_n[i] - out.f_d_n[i];
        }
        t0 = now_ns();
        hc_comp_output(&comp, e, y);
        hc_comp_update(&comp, e, y, y);
        t1 = now_ns();
        rec(R_COMP, t0, t1);
        hc_ctrl_output out_dis;
        t0 = now_ns();
        hc_ctrl_step(&disabled, &in, &out_dis);
        t1 = now_ns();
        rec(R_GUARD, t0, t1);
        t0 = now_ns();
        t1 = now_ns();
        rec(R_EMPTY, t0, t1);
        g_sink = ev.v_nm[0] + y[0] + out_dis.tau_nm[0] + (float)tx.data[1];

        /* the torque computed from sample k acts from step k + 1 (delay_steps = 1) */
        hc_st_plant_advance(&plant, tau_applied, cfg.period_s, 20u);
        memcpy(tau_applied, out.tau_nm, sizeof tau_applied);
    }
    printf("# fw-step-bench: %lu steps (%lu RUNNING), design %s, %lu refused commands, %lu bad frames\n",
           steps, running, design->name, refused, bad_frames);
    printf("# regions timed with clock_gettime(CLOCK_MONOTONIC); quantiles by nearest rank; ns\n");
    for (int r = 0; r < R_COUNT; ++r) {
        qsort(g_ns[r], g_n[r], sizeof(uint32_t), cmp_u32);
        printf("%s_p50 %u ns\n", g_key[r], quantile(g_ns[r], g_n[r], 0.50));
        printf("%s_p99 %u ns\n", g_key[r], quantile(g_ns[r], g_n[r], 0.99));
        printf("%s_max %u ns\n", g_key[r], g_ns[r][g_n[r] - 1]);
        printf("%s_count %zu samples\n", g_key[r], g_n[r]);
        free(g_ns[r]);
    }
    printf("host_final_mode %u mode\nhost_final_fault %u code\nhost_final_fz %.3f N\n", out.mode,
           out.fault, (double)out.f_n[1]);
    if (out.mode != HC_CTRL_RUNNING || refused || bad_frames) {
        fprintf(stderr, "%s:%d: the loop left RUNNING (mode %u, fault %u) or refused input\n",
                __FILE__, __LINE__, out.mode, out.fault);
        return 1;
    }
    return 0;
}
