// sampled_loop.hpp: the loop that really runs on the firmware, as a discrete system.
//
// Per Cartesian axis i (x, z) the computed torque of eq 3 makes the arm a unit-mass double
// integrator in x_e (perfect feedforward of xdd_d assumed), driven through a zero-order hold by
// the feedback part of the outer law eq 4, computed from the samples of step k and applied from
// step k + delay_steps:
//   a_k        = Kp x_e,k + Kv xd_e,k - y_k              (eq 4 without xdd_d; y = H*(f_s - f_d))
//   x_e,k+1    = x_e,k + ts xd_e,k - ts^2/2 a_{k-d},     xd_e,k+1 = xd_e,k - ts a_{k-d}
//   f_s,k      = E (r_k - x_e,k) + f_o,  r = x_d - x_o   (eq 5, stiffness-only E)
//   e_k        = f_s,k - f_d,k = E (r_k - x_e,k) - (f_d - f_o)_k       (compensator input)
//   f_e        = f_d - f_s = -e                                        (eqs 7-8)
//   tau_k      = J^T (Lambda a_k + f_s,k)     torque computed at k (linearized eq 3, contract sign)
// The analysis plant has inputs [r(2); fdo(2); y(2)] (fdo = f_d - f_o) and outputs
// [x_e(2); f_e(2); tau(2); a(2); e(2)]. The generalized plant of the sampled design weights it as
// eq 21 does: d -> r = W2x d (and fdo = W2f d_f when W2f != 0), z = [W1x x_e; W1f f_e; W3 tau]
// with the Tustin-discretized W1x, W1f (zero diagonal entries dropped), measurement e, control y.
// Derivation and the choices made here: codegen/sampled/README.md.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "codegen/lib/state_space.hpp"

namespace hc::sd {

struct Tf {  // SISO continuous transfer function, descending powers of s; num = {0} is zero
    std::vector<double> num{0.0}, den{1.0};
    bool is_zero() const;
};

// Made by sd::loop_of from a spec (codegen/sampled/loop_from_spec.hpp) or by paper_loop; the
// zeros below are no values of any spec (the spec's defaults are in codegen/synth/spec.hpp).
struct LoopSpec {
    double ts_s = 0.0;
    int delay_steps = 0;
    std::array<double, 2> kp{}, kv{};                               // eq 25
    Eigen::Matrix2d stiffness = Eigen::Matrix2d::Zero();           // eq 24 K_E (diagonal)
    Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero(), lambda = Eigen::Matrix2d::Zero();  // eq 29
    std::array<Tf, 2> w1x, w1f;                                    // eq 26, diagonal entries
    Eigen::Matrix2d w2x = Eigen::Matrix2d::Zero();                 // eq 27 (E^-1)
    Eigen::Matrix2d w2f = Eigen::Matrix2d::Zero();                 // eq 27
    double rho = 0.0;                                              // eq 28
    double prewarp_rad_s = 0.0;  // Tustin prewarp of the weights (0: none)
};

// The paper's example (eqs 24-29) at the given step and delay.
LoopSpec paper_loop(double ts_s = 0.001, int delay_steps = 1);

// Output rows and input columns of the analysis plant.
enum : int { kOutXe = 0, kOutFe = 2, kOutTau = 4, kOutA = 6, kOutE = 8, kNumAnalysisOut = 10 };
enum : int { kInR = 0, kInFdo = 2, kInY = 4, kNumAnalysisIn = 6 };

StateSpace analysis_plant(const LoopSpec& s);

// Generalized plant for synthesis and for the weighted norm: inputs [d; y], outputs [z; e],
// nmeas = ncon = 2.
StateSpace generalized_plant(const LoopSpec& s);
// The same weighting around any plant with the analysis plant's inputs and outputs (e.g.
// contact_plant() of codegen/sampled/contact_plant.hpp), discrete at s.ts_s.
StateSpace generalized_plant_of(const LoopSpec& s, const StateSpace& analysis);

// Figures of one compensator H (discrete, same ts) in the sampled loop.
struct LoopFigures {
    bool stable = false;
    double max_abs_pole = 0.0;
    double gamma = 0.0;          // weighted H-infinity norm on the unit circle (inf if unstable)
    Eigen::Matrix2d sff, sfx, sxx, sxf;  // sensitivities at z = 1 (eq 8/9), zeros if unstable
    // force step: f_d,z steps by step_force_n at k = 0 (f_o = 0, r = 0)
    double step_force_n = -10.0;
    double step_peak_torque_nm = 0.0;  // max over joints and time of |tau|
    double step_settling_s = 0.0;      // last time f_s,z is outside 2% of the step from its end value
    double nyquist_chatter = 0.0;      // amplitude of the (-1)^k component of a (Hann window 20 ms), m/s^2
    double nyquist_chatter_torque_nm = 0.0;  // same on the torque
    Eigen::MatrixXd step_log;          // rows: t, f_s,x, f_s,z, tau1, tau2, a_x, a_z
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
