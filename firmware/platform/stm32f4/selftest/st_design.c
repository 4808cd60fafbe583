/* st_design.c: the self-test's designs.
 *
 * hc_st_pi_design is hand-written, NOT the synthesized compensator: a diagonal PI force
 * compensator H(z) = hp + hi ts / (z - 1) on both axes with the paper's G (eq 25: kp = 400,
 * kv = 40), chosen so the loop with the paper's stiff wall (E = 1e5 N/m, eq 24) is stable:
 * z_e'' + kv z_e' + (kp + hp E) z_e = ..., kp + hp E = 800 s^-2. Its step response has a closed
 * form, which the executor check uses. The control-step sequence uses it too until codegen's
 * lee_yae_example is linked (then hc_st_design() returns that one; see mcu.mk). */
#include "st_design.h"

static const float k_a[4] = {1.0f, 0.0f, 0.0f, 1.0f};
static const float k_b[4] = {0.001f, 0.0f, 0.0f, 0.001f};         /* ts */
static const float k_c[4] = {HC_ST_PI_HI, 0.0f, 0.0f, HC_ST_PI_HI};
static const float k_d[4] = {HC_ST_PI_HP, 0.0f, 0.0f, HC_ST_PI_HP};
static const float k_l[4] = {0.0f, 0.0f, 0.0f, 0.0f};             /* no anti-windup */

const hc_design hc_st_pi_design = {
    HC_DESIGN_ABI, "selftest_pi (hand-written)", 0.001f, 1u, 2u, k_a, k_b, k_c, k_d, k_l,
    {400.0f, 400.0f}, {40.0f, 40.0f}, {200.0f, 200.0f}, 1.0e6f,
};
