/* hc_arm.h: the 2-DOF planar arm model of eq 1, M(q) qdd + v(q, qd) = tau + J^T f_ext.
 *
 * Frame: x horizontal, z vertical up, gravity g along -z. q1 is link 1's angle from the +x axis,
 * q2 link 2's angle relative to link 1 (both counter-clockwise positive, rad).
 *   x = l1 cos q1 + l2 cos(q1+q2),  z = l1 sin q1 + l2 sin(q1+q2)          (forward kinematics)
 *   J = d(x,z)/dq (rows x, z), xdd = J qdd + Jdot qd
 * Mass matrix and v = Coriolis/centrifugal + gravity, centres of mass at lc from each joint,
 * inertias i about the centres:
 *   M11 = m1 lc1^2 + i1 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2) + i2
 *   M12 = M21 = m2 (lc2^2 + l1 lc2 cos q2) + i2,   M22 = m2 lc2^2 + i2
 *   h = m2 l1 lc2 sin q2
 *   v1 = -h (2 q1d q2d + q2d^2) + (m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1+q2)
 *   v2 =  h q1d^2                                    + m2 lc2 g cos(q1+q2)
 * Pure functions over a caller-owned const parameter struct; float32; no state.
 */
#ifndef HC_ARM_H
#define HC_ARM_H

typedef struct hc_arm_params {
    float l_m[2];      /* link lengths */
    float lc_m[2];     /* joint-to-centre-of-mass distances */
    float m_kg[2];     /* link masses */
    float i_kgm2[2];   /* link inertias about their centres of mass */
    float g_m_s2;      /* gravity magnitude, acting along -z */
} hc_arm_params;

/* Everything the control law needs at one (q, qd), computed with one set of sin/cos: sin/cos of
 * q1 and q2 (hc_sincosf), those of q1 + q2 by the addition theorems, shared by x, J, Jdot qd,
 * M and v. */
typedef struct hc_arm_eval {
    float x_m[2];       /* end-effector position (x, z) */
    float xd_m_s[2];    /* end-effector velocity J qd */
    float j[2][2];      /* Jacobian, rows (x, z), columns (q1, q2) */
    float det_j;        /* det J = l1 l2 sin q2 */
    float jdot_qd[2];   /* Jdot qd, m/s^2 */
    float m[2][2];      /* mass matrix M(q), symmetric */
    float v_nm[2];      /* v(q, qd): Coriolis, centrifugal and gravity torques */
    float g_nm[2];      /* gravity part of v: v(q, 0) */
} hc_arm_eval;

/* The paper's arm (section 4): l = 2 m, m = 1 kg, lc = 1 m, i = 1/12 kg m^2, g = 9.81 m/s^2. */
void hc_arm_params_default(hc_arm_params *p);

/* 0 when every parameter is finite, lengths/masses > 0, 0 <= lc <= l, i >= 0, g >= 0; else -EINVAL. */
int hc_arm_params_check(const hc_arm_params *p);

void hc_arm_evaluate(const hc_arm_params *p, const float q_rad[2], const float qd_rad_s[2],
                     hc_arm_eval *out);

/* sin and cos of one angle, sharing one argument reduction: x = k pi/2 + r with |r| <= pi/4
 * (Cody-Waite, pi/2 in three float parts), then the Taylor polynomials of sin r (to r^9) and
 * cos r (to r^10), whose truncation error at |r| = pi/4 is below 2e-9 and 1.2e-10. Measured
 * error against double sin/cos (at most 1.5 ulp of 1): tests/firmware/test_arm.c. For |x| > 64
 * rad, inf and NaN both results are NaN: the reduction is exact only while k pi/2 fits the split,
 * no joint angle is that large (the guard rejects q outside q_min..q_max, +-pi by default,
 * before anything evaluates it), and a NaN makes the law's finiteness check latch a fault.
 * No libm call, so the image carries no sinf/cosf (3.7 KiB of newlib's large-argument
 * reduction). About a quarter of the instructions of libm sinf + cosf on the Cortex-M4F. */
void hc_sincosf(float x, float *s, float *c);

/* Forward kinematics only (for tests and setpoint checks). */
void hc_arm_fk(const hc_arm_params *p, const float q_rad[2], float x_m[2]);

/* Solve the 2x2 system [a00 a01; a10 a11] x = b. Returns 0, or -EDOM when |det| <= det_min
 * (x untouched). */
int hc_mat2_solve(float a00, float a01, float a10, float a11, const float b[2], float det_min,
                  float x[2]);

#endif
