/* hc_ctrl.h: the control step of the portable core: guard, mode machine, setpoint ramps and
 * the paper's law (eqs 3-4) with torque limits and back-calculation anti-windup.
 *
 * Per step, from one sensor sample (q, qd, f_s) of step k:
 *   x_e = x_d - x,  xd_e = xd_d - J qd,  e = f_s - f_d,  y = H*e   (hc_comp_output)
 *   u   = J^-1 [xdd_d + Kv xd_e + Kp x_e - y - Jdot qd]             (eq 4, as printed)
 *   tau = v^(q, qd) + M^(q) u + J^T f_s                            (eq 3 with f = force BY the
 *                                     end effector ON the environment; see hc_can_msgs.h)
 *   tau_c = clip(tau, +-tau_max_nm),  y_applied = y - J M^-1 (tau_c - tau)
 *   x_H <- A x_H + B e + L (y_applied - y)                           (hc_comp_update)
 * The same law runs in free motion (f_s = 0) and in contact: there is no mode switch between them.
 * tau_c acts delay_steps (1) steps after the sample; the design assumes it.
 *
 * Modes (values equal hc_mode in hc_can_msgs.h):
 *   DISABLED --ARM--> ARMED --RUN--> RUNNING;  ARMED/RUNNING --DISARM--> DISABLED;
 *   any guard violation while ARMED/RUNNING --> FAULT (latched);  FAULT --CLEAR--> DISABLED.
 * Outputs: DISABLED: zero torque. ARMED and FAULT: the hold output, gravity hold with joint
 * damping, tau = clip(g(q) - d_hold qd), with q the latest valid sample (a sample that failed the
 * guard is never used) and qd = 0 unless this step's sample is valid. Gravity hold keeps the arm
 * where it is instead of dropping it onto the surface (zero torque would); the damping brings a
 * moving arm to rest.
 *
 * Guard, every step, before anything reaches the compensator or the torque: finite values, q in
 * [q_min, q_max], |qd| <= qd_max, |f| <= f_max, |sin q2| >= sin_q2_min, counter advancing, data
 * fresh. A step without fresh data (fresh = 0), or a counter gap of g (g - 1 lost samples),
 * counts missed steps; up to max_missed_steps consecutive misses are bridged by holding the
 * last valid sample, one more latches HC_FAULT_SENSOR_TIMEOUT in that same step.
 * Counters are 4-bit (mod 16), so a gap is only seen modulo 16.
 * Then the force plausibility (hc_plaus.h): a force changing faster than the stiffest surface
 * of the design (hc_design.stiffness_max_n_per_m) allows at the measured speed latches
 * HC_FAULT_F_RATE, a reading stuck while the force setpoint moves HC_FAULT_F_STUCK; both in the
 * step of the sample, which is not used.
 * Lost contact (HC_FAULT_CONTACT_LOST), while RUNNING, per axis i: a pressing sample (f_i the
 * sign of f_d,i, |f_i| >= |f_d,i| / 2 and > u = 2 df + 6 s_f) records the tool position x_c,i and
 * the press direction s_i = sign f_i (the surface is then at or beyond x_c,i: the tool
 * penetrates it). An unloaded sample (|f_i| <= u) while f_d,i still presses the same way
 * (s_i f_d,i > u) and the tool is beyond x_c,i,
 *   s_i (x_i - x_c,i) > d_i = 2 sum_j |J_ij| (dq_pos + 6 s_q),
 * cannot touch the surface that was there: it gave way. d_i is the position reading's
 * resolution and noise through J with a margin of 2 (6e-5 m at the paper's pose, noise-free).
 * The hold output then stops the tool (firmware/README.md gives the stopping distance).
 *
 * No allocation, no I/O, no globals: all state is in the caller's hc_ctrl.
 */
#ifndef HC_CTRL_H
#define HC_CTRL_H

#include <stdint.h>

