/* hc_arm.c: the arm model of eq 1 (see hc_arm.h for the closed forms). */
#include "hc_arm.h"

#include <errno.h>
#include <math.h>

void hc_arm_params_default(hc_arm_params *p)
{
    for (int i = 0; i < 2; ++i) {
        p->l_m[i] = 2.0f;
        p->lc_m[i] = 1.0f;
        p->m_kg[i] = 1.0f;
        p->i_kgm2[i] = 1.0f / 12.0f;
    }
    p->g_m_s2 = 9.81f;
}

int hc_arm_params_check(const hc_arm_params *p)
{
    for (int i = 0; i < 2; ++i) {
        if (!isfinite(p->l_m[i]) || !isfinite(p->lc_m[i]) || !isfinite(p->m_kg[i]) ||
            !isfinite(p->i_kgm2[i]))
            return -EINVAL;
        if (p->l_m[i] <= 0.0f || p->m_kg[i] <= 0.0f || p->lc_m[i] < 0.0f ||
            p->lc_m[i] > p->l_m[i] || p->i_kgm2[i] < 0.0f)
            return -EINVAL;
    }
    if (!isfinite(p->g_m_s2) || p->g_m_s2 < 0.0f)
        return -EINVAL;
    return 0;
}

/* hc_sincosf, inlined into hc_arm_evaluate */
static inline void sincos_inline(float x, float *s, float *c)
{
    if (!(fabsf(x) <= 64.0f)) {          /* also NaN and inf: both NaN (see hc_arm.h) */
        *s = *c = (x - x) / (x - x);     /* 0/0 for finite x, inf - inf or NaN otherwise */
        return;
    }
    /* k = round(x 2/pi); |k| <= 41, so k * P1 and k * P2 are exact (P1 has 17 significant
     * bits, P2 15): r = x - k pi/2 with the error of P3's rounding, < 1e-16 rad */
    const float P1 = 1.57078552246f;     /* 0x3fc90f80 */
    const float P2 = 1.08042731881e-05f; /* 0x37354400 */
    const float P3 = 6.07709438e-11f;    /* pi/2 - P1 - P2 */
    const float t = x * 0.636619747f;
    const int k = (int)(t + (t >= 0.0f ? 0.5f : -0.5f));
    const float kf = (float)k;
    const float r = ((x - kf * P1) - kf * P2) - kf * P3;
    const float r2 = r * r;
    const float sr = r + r * r2 * (-1.66666672e-01f + r2 * (8.33333377e-03f +
                     r2 * (-1.98412701e-04f + r2 * 2.75573188e-06f)));
    const float cr = 1.0f + r2 * (-0.5f + r2 * (4.16666679e-02f + r2 * (-1.38888892e-03f +
                     r2 * (2.48015876e-05f + r2 * -2.755732e-07f))));
    switch ((unsigned)k & 3u) {
    case 0: *s = sr;  *c = cr;  break;
    case 1: *s = cr;  *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
    }
}

void hc_sincosf(float x, float *s, float *c)
{
    sincos_inline(x, s, c);
}

void hc_arm_fk(const hc_arm_params *p, const float q_rad[2], float x_m[2])
{
    float s1, c1, s12, c12;
    hc_sincosf(q_rad[0], &s1, &c1);
    hc_sincosf(q_rad[0] + q_rad[1], &s12, &c12);
    x_m[0] = p->l_m[0] * c1 + p->l_m[1] * c12;
    x_m[1] = p->l_m[0] * s1 + p->l_m[1] * s12;
}

void hc_arm_evaluate(const hc_arm_params *p, const float q_rad[2], const float qd_rad_s[2],
                     hc_arm_eval *out)
{
    const float l1 = p->l_m[0], l2 = p->l_m[1];
    const float lc1 = p->lc_m[0], lc2 = p->lc_m[1];
    const float m1 = p->m_kg[0], m2 = p->m_kg[1];
    const float i1 = p->i_kgm2[0], i2 = p->i_kgm2[1];
    const float g = p->g_m_s2;
    const float q1d = qd_rad_s[0], q2d = qd_rad_s[1];
    const float q12d = q1d + q2d;

    float s1, c1, s2, c2;
    sincos_inline(q_rad[0], &s1, &c1);
    sincos_inline(q_rad[1], &s2, &c2);
    /* sin/cos(q1+q2) by the addition theorems: one sin/cos pair fewer per step */
    const float s12 = s1 * c2 + c1 * s2;
    const float c12 = c1 * c2 - s1 * s2;

    out->x_m[0] = l1 * c1 + l2 * c12;
    out->x_m[1] = l1 * s1 + l2 * s12;

    out->j[0][0] = -l1 * s1 - l2 * s12;
    out->j[0][1] = -l2 * s12;
    out->j[1][0] = l1 * c1 + l2 * c12;
    out->j[1][1] = l2 * c12;
    out->det_j = out->j[0][0] * out->j[1][1] - out->j[0][1] * out->j[1][0];

    out->xd_m_s[0] = out->j[0][0] * q1d + out->j[0][1] * q2d;
    out->xd_m_s[1] = out->j[1][0] * q1d + out->j[1][1] * q2d;

    out->jdot_qd[0] = -l1 * c1 * q1d * q1d - l2 * c12 * q12d * q12d;
    out->jdot_qd[1] = -l1 * s1 * q1d * q1d - l2 * s12 * q12d * q12d;

    const float m22 = m2 * lc2 * lc2 + i2;
    const float m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
    const float m11 = m1 * lc1 * lc1 + i1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0f * l1 * lc2 * c2) + i2;
    out->m[0][0] = m11;
    out->m[0][1] = m12;
    out->m[1][0] = m12;
    out->m[1][1] = m22;

    const float h = m2 * l1 * lc2 * s2;
    out->g_nm[0] = (m1 * lc1 + m2 * l1) * g * c1 + m2 * lc2 * g * c12;
    out->g_nm[1] = m2 * lc2 * g * c12;
    out->v_nm[0] = -h * (2.0f * q1d * q2d + q2d * q2d) + out->g_nm[0];
    out->v_nm[1] = h * q1d * q1d + out->g_nm[1];
}

int hc_mat2_solve(float a00, float a01, float a10, float a11, const float b[2], float det_min,
                  float x[2])
{
    const float det = a00 * a11 - a01 * a10;
    if (!(fabsf(det) > det_min))
        return -EDOM;
    const float inv = 1.0f / det;
    const float x0 = (a11 * b[0] - a01 * b[1]) * inv;
    const float x1 = (a00 * b[1] - a10 * b[0]) * inv;
    x[0] = x0;
    x[1] = x1;
    return 0;
}
