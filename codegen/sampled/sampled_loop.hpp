// sampled_loop.hpp: the loop that really runs on the firmware, as a discrete system.
//
// Per Cartesian task axis i (m = 1..6 axes, LoopSpec::axes(); the paper's x, z) the computed torque of eq 3 makes the arm a unit-mass double
// integrator in x_e (perfect feedforward of xdd_d assumed), driven through a zero-order hold by
// the feedback part of the outer law eq 4, computed from the samples of step k and applied from
// step k + delay_steps:
//   a_k        = Kp x_e,k + Kv xd_e,k - y_k              (eq 4 without xdd_d; y = H*(f_s - f_d))
//   x_e,k+1    = x_e,k + ts xd_e,k - ts^2/2 a_{k-d},     xd_e,k+1 = xd_e,k - ts a_{k-d}
//   f_s,k      = E (r_k - x_e,k) + f_o,  r = x_d - x_o   (eq 5, stiffness-only E)
//   e_k        = f_s,k - f_d,k = E (r_k - x_e,k) - (f_d - f_o)_k       (compensator input)
//   f_e        = f_d - f_s = -e                                        (eqs 7-8)
//   tau_k      = J^T (Lambda a_k + f_s,k)     torque computed at k (linearized eq 3, contract sign)
// The analysis plant has inputs [r(m); fdo(m); y(m)] (fdo = f_d - f_o) and outputs
// [x_e(m); f_e(m); tau(m); a(m); e(m)] (the arm is non-redundant: m joints). The generalized plant of the sampled design weights it as
// eq 21 does: d -> r = W2x d (and fdo = W2f d_f when W2f != 0), z = [W1x x_e; W1f f_e; W3 tau]
// with the Tustin-discretized W1x, W1f (zero rows and columns dropped), measurement e, control y.
// Derivation and the choices made here: codegen/sampled/README.md.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "codegen/lib/state_space.hpp"

