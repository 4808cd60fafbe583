/* fw_test_plant.c: the rigid arm + spring wall model of fw_test_plant.h. */
#include "fw_test_plant.h"

#include <math.h>
#include <string.h>

#define G 9.81

void fw_plant_fk(const double q[2], double x[2])
{
    x[0] = 2 * cos(q[0]) + 2 * cos(q[0] + q[1]);
    x[1] = 2 * sin(q[0]) + 2 * sin(q[0] + q[1]);
}

void fw_plant_jac(const double q[2], double j[2][2])
{
    const double s1 = sin(q[0]), c1 = cos(q[0]), s12 = sin(q[0] + q[1]), c12 = cos(q[0] + q[1]);
    j[0][0] = -2 * s1 - 2 * s12;
    j[0][1] = -2 * s12;
    j[1][0] = 2 * c1 + 2 * c12;
    j[1][1] = 2 * c12;
}

static void pforce(const fw_plant *p, const double q[2], double f[2])
{
    double x[2];
    fw_plant_fk(q, x);
    f[0] = 0;
    f[1] = x[1] < p->z_wall ? p->e_wall * (x[1] - p->z_wall) : 0.0;
}

void fw_plant_force(const fw_plant *p, double f[2])
{
    pforce(p, p->q, f);
}

void fw_plant_gravity(const double q[2], double g[2])
{
    g[0] = 3 * G * cos(q[0]) + G * cos(q[0] + q[1]);
    g[1] = G * cos(q[0] + q[1]);
}

static void mass(const double q[2], double m[2][2])
{
    const double c2 = cos(q[1]);
    m[0][0] = 1 + 1.0 / 12 + (4 + 1 + 4 * c2) + 1.0 / 12;
    m[0][1] = m[1][0] = (1 + 2 * c2) + 1.0 / 12;
    m[1][1] = 1 + 1.0 / 12;
}

static void accel(const fw_plant *p, const double q[2], const double qd[2], const double tau[2],
                  double qdd[2])
{
    double m[2][2], g[2], f[2], j[2][2];
    mass(q, m);
    fw_plant_gravity(q, g);
    const double h = 2 * sin(q[1]);
    const double v1 = -h * (2 * qd[0] * qd[1] + qd[1] * qd[1]) + g[0];
    const double v2 = h * qd[0] * qd[0] + g[1];
    pforce(p, q, f);
    fw_plant_jac(q, j);
    const double r1 = tau[0] - v1 - (j[0][0] * f[0] + j[1][0] * f[1]);
    const double r2 = tau[1] - v2 - (j[0][1] * f[0] + j[1][1] * f[1]);
    const double det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    qdd[0] = (m[1][1] * r1 - m[0][1] * r2) / det;
    qdd[1] = (m[0][0] * r2 - m[1][0] * r1) / det;
}

static void rk4(fw_plant *p, const double tau[2], double dt)
{
    double k1v[2], k2v[2], k3v[2], k4v[2], k1q[2], k2q[2], k3q[2], k4q[2], q[2], v[2];
    memcpy(k1q, p->qd, sizeof k1q);
    accel(p, p->q, p->qd, tau, k1v);
    for (int i = 0; i < 2; ++i) { q[i] = p->q[i] + dt / 2 * k1q[i]; v[i] = p->qd[i] + dt / 2 * k1v[i]; }
    memcpy(k2q, v, sizeof k2q);
    accel(p, q, v, tau, k2v);
    for (int i = 0; i < 2; ++i) { q[i] = p->q[i] + dt / 2 * k2q[i]; v[i] = p->qd[i] + dt / 2 * k2v[i]; }
    memcpy(k3q, v, sizeof k3q);
    accel(p, q, v, tau, k3v);
    for (int i = 0; i < 2; ++i) { q[i] = p->q[i] + dt * k3q[i]; v[i] = p->qd[i] + dt * k3v[i]; }
    memcpy(k4q, v, sizeof k4q);
    accel(p, q, v, tau, k4v);
    for (int i = 0; i < 2; ++i) {
        p->q[i] += dt / 6 * (k1q[i] + 2 * k2q[i] + 2 * k3q[i] + k4q[i]);
        p->qd[i] += dt / 6 * (k1v[i] + 2 * k2v[i] + 2 * k3v[i] + k4v[i]);
    }
}

void fw_plant_advance(fw_plant *p, const double tau[2], double dt_s, int n)
{
    for (int s = 0; s < n; ++s)
        rk4(p, tau, dt_s / n);
}
