// antiwindup.hpp: the back-calculation gain L of the emitted compensator.
//
// The executor (firmware/core/hc_design.h) runs
//   y_k = C x_k + D e_k,   x_k+1 = A x_k + B e_k + L (y_applied,k - y_k)
// where y_applied is the output the loop realized after torque clipping. Unsaturated,
// y_applied = y and L does nothing. Saturated, the state obeys the observer form
//   x_k+1 = (A - L C) x_k + (B - L D) e_k + L y_applied,k
// so it tracks the applied output instead of integrating the unmet demand (Astrom-Wittenmark
// observer-form anti-windup). L is the steady-state Kalman (dual LQR) gain of (A, C) with
// Q = I and R = r I, r = 1e-3 ||C||_F^2, which makes A - L C Schur stable whenever (C, A) is
// detectable; it is computed by the Riccati recursion and checked.
#pragma once

#include "codegen/lib/state_space.hpp"

namespace hc::emit {

// Throws if (C, A) is not detectable (the recursion does not converge to a stabilizing gain).
Eigen::MatrixXd antiwindup_gain(const StateSpace& h);

// Simulate the executor in double with the output clipped to |y_i| <= y_max (the applied output
// is the clipped one). Returns applied outputs (rows 0..1) and state norms (row 2).
Eigen::MatrixXd simulate_clipped(const StateSpace& h, const Eigen::MatrixXd& l, const Eigen::MatrixXd& e,
                                 double y_max);

}  // namespace hc::emit
