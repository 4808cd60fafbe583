/* hc_ramp.c: quintic setpoint ramps (formulas in hc_ramp.h). */
#include "hc_ramp.h"

#include <stddef.h>

void hc_ramp_hold(hc_ramp *r, float p)
{
    r->p0 = p;
    r->p1 = p;
    r->k0 = 0;
    r->n = 0;
}

void hc_ramp_start(hc_ramp *r, uint32_t k, float ts_s, float p1, uint32_t n)
{
    float now;
    hc_ramp_eval(r, k, ts_s, &now, NULL, NULL);
    r->p0 = now;
    r->p1 = p1;
    r->k0 = k;
    r->n = n;
}

int hc_ramp_done(const hc_ramp *r, uint32_t k)
{
    return (uint32_t)(k - r->k0) >= r->n;
}

void hc_ramp_eval(const hc_ramp *r, uint32_t k, float ts_s, float *p, float *v, float *a)
{
    float s = 1.0f, sd = 0.0f, sdd = 0.0f;
    if (!hc_ramp_done(r, k)) {
        const float rr = (float)(uint32_t)(k - r->k0) / (float)r->n;
        s = rr * rr * rr * (10.0f - 15.0f * rr + 6.0f * rr * rr);
        if (v != NULL || a != NULL) {   /* the force ramps ask for p alone */
            const float om = 1.0f - rr;
            const float t_s = (float)r->n * ts_s;
            sd = 30.0f * rr * rr * om * om / t_s;
            sdd = 60.0f * rr * om * (1.0f - 2.0f * rr) / (t_s * t_s);
        }
    }
    const float dp = r->p1 - r->p0;
    *p = r->p0 + dp * s;
    if (v != NULL)
        *v = dp * sd;
    if (a != NULL)
        *a = dp * sdd;
}
