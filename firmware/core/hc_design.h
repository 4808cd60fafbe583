/* hc_design.h: the ABI between codegen's generated data (build/gen/<name>/compensator.{h,c})
 * and the firmware core. Generated files define one `const hc_design <name>_design` and check
 * HC_DESIGN_ABI with #error. Change this struct only together with the emitter, and bump the ABI.
 *
 * The compensator H of eq 4, discrete, fixed step ts_s, as a state-space realization (row-major
 * float32 matrices), with a back-calculation anti-windup input:
 *
 *   e_k   = f_s,k - f_d,k                      (N, axes x and z; f as in hc_can_msgs.h)
 *   y_k   = C x_k + D e_k                      (m/s^2: the term H*(f_s - f_d) of eq 4)
 *   x_k+1 = A x_k + B e_k + L (y_applied,k - y_k)
 *
 * y_applied,k is the compensator output the loop actually realized after torque clipping
 * (equal to y_k when nothing saturates, so L then has no effect). The outer law is
 *   u = J^-1 [xdd_d + Kv xd_e + Kp x_e - y - Jdot qdot]                       (eq 4)
 * and the torque acts delay_steps steps after the samples it was computed from.
 */
#ifndef HC_DESIGN_H
#define HC_DESIGN_H

#include <stdint.h>

#define HC_DESIGN_ABI 2
#ifndef HC_AXES
#define HC_AXES 2            /* task axes (the paper's x, z); also compensator inputs and outputs */
#endif
#if HC_AXES < 1 || HC_AXES > 6
#error "HC_AXES must be 1 to 6 (a manipulator's task space has at most 6 axes)"
#endif
#define HC_COMP_MAX_NX 16    /* largest compensator order the executor accepts */

typedef struct hc_design {
    uint32_t abi;            /* HC_DESIGN_ABI */
    const char *name;        /* design name from the spec */
    float ts_s;              /* step the compensator was discretized for */
    uint16_t delay_steps;    /* samples-to-torque delay the design assumed */
    uint16_t nx;             /* compensator order, <= HC_COMP_MAX_NX */
    const float *a;          /* nx x nx */
    const float *b;          /* nx x HC_AXES */
    const float *c;          /* HC_AXES x nx */
    const float *d;          /* HC_AXES x HC_AXES */
    const float *l;          /* nx x HC_AXES anti-windup gain (zeros: none) */
    float kp_per_s2[HC_AXES];/* eq 25: G(s) = s^2 + kv s + kp, per axis */
    float kv_per_s[HC_AXES];
    float tau_max_nm[HC_AXES]; /* joint torque limits the design assumed (one joint per axis) */
    float stiffness_max_n_per_m; /* stiffest surface the design holds (N/m, per Cartesian axis):
                                    the spec's stiffness_range_n_per_m[1], or its largest
                                    environment stiffness without a range; > 0. Bounds the
                                    physical force change per step (hc_ctrl.h, plausibility) */
} hc_design;

#endif
