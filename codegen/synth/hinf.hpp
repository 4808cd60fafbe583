// hinf.hpp: the standard H-infinity problem, solved by gamma iteration on the Glover-Doyle
// (1988) state-space formulas, which handle D11 != 0 directly (the same formulas SLICOT SB10AD /
// SB10PD / SB10QD / SB10RD implement; they are equivalent to the loop shifting of Safonov,
// Limebeer and Chiang, 1989).
//
//   P = [A  | B1  B2 ]    w: exogenous (m1)   u: control (m2 = ncon)
//       [C1 | D11 D12]    z: errors (p1)      y: measurement (p2 = nmeas)
//       [C2 | D21 D22]    controller u = K y; closed loop Fl(P, K) from w to z.
//
// Steps:
//  1. D22 is removed: the controller K0 for P with D22 = 0 gives K = K0 (I + D22 K0)^-1.
//  2. Scaling (SB10PD): D12 = U12 [0; S12] V12^T, D21 = U21 [0 S21] V21^T by SVD; u = V12 S12^-1 u~,
//     z~ = U12^T z, y~ = S21^-1 U21^T y, w~ = V21^T w give D12 = [0; I], D21 = [0 I]. The norm is
//     unchanged (z and w are rotated, not scaled); K = V12 S12^-1 K~ S21^-1 U21^T. This is where
//     the paper's D12 (singular values near 1e-6) is normalized.
//  3. Assumption checks, each diagnosed by name (HinfAssumptionError::what()):
//     D12 full column rank, D21 full row rank (rank decided at 1e-12 relative to the largest
//     singular value), no invariant zeros of P12 or P21 on the imaginary axis and (A, B2)
//     stabilizable, (C2, A) detectable (from the gamma -> infinity Hamiltonians).
//  4. gamma_lb = max(sigma[D1111 D1112], sigma[D1111; D1121]); feasibility at gamma: stabilizing
//     X, Y >= 0 of the two Hamiltonians with R = D1*^T D1* - diag(gamma^2 I, 0) and the dual, and
//     rho(X Y) < gamma^2. Bisection to gamma_rel_tol gives gamma_opt (the smallest feasible gamma
//     found).
//  5. The central controller is formed at gamma = (1 + backoff) gamma_opt, then verified
//     independently: closed loop Fl(P, K) from the realized K, its poles, its H-infinity norm by
//     hinf_norm (gamma_achieved).
#pragma once

#include <stdexcept>
#include <string>

#include "linalg.hpp"
#include "state_space.hpp"

namespace hc {

struct HinfAssumptionError : std::runtime_error {
    explicit HinfAssumptionError(const std::string& m) : std::runtime_error(m) {}
};

struct HinfOptions {
    double gamma_rel_tol = 1e-6;  // bisection stops when (hi - lo) <= tol * hi
    double backoff = 1e-3;        // report the central controller at (1 + backoff) gamma_opt
    double gamma_max = 1e8;       // give up above this gamma
    // Diagonal state scaling (ss_ops scale_states, powers of 2) of the returned K. The continuous model-matching
    // path needs it to keep H = Q (I - E G^-1 Q)^-1 accurate; the w-plane (sampled) design of
    // codegen/emit turns it off: measured, the scaled w-plane controller maps back to a z-plane
    // realization whose sampled loop is unstable (max |z| 1.11 instead of 0.99968).
    bool scale_controller = true;
    // > 0: gamma_opt of this P at this gamma_rel_tol, found before by hinf_gamma_opt (or
    // hinf_synthesize): the bisection is skipped. The bisection is deterministic, so the result
    // is bit for bit that of hinf_synthesize without it (a controller at another backoff of the
    // same problem costs one Riccati pair instead of the whole gamma iteration).
    double gamma_opt = 0.0;
};

struct HinfResult {
    double gamma_lower_bound = 0;  // max(D11 bound): no controller does better
    double gamma_opt = 0;          // smallest feasible gamma found by the bisection
    double gamma = 0;              // the gamma at which K was formed
    double gamma_achieved = 0;     // ||Fl(P, K)||_inf measured by hinf_norm on the realized loop
    bool closed_loop_stable = false;
    int iterations = 0;
    StateSpace K;                  // central controller, u = K y
    StateSpace closed_loop;        // Fl(P, K)
};

// Throws HinfAssumptionError when P violates an assumption, NumericsError for numerical failure,
// and never returns an unverified controller: if the verification fails it throws.
HinfResult hinf_synthesize(const StateSpace& P, int nmeas, int ncon, const HinfOptions& opts = HinfOptions());

// The gamma iteration of hinf_synthesize alone: gamma_opt (opts.gamma_rel_tol, gamma_max), and
// the number of Riccati solves in *iterations. Throws as hinf_synthesize does before forming K.
double hinf_gamma_opt(const StateSpace& P, int nmeas, int ncon, const HinfOptions& opts = HinfOptions(), int* iterations = nullptr);

// The central controller at a given gamma, or throws (HinfInfeasible) if gamma is not feasible.
struct HinfInfeasible : std::runtime_error {
    explicit HinfInfeasible(const std::string& m) : std::runtime_error(m) {}
};
StateSpace hinf_central(const StateSpace& P, int nmeas, int ncon, double gamma);

}  // namespace hc
