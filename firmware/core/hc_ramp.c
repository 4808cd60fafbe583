/* hc_ramp.c: quintic setpoint ramps (formulas in hc_ramp.h). */
#include "hc_ramp.h"

#include <stddef.h>

void hc_ramp_hold(hc_ramp *r, const float p[2])
{
    for (int i = 0; i < 2; ++i) {
        r->p0[i] = p[i];
        r->p1[i] = p[i];
    }
    r->k0 = 0;
    r->n = 0;
}

void hc_ramp_start(hc_ramp *r, uint32_t k, float ts_s, const float p1[2], uint32_t n)
{
    float now[2];
    hc_ramp_eval(r, k, ts_s, now, NULL, NULL);
    for (int i = 0; i < 2; ++i) {
        r->p0[i] = now[i];
        r->p1[i] = p1[i];
    }
    r->k0 = k;
    r->n = n;
}

int hc_ramp_done(const hc_ramp *r, uint32_t k)
{
    return (uint32_t)(k - r->k0) >= r->n;
}

void hc_ramp_eval(const hc_ramp *r, uint32_t k, float ts_s, float p[2], float v[2], float a[2])
{
    float s = 1.0f, sd = 0.0f, sdd = 0.0f, t_s = 0.0f;
    if (!hc_ramp_done(r, k)) {
        const float rr = (float)(uint32_t)(k - r->k0) / (float)r->n;
        const float om = 1.0f - rr;
        t_s = (float)r->n * ts_s;
        s = rr * rr * rr * (10.0f - 15.0f * rr + 6.0f * rr * rr);
        sd = 30.0f * rr * rr * om * om / t_s;
        sdd = 60.0f * rr * om * (1.0f - 2.0f * rr) / (t_s * t_s);
    }
    for (int i = 0; i < 2; ++i) {
        const float dp = r->p1[i] - r->p0[i];
        p[i] = r->p0[i] + dp * s;
        if (v != NULL)
            v[i] = dp * sd;
        if (a != NULL)
            a[i] = dp * sdd;
    }
}
