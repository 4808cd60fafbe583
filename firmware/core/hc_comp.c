/* hc_comp.c: executor of the generated compensator (difference equations in hc_comp.h). */
#include "hc_comp.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>

static int all_finite(const float *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

int hc_design_check(const hc_design *d)
{
    if (d == NULL || d->abi != HC_DESIGN_ABI || d->nx > HC_COMP_MAX_NX || d->d == NULL)
        return -EINVAL;
    const int nx = d->nx;
    if (nx > 0 && (d->a == NULL || d->b == NULL || d->c == NULL || d->l == NULL))
        return -EINVAL;
    if (nx > 0 && (!all_finite(d->a, nx * nx) || !all_finite(d->b, nx * HC_AXES) ||
                   !all_finite(d->c, HC_AXES * nx) || !all_finite(d->l, nx * HC_AXES)))
        return -EINVAL;
    if (!all_finite(d->d, HC_AXES * HC_AXES))
        return -EINVAL;
    if (!isfinite(d->ts_s) || !(d->ts_s > 0.0f))
        return -EINVAL;
    for (int i = 0; i < HC_AXES; ++i) {
        if (!isfinite(d->kp_per_s2[i]) || d->kp_per_s2[i] < 0.0f || !isfinite(d->kv_per_s[i]) ||
            d->kv_per_s[i] < 0.0f)
            return -EINVAL;
    }
    for (int i = 0; i < 2; ++i)
        if (!isfinite(d->tau_max_nm[i]) || !(d->tau_max_nm[i] > 0.0f))
            return -EINVAL;
    return 0;
}

int hc_comp_init(hc_comp *c, const hc_design *design)
{
    const int rc = hc_design_check(design);
    if (rc < 0)
        return rc;
    c->design = design;
    hc_comp_reset(c);
    return 0;
}

void hc_comp_reset(hc_comp *c)
{
    for (int i = 0; i < HC_COMP_MAX_NX; ++i)
        c->x[i] = 0.0f;
}

void hc_comp_output(const hc_comp *c, const float e[HC_AXES], float y[HC_AXES])
{
    const hc_design *d = c->design;
    const int nx = d->nx;
    for (int i = 0; i < HC_AXES; ++i) {
        float acc = 0.0f;
        for (int j = 0; j < nx; ++j)
            acc += d->c[i * nx + j] * c->x[j];
        for (int j = 0; j < HC_AXES; ++j)
            acc += d->d[i * HC_AXES + j] * e[j];
        y[i] = acc;
    }
}

void hc_comp_update(hc_comp *c, const float e[HC_AXES], const float y[HC_AXES],
                    const float y_applied[HC_AXES])
{
    const hc_design *d = c->design;
    const int nx = d->nx;
    float dy[HC_AXES];
    float xn[HC_COMP_MAX_NX];
    for (int j = 0; j < HC_AXES; ++j)
        dy[j] = y_applied[j] - y[j];
    for (int i = 0; i < nx; ++i) {
        float acc = 0.0f;
        for (int j = 0; j < nx; ++j)
            acc += d->a[i * nx + j] * c->x[j];
        for (int j = 0; j < HC_AXES; ++j)
            acc += d->b[i * HC_AXES + j] * e[j] + d->l[i * HC_AXES + j] * dy[j];
        xn[i] = acc;
    }
    for (int i = 0; i < nx; ++i)
        c->x[i] = xn[i];
}

int hc_comp_state_finite(const hc_comp *c)
{
    return all_finite(c->x, c->design->nx);
}
