/* fw_test_plant.h: a small C model of the paper's rigid arm (eq 1 in double, RK4) against a
 * frictionless horizontal spring wall, for the closed-loop tests (test_closed_loop, and the
 * fw-linux end-to-end test). Written from the closed forms, independent of the core's float
 * model. Force f is the force BY the end effector ON the wall (f_z = E (z - z_wall) < 0 when
 * pressing); the arm feels -f: M qdd + v = tau - J^T f. */
#ifndef FW_TEST_PLANT_H
#define FW_TEST_PLANT_H

typedef struct fw_plant {
    double q[2], qd[2];
    double e_wall;    /* N/m */
    double z_wall;    /* m */
} fw_plant;

void fw_plant_fk(const double q[2], double x[2]);
void fw_plant_jac(const double q[2], double j[2][2]);
void fw_plant_force(const fw_plant *p, double f[2]);
/* gravity torque g(q) */
void fw_plant_gravity(const double q[2], double g[2]);
/* advance by dt_s with torque tau held, in n RK4 substeps */
void fw_plant_advance(fw_plant *p, const double tau[2], double dt_s, int n);

#endif
