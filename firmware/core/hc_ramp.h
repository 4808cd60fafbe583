/* hc_ramp.h: smooth setpoint ramps, one per axis of x_d and f_d (eq 4 needs xdd_d and xd_e
 * consistent with x_d).
 *
 * Quintic (minimum-jerk) blend from p0 to p1 over T = n steps of ts:
 *   s(r) = 10 r^3 - 15 r^4 + 6 r^5,  r = (k - k0) / n clamped to [0, 1]
 *   p = p0 + (p1 - p0) s,  v = (p1 - p0) s' / T,  a = (p1 - p0) s'' / T^2
 * s' = 30 r^2 (1 - r)^2, s'' = 60 r (1 - r)(1 - 2 r): rate and acceleration are zero at both
 * ends, so finishing a ramp is continuous in p, v and a; starting one from rest too. n = 0 jumps
 * at once (v = a = 0). Time is counted in whole steps (uint32, wrap-safe), never accumulated in
 * float.
 */
#ifndef HC_RAMP_H
#define HC_RAMP_H

#include <stdint.h>

typedef struct hc_ramp {
    float p0;
    float p1;
    uint32_t k0;   /* step the ramp started */
    uint32_t n;    /* duration in steps */
} hc_ramp;

/* Hold p (no motion) from now on. */
void hc_ramp_hold(hc_ramp *r, float p);

/* Start a new ramp at step k from the ramp's own value at k (so a ramp started mid-way stays
 * continuous in p; v and a restart from zero) to p1 over n steps. */
void hc_ramp_start(hc_ramp *r, uint32_t k, float ts_s, float p1, uint32_t n);

/* Value, rate and second derivative at step k (v, a may be NULL). */
void hc_ramp_eval(const hc_ramp *r, uint32_t k, float ts_s, float *p, float *v, float *a);

/* 1 when k is at or past the ramp's end. */
int hc_ramp_done(const hc_ramp *r, uint32_t k);

#endif