namespace hc::sd {

struct Tf {  // SISO continuous transfer function, descending powers of s; num = {0} is zero
    std::vector<double> num{0.0}, den{1.0};
    bool is_zero() const;
};

// A weight W1 as an m x m matrix of Tf: entry (i, j) maps error j to weighted output i.
struct TfMatrix {
    int n = 0;
    std::vector<Tf> entries;  // n * n, row-major
    static TfMatrix diagonal(const std::vector<Tf>& d);
    const Tf& operator()(int i, int j) const { return entries.at(static_cast<size_t>(i * n + j)); }
    bool is_diagonal() const;  // every off-diagonal entry zero
    bool row_is_zero(int i) const;
    bool col_is_zero(int j) const;
};

// Made by sd::loop_of from a spec (codegen/sampled/loop_from_spec.hpp) or by paper_loop; the
// zeros below are no values of any spec (the spec's defaults are in codegen/synth/spec.hpp).
// Every vector has m = axes() entries, every matrix is m x m.
struct LoopSpec {
    double ts_s = 0.0;
    int delay_steps = 0;
    std::vector<std::string> axis_names;                          // the spec's task_axes ("x", "z")
    std::vector<double> kp, kv;                                    // eq 25
    Eigen::MatrixXd stiffness;                                     // eq 24 K_E (diagonal)
    Eigen::MatrixXd jacobian, lambda;                              // eq 29
    TfMatrix w1x, w1f;                                             // eq 26 (diagonal or full)
    Eigen::MatrixXd w2x;                                           // eq 27 (E^-1)
    Eigen::MatrixXd w2f;                                           // eq 27
    double rho = 0.0;                                              // eq 28
    double prewarp_rad_s = 0.0;  // Tustin prewarp of the weights (0: none)
    int axes() const { return static_cast<int>(stiffness.rows()); }
};

// The force-controlled axes: those with a nonzero row or column of the force weight W1f (eq 26;
// the paper's z, W1f,22).
std::vector<int> force_axes(const LoopSpec& s);
// The axis the force step of evaluate() and the stiffness sweep's S_ff report act on: the last
// force-controlled axis (the paper's z), or the last axis when no axis is force-controlled.
int step_axis(const LoopSpec& s);

// The paper's example (eqs 24-29) at the given step and delay.
LoopSpec paper_loop(double ts_s = 0.001, int delay_steps = 1);

// Output rows and input columns of the analysis plant for m axes (the first of each block of m).
constexpr int out_xe(int) { return 0; }
constexpr int out_fe(int m) { return m; }
constexpr int out_tau(int m) { return 2 * m; }
constexpr int out_a(int m) { return 3 * m; }
constexpr int out_e(int m) { return 4 * m; }
constexpr int num_analysis_out(int m) { return 5 * m; }
constexpr int in_r(int) { return 0; }
constexpr int in_fdo(int m) { return m; }
constexpr int in_y(int m) { return 2 * m; }
constexpr int num_analysis_in(int m) { return 3 * m; }

StateSpace analysis_plant(const LoopSpec& s);

// Generalized plant for synthesis and for the weighted norm: inputs [d; y], outputs [z; e],
// nmeas = ncon = m.
StateSpace generalized_plant(const LoopSpec& s);
// The same weighting around any plant with the analysis plant's inputs and outputs (e.g.
// contact_plant() of codegen/sampled/contact_plant.hpp), discrete at s.ts_s.
StateSpace generalized_plant_of(const LoopSpec& s, const StateSpace& analysis);

// Figures of one compensator H (discrete, same ts) in the sampled loop.
struct LoopFigures {
    bool stable = false;
    double max_abs_pole = 0.0;
    double gamma = 0.0;          // weighted H-infinity norm on the unit circle (inf if unstable)
    Eigen::MatrixXd sff, sfx, sxx, sxf;  // m x m sensitivities at z = 1 (eq 8/9), zeros if unstable
    // force step: f_d on step_axis() steps by step_force_n at k = 0 (f_o = 0, r = 0)
    double step_force_n = -10.0;
    double step_peak_torque_nm = 0.0;  // max over joints and time of |tau|
    double step_settling_s = 0.0;      // last time f_s on the step axis is outside 2% of the step from its end value
    double nyquist_chatter = 0.0;      // amplitude of the (-1)^k component of a (Hann window 20 ms), m/s^2
    double nyquist_chatter_torque_nm = 0.0;  // same on the torque
    // rows: t, f_s per axis (m), tau per joint (m), a per axis (m); for the paper's 2 axes
    // t, f_s,x, f_s,z, tau1, tau2, a_x, a_z
    Eigen::MatrixXd step_log;
    int step_axis = 0;                 // the axis of the force step (step_axis(LoopSpec))
    // S_ff(1) of the step axis (the paper's S_ff,22) and S_xx(1) of the first axis (S_xx,11);
    // NaN unless stable
    double sff_step_dc() const { return stable ? sff(step_axis, step_axis) : std::numeric_limits<double>::quiet_NaN(); }
    double sxx_first_dc() const { return stable ? sxx(0, 0) : std::numeric_limits<double>::quiet_NaN(); }
    static int log_fs(int axis) { return 1 + axis; }
    static int log_tau(int m, int joint) { return 1 + m + joint; }
    static int log_a(int m, int axis) { return 1 + 2 * m + axis; }
};

// Closed loop of the analysis plant with H. Throws if H's sizes or ts do not match.
StateSpace closed_loop_analysis(const LoopSpec& s, const StateSpace& h);
StateSpace closed_loop_weighted(const LoopSpec& s, const StateSpace& h);
LoopFigures evaluate(const LoopSpec& s, const StateSpace& h, double step_duration_s = 3.0);

// Largest amplitude of the Nyquist component (-1)^k of sig over Hann windows of m samples:
// A (-1)^k reads A, a constant reads 0, a step of size D reads about D / m at most.
double nyquist_amplitude(const Eigen::VectorXd& sig, int m);

}  // namespace hc::sd

namespace hc::sd {
// The same loop in continuous time without hold or delay (eq 2 with E stiffness-only): states
// x_e, xd_e per axis, a = Kp x_e + Kv xd_e - y, xdd_e = -a, continuous weights. Inputs [d; y],
// outputs [z; e]. A continuous H for the paper's path when synthesis hands none over, and a
// check of the sampled plant (they agree as ts -> 0 with no delay).
StateSpace continuous_generalized_plant(const LoopSpec& s);
}  // namespace hc::sd
