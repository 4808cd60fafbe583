// norms.hpp: frequency response, poles, stability, and system norms of hc::StateSpace.
//
//   FreqResp            evaluates G at s = j w (continuous) or z = exp(j w ts) (discrete). The
//                       realization is first scaled (diagonal similarity, ss_ops scale_states();
//                       a central H-infinity controller can have ||A|| ~ 1e11, where the
//                       unbalanced evaluation loses 3 digits), then A is reduced once to upper Hessenberg form H = Q^T A Q (orthogonal Q); each
//                       point then solves (s I - H) X = Q^T B by Gaussian elimination with
//                       adjacent-row pivoting, O(n^2) per point, no explicit inverse.
//   hinf_norm           two-step Hamiltonian method of Bruinsma and Steinbuch (1990), as SLICOT
//                       AB13DD: a lower bound from D, w = 0, w = |pole| and a 10-per-decade
//                       sweep, then repeated imaginary-axis eigenvalue tests of the Hamiltonian
//                       (eigenvalues of its scaled form) at (1 + 2 rel_tol) times the bound,
//                       evaluating each crossing and the geometric midpoints of the crossing
//                       intervals until the bound stops rising, then a golden-section search in
//                       log w over one sweep step each side of the peak. An eigenvalue counts as a
//                       crossing when |Re l| <= 1e-2 |l| + 1e-13 ||H||_F: lenient, because the
//                       Hamiltonians of the sampled loops (w-plane, poles from 0.1 to 1e4 rad/s)
//                       put true crossings up to 1e-3 |l| off the axis, and a spurious candidate
//                       only costs one evaluation. Every value is an attained sigma_max (a lower
//                       bound); on the shipped designs' loops it agrees with a 200000-point
//                       frequency grid to 1e-5 relative, the grid's own resolution.
//                       Discrete systems: scaled, then mapped by the bilinear transform
//                       (norm-invariant, bilinear_d2c); peak_w is in rad/s of the discrete system.
//                       Throws if the system is not stable (the H-infinity norm is infinite).
//   transfer_at         G at one point p (s or z): dense LU of (p I - A) on the scaled
//                       realization; FreqResp is the one for many points
//   dc_gain             G(z = 1) or G(s = 0); throws if the system has a pole there
//   poles, is_stable    eigenvalues of the scaled A (linalg.hpp eigenvalues)
//   h2_norm             sqrt(trace(C P C^T)) with A P + P A^T + B B^T = 0 (continuous; D must
//                       be 0), sqrt(trace(C P C^T + D D^T)) with A P A^T - P + B B^T = 0 (discrete)
//   hankel_sv           Hankel singular values from the two Gramians, descending
#pragma once

#include <vector>

#include "linalg.hpp"
#include "state_space.hpp"

namespace hc {

class FreqResp {
  public:
    explicit FreqResp(const StateSpace& G);
    CMat at_s(cplx s) const;   // G(s) (continuous) or G(z) with z = s (discrete): the raw variable
    CMat at_w(double w) const; // G(j w) or G(exp(j w ts))

  private:
    Mat H_, Bt_, Ct_, D_;
    double ts_;
};

double sigma_max(const CMat& M);
CMat transfer_at(const StateSpace& G, cplx p);
Mat dc_gain(const StateSpace& G);
CVec poles(const StateSpace& G);
// Stable: all Re(p) < -margin (continuous) or |p| < 1 - margin (discrete).
bool is_stable(const StateSpace& G, double margin = 0.0);

struct NormResult {
    double value = 0.0;   // the norm
    double peak_w = 0.0;  // frequency (rad/s) where it is attained; +inf means at infinity (w -> inf)
};

NormResult hinf_norm(const StateSpace& G, double rel_tol = 1e-9);
double h2_norm(const StateSpace& G);
Vec hankel_sv(const StateSpace& G);

}  // namespace hc
