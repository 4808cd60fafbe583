// contact_plant.hpp: the sampled loop with the contact force acting on the arm between samples,
// for checking a compensator against surfaces of other stiffness than the design's.
//
// analysis_plant() (sampled_loop.hpp) assumes the computed torque of eq 3 cancels the contact
// force exactly, so that the arm is a unit-mass double integrator in x_e: the paper's model, used
// for synthesis. On the robot the cancellation term J^T f_s is computed from the sample of step k
// and acts, like the rest of the torque, from step k + d, held over each step, while the surface
// pushes back with f(t) = E_t (x(t) - x_o) continuously. With the computed torque
// tau = M u + v + J^T f_s,held and the arm M qdd + v = tau - J^T f(t) (f: force BY the tool ON
// the surface), the Cartesian acceleration is
//   xdd = a_held + Lambda^-1 (f_s,held - f(t)),     Lambda^-1 = J M^-1 J^T (eq 29's Lambda)
// so per step the residual Lambda^-1 E_t (x(t - (d + ZOH) Ts) - x(t)) is a stiff, delayed force.
// In x_e = x_d - x (x_d constant over the step, r = x_d - x_o):
//   d/dt [x_e; xd_e] = [0 I; -Lambda^-1 E_t 0] [x_e; xd_e] + [0; -I] a_held
//                      + [0; -Lambda^-1] f_held + [0; Lambda^-1 E_t] r
//   f_s,k = E_t (r_k - x_e,k)      (f_o = 0: the input fdo is f_d itself)
// discretized exactly (matrix exponential of the augmented system, inputs held over the step),
// with the delay line holding a_k and f_s,k for d steps (d = 0: both act at once).
// Inputs and outputs are those of analysis_plant() (in_r(m) ... out_e(m)), with the stiffness E_t in the
// force, error and torque rows, so closed_loop_analysis-style LFTs and evaluate() apply.
// At DC f_held = f and the plant equals analysis_plant() with stiffness E_t (tested); with
// E_t = 0 it equals analysis_plant() with E = 0 (tested).
#pragma once

#include <vector>

#include "codegen/sampled/sampled_loop.hpp"

namespace hc::sd {

// The contact plant of the loop s on a surface of stiffness e_true (m x m diagonal, N/m, per axis).
StateSpace contact_plant(const LoopSpec& s, const Eigen::MatrixXd& e_true);

// Closed loop of contact_plant(s, e_true) with H (inputs [r; fdo], outputs as analysis_plant).
StateSpace closed_loop_contact(const LoopSpec& s, const Eigen::MatrixXd& e_true, const StateSpace& h);

// One point of a stiffness sweep: the surface stiffness k of the force-controlled axes, the closed
// loop's largest |eigenvalue| (stable iff < 1), and S_ff(1) of step_axis() when stable (the DC
// force sensitivity on that surface, eq 9 with E_t; the paper's S_ff,22).
struct StiffnessPoint {
    double stiffness_n_per_m = 0.0;
    double max_abs_pole = 0.0;
    bool stable = false;
    double sff22_dc = 0.0;
};

// The surface of a sweep point: every force-controlled axis (force_axes(); none: the last axis)
// takes k; every other axis 0 (free) or, with others_at_spec, its spec stiffness. For the
// paper's axes x, z: diag(0 or E_x, k) (the HIL surface is frictionless in x: 0 is the physical
// value).
// The first axis a sweep does not set (the paper's x), or -1 when every axis is swept.
int first_unswept_axis(const LoopSpec& s);
Eigen::MatrixXd surface_stiffness(const LoopSpec& s, double k, bool others_at_spec);
std::vector<StiffnessPoint> stiffness_sweep(const LoopSpec& s, const StateSpace& h, bool others_at_spec,
                                            const std::vector<double>& ks);

// The stiffness-range check of a compensator: the contact loop on a log grid of n values of the
// force axes' stiffness over [lo, hi], once with the other axes free (x_free: E_x = 0, the
// frictionless HIL surface) and once with them at the spec's stiffness (x_spec: the paper's
// isotropic environment, eq 24). Stable iff every point is; worst_* name the point with the
// largest |eigenvalue| (worst_ex: the first other axis' stiffness at that point).
struct StiffnessCheck {
    bool stable = false;
    double worst_max_abs_pole = 0.0, worst_stiffness = 0.0, worst_ex = 0.0;
    int points_checked = 0;  // every point (2 n), or fewer for stiffness_screen
    std::vector<StiffnessPoint> x_free, x_spec;
};
StiffnessCheck stiffness_check(const LoopSpec& s, const StateSpace& h, double lo, double hi, int n);
// A point of that check named by the loop's task axes, for messages: the swept axes at k, then
// the first unswept axis at other ("E_z = 1e+06 N/m, E_x = 0 N/m" for the paper's axes; three
// swept axes: "E_x = E_y = E_z = 1e+06 N/m"), numbers as %.6g.
std::string stiffness_point_text(const LoopSpec& s, double k, double other);

// The contact plants of that check (a matrix exponential each), built once for every
// compensator checked on the same loop and range; stiffness_check(grid, h) is
// stiffness_check(s, h, lo, hi, n) bit for bit.
struct StiffnessGrid {
    LoopSpec loop;
    std::vector<double> ks;                 // log_grid(lo, hi, n): the force axes' stiffness
    double ex_spec = 0.0;                   // the first unswept axis' spec stiffness (the paper's x), 0 if none
    std::vector<StateSpace> x_free, x_spec; // contact_plant at surface_stiffness(loop, k, false / true)
};
StiffnessGrid stiffness_grid(const LoopSpec& s, double lo, double hi, int n);
StiffnessCheck stiffness_check(const StiffnessGrid& g, const StateSpace& h);
// The same check, stopped at the first unstable point, for ranking candidates: it visits the
// grid from the stiffest surface down (x_spec, then x_free, at each k), where the contact mode
// that limits a range sits. When every point is stable it is stiffness_check(g, h) bit for bit;
// otherwise worst_* name that first unstable point (not the worst one), points_checked counts
// the points visited and x_free, x_spec are empty.
StiffnessCheck stiffness_screen(const StiffnessGrid& g, const StateSpace& h);

// A 2nd-order Butterworth low-pass at fc_hz on the force error of each force-controlled axis
// (the other axes pass unchanged), Tustin prewarped at fc: for the paper F(z) = diag(1, LP(z)),
// an m x m system with 2 states per filtered axis at step ts.
StateSpace force_lowpass(const LoopSpec& s, double fc_hz, double ts);
// The compensator fed through that filter: H_f = H(z) F(z) (e filtered, then H).
StateSpace with_force_lowpass(const LoopSpec& s, const StateSpace& h, double fc_hz);

// n log-spaced stiffness values over [lo, hi] (n >= 2, 0 < lo <= hi), ends included.
std::vector<double> log_grid(double lo, double hi, int n);

}  // namespace hc::sd