#include "hc_arm.h"
#include "hc_comp.h"
#include "hc_fault.h"
#include "hc_plaus.h"
#include "hc_ramp.h"

typedef enum hc_ctrl_mode {
    HC_CTRL_DISABLED = 0,
    HC_CTRL_ARMED = 1,
    HC_CTRL_RUNNING = 2,
    HC_CTRL_FAULT = 3
} hc_ctrl_mode;

typedef enum hc_ctrl_cmd {
    HC_CTRL_CMD_DISARM = 0,
    HC_CTRL_CMD_ARM = 1,
    HC_CTRL_CMD_RUN = 2,
    HC_CTRL_CMD_CLEAR_FAULT = 3
} hc_ctrl_cmd;

/* Setpoint axes: x_d (x, z) and f_d (x, z). Each has its own ramp. */
typedef enum hc_ctrl_axis {
    HC_SP_X = 0,
    HC_SP_Z = 1,
    HC_SP_FX = 2,
    HC_SP_FZ = 3
} hc_ctrl_axis;
#define HC_SP_COUNT 4

#define HC_SEQ_MOD 16u

typedef struct hc_ctrl_config {
    hc_arm_params arm;          /* model used for M^, v^, J (eq 3, 4) */
    const hc_design *design;    /* compensator, Kp, Kv, torque limits */
    float period_s;             /* step period; must equal design->ts_s */
    float q_min_rad[2];
    float q_max_rad[2];
    float qd_max_rad_s;
    float f_max_n;              /* per component */
    float sin_q2_min;           /* singularity guard */
    uint16_t max_missed_steps;  /* consecutive missing samples bridged by holding */
    float hold_damping_nms;     /* d_hold of the hold output */
    float ramp_max_s;           /* longest accepted setpoint ramp */
    float f_resolution_n;       /* resolution of the force reading (plausibility, hc_plaus.h) */
    float qd_resolution_rad_s;  /* resolution of the rate reading */
    float f_noise_n;            /* declared white-noise sigma of the force reading, 0: noise-free */
    float qd_noise_rad_s;       /* declared white-noise sigma of the rate reading */
    float plaus_margin;         /* margin on the physical force-rate bound */
    float q_resolution_rad;     /* resolution of the angle reading (lost contact) */
    float q_noise_rad;          /* declared white-noise sigma of the angle reading */
} hc_ctrl_config;

typedef struct hc_ctrl_input {
    uint8_t fresh;          /* 1: a complete, unpacked sensor sample arrived for this step */
    uint8_t seq;            /* its step counter, 0..15 */
    float q_rad[2];
    float qd_rad_s[2];
    float f_n[2];           /* force by the end effector on the environment */
} hc_ctrl_input;

typedef struct hc_ctrl_output {
    float tau_nm[2];        /* joint torque command (after limits) */
    uint8_t mode;           /* hc_ctrl_mode after this step */
    uint8_t fault;          /* hc_fault_code latched (HC_FAULT_NONE if none) */
    uint8_t saturated;      /* 1 when a torque limit clipped the command */
    uint8_t held;           /* 1 when this step bridged a missing sample */
    uint8_t echo_seq;       /* counter of the sample this step answers */
    float x_m[2];           /* end-effector position used this step */
    float x_d_m[2];         /* position setpoint this step */
    float f_d_n[2];         /* force setpoint this step */
    float f_n[2];           /* force sample used this step */
    float y[2];             /* compensator output H*(f_s - f_d), m/s^2 */
} hc_ctrl_output;

typedef struct hc_ctrl_counters {
    uint32_t steps;
    uint32_t missed;        /* steps without fresh data or lost samples, total */
    uint32_t held;          /* steps bridged by holding */
    uint32_t saturated;     /* steps with a clipped torque */
    uint32_t rejected;      /* commands and setpoints refused */
    uint32_t faults;        /* faults latched */
} hc_ctrl_counters;

