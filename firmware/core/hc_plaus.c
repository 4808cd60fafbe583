/* hc_plaus.c: force plausibility (documented in hc_plaus.h). */
#include "hc_plaus.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>

#include "hc_fault.h"

#define HC_PLAUS_RAMP_FRACTION 0.104f  /* 1 - 2 (1 - e^-1) + e^-1 of a ramp in 1 / w_n */
#define HC_PLAUS_STUCK_QUANTA 4.0f
#define HC_PLAUS_LN_1E12 27.631021f

static int pos(float v)
{
    return isfinite(v) && v > 0.0f;
}

void hc_plaus_reset(hc_plaus *p)
{
    p->have = 0;
    p->age_steps = 0;
    p->same_run = 0;
    for (int i = 0; i < 2; ++i)
        p->f_prev[i] = p->v_prev[i] = p->fd_run_start[i] = 0.0f;
}

int hc_plaus_init(hc_plaus *p, const hc_plaus_config *cfg)
{
    if (p == NULL || cfg == NULL || !pos(cfg->k_max_n_per_m) || !pos(cfg->period_s) ||
        !pos(cfg->margin) || !pos(cfg->f_resolution_n) || !pos(cfg->qd_resolution_rad_s) ||
        !pos(cfg->wn_rad_s) || !isfinite(cfg->f_noise_n) || cfg->f_noise_n < 0.0f ||
        !isfinite(cfg->qd_noise_rad_s) || cfg->qd_noise_rad_s < 0.0f)
        return -EINVAL;
    p->cfg = *cfg;
    /* ceil(x) as -floor(-x) (the libm subset the core may use), x less its float rounding */
    const float x = 1.0f / (cfg->wn_rad_s * cfg->period_s);
    const float n = -floorf(-(x - 1e-5f * x));
    if (!(n >= 2.0f && n <= 60000.0f))
        return -EINVAL;
    p->stuck_steps = (uint16_t)n;
    p->fd_move_n = HC_PLAUS_STUCK_QUANTA * cfg->f_resolution_n / HC_PLAUS_RAMP_FRACTION;
    p->stuck_noisy_steps = 0;
    if (cfg->f_noise_n >= 0.5f * cfg->f_resolution_n) {
        float pe = cfg->f_resolution_n / (3.5449077f * cfg->f_noise_n);   /* 2 sqrt(pi) */
        if (pe > 0.5f)
            pe = 0.5f;
        const float nn = -floorf(-(HC_PLAUS_LN_1E12 / (-2.0f * logf(pe))));
        p->stuck_noisy_steps = (uint16_t)(nn < 2.0f ? 2.0f : nn);
    }
    p->rate_use_max = 0.0f;
    p->same_run_max = 0;
    hc_plaus_reset(p);
    return 0;
}

void hc_plaus_missed(hc_plaus *p)
{
    if (p->have && p->age_steps < 0xffffu)
        p->age_steps++;
}

static int rate_check(hc_plaus *p, const float f[2], const float v[2], const float j[2][2])
{
    const hc_plaus_config *c = &p->cfg;
    const float dq = c->qd_resolution_rad_s + 6.0f * c->qd_noise_rad_s;
    const float fixed = 2.0f * c->f_resolution_n + 9.0f * c->f_noise_n;
    int bad = 0;
    for (int i = 0; i < 2; ++i) {
        const float a = fabsf(v[i]), b = fabsf(p->v_prev[i]);
        const float speed = (a > b ? a : b) + (fabsf(j[i][0]) + fabsf(j[i][1])) * dq;
        const float bound =
            c->margin * c->k_max_n_per_m * (float)p->age_steps * c->period_s * speed + fixed;
        const float use = fabsf(f[i] - p->f_prev[i]) / bound;
        if (use > p->rate_use_max)
            p->rate_use_max = use;
        if (!(use <= 1.0f))
            bad = 1;
    }
    return bad;
}

int hc_plaus_step(hc_plaus *p, const float f_n[2], const float qd_rad_s[2], const float j[2][2],
                  const float fd_n[2])
{
    float v[2];
    for (int i = 0; i < 2; ++i)
        v[i] = j[i][0] * qd_rad_s[0] + j[i][1] * qd_rad_s[1];
    int code = HC_FAULT_NONE;
    if (p->have) {
        if (rate_check(p, f_n, v, j))
            code = HC_FAULT_F_RATE;
        const int same = f_n[0] == p->f_prev[0] && f_n[1] == p->f_prev[1];
        if (same) {
            if (p->same_run < 0xffffu)
                p->same_run++;
        } else {
            p->same_run = 1;
            p->fd_run_start[0] = fd_n[0];
            p->fd_run_start[1] = fd_n[1];
        }
        int moved = fabsf(fd_n[0] - p->fd_run_start[0]) > p->fd_move_n ||
                          fabsf(fd_n[1] - p->fd_run_start[1]) > p->fd_move_n;
        /* in free space the reading is legitimately 0 while the setpoint moves */
        const float floor = 2.0f * p->cfg.f_resolution_n;
        const int loaded = fabsf(f_n[0]) > floor || fabsf(f_n[1]) > floor;
        moved = moved && loaded;
        if (moved && p->same_run > p->same_run_max)
            p->same_run_max = p->same_run;
        if (code == HC_FAULT_NONE &&
            ((moved && p->same_run >= p->stuck_steps) ||
             (p->stuck_noisy_steps > 0 && p->same_run >= p->stuck_noisy_steps)))
            code = HC_FAULT_F_STUCK;
    } else {
        p->same_run = 1;
        p->fd_run_start[0] = fd_n[0];
        p->fd_run_start[1] = fd_n[1];
    }
    for (int i = 0; i < 2; ++i) {
        p->f_prev[i] = f_n[i];
        p->v_prev[i] = v[i];
    }
    p->have = 1;
    p->age_steps = 1;
    return code;
}
