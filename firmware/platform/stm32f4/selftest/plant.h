/* plant.h: the self-test's small plant: the rigid 2-link arm of eq 1 (the core's own model,
 * hc_arm_evaluate) against a frictionless horizontal spring wall at z = z_surface_m, eq 5 with
 * E = e_n_m and no damping (the paper's example environment, eq 24). Semi-implicit Euler in
 * substeps; no ODE library. Used on the host to record the sensor sequence the self-test replays.
 *   f = (0, E (z - z_s)) when z < z_s, else 0      (force BY the end effector ON the wall)
 *   M qdd = tau - v(q, qd) - J^T f                  (the wall pushes back with -f)
 */
#ifndef HC_ST_PLANT_H
#define HC_ST_PLANT_H

#include "hc_arm.h"

typedef struct hc_st_plant {
    hc_arm_params arm;
    float q_rad[2];
    float qd_rad_s[2];
    float z_surface_m;
    float e_n_m;
} hc_st_plant;

/* At rest at q0_rad, the paper's arm (hc_arm_params_default), a wall at z_surface_m of
 * stiffness e_n_m. */
void hc_st_plant_init(hc_st_plant *p, const float q0_rad[2], float z_surface_m, float e_n_m);
/* Contact force at the current state. */
void hc_st_plant_force(const hc_st_plant *p, float f_n[2]);
/* Advances dt_s with constant tau in `substeps` steps. */
void hc_st_plant_advance(hc_st_plant *p, const float tau_nm[2], float dt_s, unsigned substeps);

#endif
