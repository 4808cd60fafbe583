/* hc_comp.c: executor of the generated compensator (difference equations in hc_comp.h). */
#include "hc_comp.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>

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
    for (int i = 0; i < HC_AXES; ++i)
        if (!isfinite(d->tau_max_nm[i]) || !(d->tau_max_nm[i] > 0.0f))
            return -EINVAL;
    return 0;
}

/* Partition A into 1x1 and 2x2 diagonal blocks (a 2x2 block where a[i][i+1] or a[i+1][i] is
 * non-zero); HC_COMP_BLOCK_DIAG when every entry outside them is exactly zero. */
static void find_structure(hc_comp *c, const hc_design *d)
{
    const int nx = d->nx;
    int nb = 0;
    c->structure = HC_COMP_DENSE;
    c->nblocks = 0;
    for (int i = 0; i < nx; ++nb) {
        const int two = i + 1 < nx && (d->a[i * nx + i + 1] != 0.0f || d->a[(i + 1) * nx + i] != 0.0f);
        c->block_size[nb] = (uint8_t)(two ? 2 : 1);
        const int end = i + (two ? 2 : 1);
        for (int r = i; r < end; ++r)
            for (int j = 0; j < nx; ++j)
                if ((j < i || j >= end) && d->a[r * nx + j] != 0.0f)
                    return;
        i = end;
    }
    c->nblocks = (uint8_t)nb;
    c->structure = HC_COMP_BLOCK_DIAG;
}

int hc_comp_init(hc_comp *c, const hc_design *design)
{
    const int rc = hc_design_check(design);
    if (rc < 0)
        return rc;
    c->design = design;
    /* row 1 of C; a pure gain (nx = 0) may have C = NULL, where NULL + 0 would be undefined */
    c->c_row1 = design->nx > 0 ? design->c + design->nx : design->c;
    find_structure(c, design);
    hc_comp_reset(c);
    return 0;
}

void hc_comp_reset(hc_comp *c)
{
    for (int i = 0; i < HC_COMP_MAX_NX; ++i)
        c->x[i] = 0.0f;
    c->cx[0] = 0.0f;
    c->cx[1] = 0.0f;
}

void hc_comp_output(const hc_comp *c, const float e[HC_AXES], float y[HC_AXES])
{
    /* cx = C x was summed by the update that produced x, j ascending (the order of a row-by-row
     * C x); the D e terms are added after it, column by column */
    const float *dd = c->design->d;
    y[0] = (c->cx[0] + dd[0] * e[0]) + dd[1] * e[1];
    y[1] = (c->cx[1] + dd[2] * e[0]) + dd[3] * e[1];
}

/* x <- A x + B e for a block-diagonal A (nothing saturated: dy == 0 exactly, so the L terms,
 * L * 0, are left out), in place, block by block; then cx = C x for the next output. Each row's
 * sum is the dense loop's order with its exact zeros left out: (A_row x + b0 e0) + b1 e1. */
static void update_blocks(hc_comp *c, const float e[HC_AXES])
{
    const hc_design *d = c->design;
    const int nx = d->nx;
    const float e0 = e[0], e1 = e[1];
    const float *a = d->a, *b = d->b, *c0 = d->c, *c1 = c->c_row1;
    const uint8_t *bs = c->block_size, *const end = c->block_size + c->nblocks;
    float *x = c->x;
    float cx0 = 0.0f, cx1 = 0.0f;
    for (; bs != end; ++bs) {
        if (*bs == 2) {
            const float x0 = x[0], x1 = x[1];
            const float n0 = ((a[0] * x0 + a[1] * x1) + b[0] * e0) + b[1] * e1;
            const float n1 = ((a[nx] * x0 + a[nx + 1] * x1) + b[2] * e0) + b[3] * e1;
            x[0] = n0;
            x[1] = n1;
            cx0 += c0[0] * n0;
            cx1 += c1[0] * n0;
            cx0 += c0[1] * n1;
            cx1 += c1[1] * n1;
            a += 2 * nx + 2;
            b += 2 * HC_AXES;
            c0 += 2;
            c1 += 2;
            x += 2;
        } else {
            const float n0 = (a[0] * x[0] + b[0] * e0) + b[1] * e1;
            x[0] = n0;
            cx0 += c0[0] * n0;
            cx1 += c1[0] * n0;
            a += nx + 1;
            b += HC_AXES;
            c0 += 1;
            c1 += 1;
            x += 1;
        }
    }
    c->cx[0] = cx0;
    c->cx[1] = cx1;
}

/* The same with the back-calculation terms: per input j, b_j e_j + l_j dy_j added as one term,
 * the dense loop's order. */
static void update_blocks_dy(hc_comp *c, const float e[HC_AXES], const float dy[HC_AXES])
{
    const hc_design *d = c->design;
    const int nx = d->nx;
    const float e0 = e[0], e1 = e[1], dy0 = dy[0], dy1 = dy[1];
    const float *a = d->a, *b = d->b, *l = d->l, *c0 = d->c, *c1 = c->c_row1;
    float *x = c->x;
    float cx0 = 0.0f, cx1 = 0.0f;
    for (int k = 0; k < c->nblocks; ++k) {
        const int n = c->block_size[k];
        float nv[2];
        for (int r = 0; r < n; ++r) {
            float acc = a[r * nx] * x[0];
            if (n == 2)
                acc += a[r * nx + 1] * x[1];
            nv[r] = (acc + (b[2 * r] * e0 + l[2 * r] * dy0)) + (b[2 * r + 1] * e1 + l[2 * r + 1] * dy1);
        }
        for (int r = 0; r < n; ++r) {
            x[r] = nv[r];
            cx0 += c0[r] * nv[r];
            cx1 += c1[r] * nv[r];
        }
        a += n * nx + n;
        b += n * HC_AXES;
        l += n * HC_AXES;
        c0 += n;
        c1 += n;
        x += n;
    }
    c->cx[0] = cx0;
    c->cx[1] = cx1;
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
    if (c->structure == HC_COMP_BLOCK_DIAG) {
        if (dy[0] != 0.0f || dy[1] != 0.0f)
            update_blocks_dy(c, e, dy);
        else
            update_blocks(c, e);
        return;
    }
    for (int i = 0; i < nx; ++i) {
        float acc = 0.0f;
        for (int j = 0; j < nx; ++j)
            acc += d->a[i * nx + j] * c->x[j];
        for (int j = 0; j < HC_AXES; ++j)
            acc += d->b[i * HC_AXES + j] * e[j] + d->l[i * HC_AXES + j] * dy[j];
        xn[i] = acc;
    }
    float cx0 = 0.0f, cx1 = 0.0f;
    for (int i = 0; i < nx; ++i) {
        c->x[i] = xn[i];
        cx0 += d->c[i] * xn[i];
        cx1 += d->c[nx + i] * xn[i];
    }
    c->cx[0] = cx0;
    c->cx[1] = cx1;
}

int hc_comp_state_finite(const hc_comp *c)
{
    /* x - x is +0 for every finite x and NaN for inf and NaN, so the sum is 0 exactly when all
     * are finite: one subtraction and one addition per state instead of a compare and branch */
    float z = 0.0f;
    for (int i = 0; i < c->design->nx; ++i)
        z += c->x[i] - c->x[i];
    return z == 0.0f;
}