typedef struct hc_ctrl {
    hc_ctrl_config cfg;
    hc_comp comp;
    hc_plaus plaus;
    uint8_t contact[2];       /* axis i loaded since RUN: x_contact_m and contact_sign valid */
    float contact_sign[2];    /* sign f_i of the last loaded sample */
    float x_contact_m[2];     /* tool position at the last loaded sample */
    uint8_t mode;
    uint8_t fault;
    uint8_t last_violation;   /* guard result of the latest step, in any mode */
    uint8_t have_sample;      /* a valid sample has been seen */
    uint8_t have_seq;
    uint8_t last_seq;
    uint8_t target_set[HC_SP_COUNT];
    uint16_t missed_run;      /* consecutive missed steps */
    uint32_t k;               /* step index */
    float q_rad[2], qd_rad_s[2], f_n[2];   /* latest valid sample */
    hc_ramp sp[HC_SP_COUNT];               /* x_d, z_d, f_d x, f_d z (used while RUNNING) */
    float target[HC_SP_COUNT];
    uint32_t target_steps[HC_SP_COUNT];
    hc_ctrl_counters count;
} hc_ctrl;

/* Defaults: the paper's arm, q in [-pi, pi], |qd| <= 20 rad/s, |f| <= 1000 N, |sin q2| >= 0.05,
 * 2 bridged misses, d_hold = 25 N m s/rad, ramps up to 60 s; period_s = design->ts_s; the
 * sensor frames' resolutions 0.01 N, 1e-3 rad/s and 1e-5 rad (hc_can_msgs.h), no declared
 * noise, plausibility margin 2. */
void hc_ctrl_config_default(hc_ctrl_config *cfg, const hc_design *design);

/* Validates cfg (arm, design, limits, |period_s - ts_s| <= 1e-4 period_s) and resets; DISABLED.
 * Returns 0 or -EINVAL. */
int hc_ctrl_init(hc_ctrl *c, const hc_ctrl_config *cfg);

/* One control step. Cannot fail; never allocates. */
void hc_ctrl_step(hc_ctrl *c, const hc_ctrl_input *in, hc_ctrl_output *out);

/* Mode command. 0 on success (a command to the current mode is a no-op returning 0), -EPERM when
 * not allowed in the current mode, -EAGAIN for ARM without a valid, fresh sample on the latest
 * step, -EINVAL for an unknown command or a RUN whose pending position target is unreachable.
 * Refusals count in count.rejected. */
int hc_ctrl_command(hc_ctrl *c, int cmd);

/* Setpoint of one axis: ramp it to value over ramp_s (quintic, hc_ramp.h) from its current value;
 * applied at once while RUNNING, else kept for the next RUN (which starts x_d at the measured
 * position and f_d at 0, then ramps every axis that has a target). -EINVAL (nothing changed)
 * when value or ramp_s is non-finite, ramp_s is not in [0, ramp_max_s], |f| > f_max, or the
 * position (value with the other position axis at its target, else at the measured position)
 * is outside the annulus reachable with |sin q2| >= sin_q2_min. With neither known (no target,
 * no sample yet) only |value| <= l1 + l2 is checked here and RUN checks the pair. */
int hc_ctrl_set_setpoint(hc_ctrl *c, int axis, float value, float ramp_s);

/* All four axes with one ramp time; checked together, applied only if all pass. */
int hc_ctrl_set_target(hc_ctrl *c, const float x_m[2], const float f_n[2], float ramp_s);

/* Present value of a setpoint axis: the ramp while RUNNING; otherwise its pending target, or the
 * measured position (f_d: 0) when it has none. */
float hc_ctrl_setpoint(const hc_ctrl *c, int axis);

/* A fault found by the platform (bus-off, overruns): latched like a guard violation. */
void hc_ctrl_report_fault(hc_ctrl *c, hc_fault_code code);

#endif
