/* hc_plaus.h: plausibility of the force reading against the physics the design assumes.
 * Portable C99, no allocation; state in the caller's hc_plaus. Two checks, per fresh sample:
 *
 * 1. Rate (HC_FAULT_F_RATE). The environment is a spring per Cartesian axis (eq 6, diagonal E)
 *    no stiffer than k_max (hc_design.stiffness_max_n_per_m), so over n steps of Ts the force
 *    of axis i changes by at most k_max |v_i| n Ts, v = J qd the measured tool velocity. With
 *    the speed taken as the larger of this and the previous sample's, widened by the rate
 *    reading's resolution and noise through J, and a margin m (2: the speed between samples
 *    exceeds both samples' speeds by 1/cos(w Ts / 2) = 1.14 at the 1e6 N/m contact mode), the
 *    bound is
 *      |f_i,k - f_i,prev| <= m k_max n Ts (max(|v_i,k|, |v_i,prev|) + sum_j |J_ij| (dq + 6 s_qd))
 *                            + 2 df + 9 s_f
 *    with df, dq the force and rate resolutions and s_f, s_qd the declared noise sigmas (the
 *    difference of two readings: +-df quantization, 6 sigma of sqrt(2) s_f). The speed term is
 *    at most m k_max Ts x the speed limit (|qd| <= qd_max is checked before).
 * 2. Stuck (HC_FAULT_F_STUCK). The force reading (both axes, raw value) identical and not
 *    free space (some |f_i| > 2 df) for stuck_steps samples in a row while the force setpoint
 *    moved by more than fd_move_n since the first of them. stuck_steps = ceil(1 / (w_n Ts)),
 *    w_n = sqrt(kp_z) of the target dynamics (eq 25, critically damped: kv^2 = 4 kp): in one
 *    1/w_n they cover 10.4 % of a ramp's travel (26 % of a step), so a setpoint moved by
 *    fd_move_n = 4 df / 0.104 must move the reading by 4 resolution steps. With a declared noise (s_f >= df / 2) a reading identical
 *    for stuck_noisy_steps samples is stuck whatever the setpoint: two noisy readings are equal
 *    with probability p <= df / (2 sqrt(pi) s_f) per axis, and stuck_noisy_steps makes
 *    p^(2 N) < 1e-12. A noise-free sensor (s_f = 0) at rest legitimately repeats its reading.
 *
 * A sample that fails the rate check still becomes the reference of the next (so a step that
 * really happened is reported once, not forever).
 */
#ifndef HC_PLAUS_H
#define HC_PLAUS_H

#include <stdint.h>

typedef struct hc_plaus_config {
    float k_max_n_per_m;     /* stiffest surface per axis */
    float period_s;          /* Ts */
    float margin;            /* m on the physical bound */
    float f_resolution_n;    /* df: the force reading's resolution */
    float qd_resolution_rad_s; /* dq: the rate reading's resolution */
    float f_noise_n;         /* s_f: declared white-noise sigma of the force reading (0: none) */
    float qd_noise_rad_s;    /* s_qd */
    float wn_rad_s;          /* w_n of the target dynamics along the force axis, sqrt(kp_z) */
} hc_plaus_config;

typedef struct hc_plaus {
    hc_plaus_config cfg;
    uint16_t stuck_steps;       /* derived at init */
    uint16_t stuck_noisy_steps; /* derived at init; 0 for a noise-free sensor */
    float fd_move_n;            /* derived at init */
    uint8_t have;               /* a reference sample exists */
    uint16_t age_steps;         /* steps since the reference sample */
    uint16_t same_run;          /* samples in a row with the reading identical */
    float f_prev[2], v_prev[2], fd_run_start[2];
    float rate_use_max;         /* largest |f_k - f_prev| / bound seen (1: the bound), since init */
    uint16_t same_run_max;      /* longest loaded identical run while f_d moved > fd_move_n */
} hc_plaus;

/* Validates (all positive and finite except the noises, >= 0) and derives; 0 or -EINVAL. */
int hc_plaus_init(hc_plaus *p, const hc_plaus_config *cfg);
void hc_plaus_reset(hc_plaus *p);
/* A step without a fresh sample. */
void hc_plaus_missed(hc_plaus *p);
/* One fresh sample: force f_n, rates qd, Jacobian j (rows x, z), force setpoint fd_n.
 * Returns HC_FAULT_NONE, HC_FAULT_F_RATE or HC_FAULT_F_STUCK. */
int hc_plaus_step(hc_plaus *p, const float f_n[2], const float qd_rad_s[2], const float j[2][2],
                  const float fd_n[2]);

#endif
