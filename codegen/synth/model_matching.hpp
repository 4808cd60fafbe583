// model_matching.hpp: the paper's force-compensator design as a standard H-infinity problem.
//
// With W2x = E^-1 and W2f = 0, T3 = [E 0; 0 I] W2 = [I 0; 0 0] (eq 19), so Q2n T3 = [Q 0; 0 0] and
// eq 21 becomes  min_Q || T1 - T2(:, 1) Q [I 0] ||_inf  over stable Q (derivation: codegen/README.md).
// The generalized plant (inputs [d_x; d_f; u], outputs [z_x; z_f; z_tau; y], each n wide):
//
//   z_x   = W1x G^-1 u                                          (eq 23 row 1, T1 row 1 = 0)
//   z_f   = W1f (d_x - E G^-1 u)                                (eq 22/23 row 2, E W2x = I)
//   z_tau = rho J^T (d_x + d_f) - rho J^T (Lambda (2I - s^2 G^-1) + E G^-1) u   (eq 22/23 row 3)
//   y     = d_x                                                 (T3 d)
//   u     = Q y                                                 (the controller is Q itself)
//
// so that z = (T1 - T2 Q2n T3) d. E G^-1 and s^2 G^-1 are built directly, proper, from the same
// states as G^-1: per axis x = [g; g'] with g = G^-1 u, s^2 g = -kp g - kv g' + u and
// E g = (k - m kp) g + (c - m kv) g' + m u. D12 = -rho J^T (Lambda + M_E): singular values ~ rho.
//
// Sign conventions (eqs 10-12): Q = H (I + E G^-1 H)^-1 and H = Q (I - E G^-1 Q)^-1, with
// f_e = f_d - f_s, S_ff = (I + E G^-1 H)^-1 = I - E G^-1 Q, S_xx = G^-1 Q E.
#pragma once

#include "hinf.hpp"
#include "norms.hpp"
#include "spec.hpp"
#include "state_space.hpp"

namespace hc {

struct ModelMatching {
    StateSpace P;    // generalized plant, 3n inputs [d_x d_f u], 4n outputs [z_x z_f z_tau y]
    int nmeas = 0;   // n
    int ncon = 0;    // n
    StateSpace Ginv;   // G^-1 (n x n)
    StateSpace EGinv;  // E G^-1 (n x n), proper
};

ModelMatching build_model_matching(const Spec& spec);

// H = Q (I - E G^-1 Q)^-1 (eq 10), as a realization (not minimal).
StateSpace compensator_from_q(const ModelMatching& mm, const StateSpace& Q);

// Pointwise sensitivities of eq 12 at s = j w from Q (used for plots and DC values; E may be
// improper, so these are evaluated, not realized).
struct Sensitivities {
    CMat Sxx, Sxf, Sfx, Sff;
};
Sensitivities sensitivities_from_q(const Spec& spec, const ModelMatching& mm, const StateSpace& Q, double w);
// The same from H by eq 9 (independent route, for checking).
Sensitivities sensitivities_from_h(const Spec& spec, const ModelMatching& mm, const StateSpace& H, double w);

// The same from the responses at w of G^-1, E G^-1 and Q (or H): for callers that evaluate them
// once for several uses.
Sensitivities sensitivities_q_at(const Spec& spec, const CMat& Gi, const CMat& EGi, const CMat& q, double w);
Sensitivities sensitivities_h_at(const Spec& spec, const CMat& Gi, const CMat& EGi, const CMat& h, double w);

// Both at many frequencies: the frequency responses of G^-1, E G^-1 and K (Q, or H with
// from_h) built once; at(w) equals sensitivities_from_q/_h(spec, mm, K, w).
class SensitivityResponse {
  public:
    SensitivityResponse(const Spec& spec, const ModelMatching& mm, const StateSpace& k, bool from_h);
    Sensitivities at(double w) const;

  private:
    const Spec& spec_;
    FreqResp gi_, egi_, k_;
    bool from_h_;
};
// Value of a spec weight entry at s = j w.
cplx eval_tf(const TransferFunction& tf, double w);

// The continuous design: synthesis plus everything derived from Q.
struct ContinuousDesign {
    ModelMatching mm;
    HinfResult hinf;
    StateSpace Q;       // minimal realization of the controller u = Q y (eq 11 parameter)
    StateSpace H;       // minimal realization of the compensator (eq 10)
    double synthesis_s = 0.0;  // wall time of synthesis + verification
};
ContinuousDesign design_continuous(const Spec& spec);

}  // namespace hc
