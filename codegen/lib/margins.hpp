// margins.hpp: classical gain and phase margins of a SISO loop from its frequency response,
// and the loop-at-a-time loop of one channel of a square MIMO loop.
//
// Convention: negative feedback around L, closed-loop characteristic 1 + L = 0.
//   gain crossover  w_gc: |L(j w_gc)| = 1;         phase margin PM = 180 deg + arg L(j w_gc),
//                                                   wrapped to (-180, 180]
//   phase crossover w_pc: arg L(j w_pc) = -180 deg (L real and negative);
//                                                   gain margin GM = -20 log10 |L(j w_pc)| dB
// With several crossovers the reported margin is the one of smallest magnitude (the nearest
// instability, as MATLAB's `margin`); every crossover is listed. No crossover: the margin is
// +inf and its frequency NaN.
// Method: L on a log-spaced grid of n points over [w_lo, w_hi]; every sign change of log|L|
// (gain) or of Im L with Re L < 0 at both ends (phase) brackets a crossover, refined by 60
// bisections in log w (relative frequency error ~1e-16 of the bracket). A crossover narrower
// than one grid step can be missed; n = 4000 over nine decades resolves 0.5 % steps.
// Frequencies are in rad/s (for a discrete loop, w with z = exp(j w ts), w_hi <= pi / ts).
// Throws std::invalid_argument for a bad grid (w_lo <= 0, w_hi <= w_lo, n < 2).
#pragma once

#include <complex>
#include <functional>
#include <vector>

#include <Eigen/Dense>

namespace hc {

struct Margins {
    double gain_margin_db;      // +inf if no phase crossover
    double phase_crossover_rad_s;  // frequency of gain_margin_db (NaN if none)
    double phase_margin_deg;    // +inf if no gain crossover
    double gain_crossover_rad_s;   // frequency of phase_margin_deg (NaN if none)
    std::vector<double> gain_crossovers_rad_s, phase_crossovers_rad_s;  // all, ascending
};

using LoopResponse = std::function<std::complex<double>(double w_rad_s)>;

Margins loop_margins(const LoopResponse& loop, double w_lo_rad_s, double w_hi_rad_s, int n = 4000);

// Loop-at-a-time: M (m x m) is the positive-feedback return ratio of a square loop, y = M y
// (for u = K e, e = G u: M = K G, characteristic det(I - M) = 0). Broken at channel i with the
// other channels closed, the SISO negative-feedback loop is
//   L_i = -(M_ii + M_i,r (I - M_r,r)^-1 M_r,i),   r = the other channels.
// Throws std::invalid_argument if M is not square or i is out of range.
std::complex<double> loop_at_a_time(const Eigen::MatrixXcd& m, int i);

}  // namespace hc
