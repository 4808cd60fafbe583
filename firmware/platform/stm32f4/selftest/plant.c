/* plant.c: see plant.h. */
#include "plant.h"

void hc_st_plant_force(const hc_st_plant *p, float f_n[2])
{
    float x[2];
    hc_arm_fk(&p->arm, p->q_rad, x);
    f_n[0] = 0.0f;
    f_n[1] = x[1] < p->z_surface_m ? p->e_n_m * (x[1] - p->z_surface_m) : 0.0f;
}

void hc_st_plant_advance(hc_st_plant *p, const float tau_nm[2], float dt_s, unsigned substeps)
{
    const float h = dt_s / (float)substeps;
    for (unsigned s = 0; s < substeps; ++s) {
        hc_arm_eval ev;
        hc_arm_evaluate(&p->arm, p->q_rad, p->qd_rad_s, &ev);
        float f[2];
        hc_st_plant_force(p, f);
        float rhs[2], qdd[2];
        for (int i = 0; i < 2; ++i) {
            rhs[i] = tau_nm[i] - ev.v_nm[i] - (ev.j[0][i] * f[0] + ev.j[1][i] * f[1]);
        }
        if (hc_mat2_solve(ev.m[0][0], ev.m[0][1], ev.m[1][0], ev.m[1][1], rhs, 0.0f, qdd) < 0) {
            qdd[0] = qdd[1] = 0.0f;   /* M is positive definite; cannot happen for valid params */
        }
        for (int i = 0; i < 2; ++i) {
            p->qd_rad_s[i] += h * qdd[i];
            p->q_rad[i] += h * p->qd_rad_s[i];
        }
    }
}

void hc_st_plant_init(hc_st_plant *p, const float q0_rad[2], float z_surface_m, float e_n_m)
{
    hc_arm_params_default(&p->arm);
    p->q_rad[0] = q0_rad[0];
    p->q_rad[1] = q0_rad[1];
    p->qd_rad_s[0] = p->qd_rad_s[1] = 0.0f;
    p->z_surface_m = z_surface_m;
    p->e_n_m = e_n_m;
}
