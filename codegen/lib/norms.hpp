// norms.hpp: frequency response, poles, stability, and system norms of hc::StateSpace.
//
//   FreqResp            evaluates G at s = j w (continuous) or z = exp(j w ts) (discrete). The
//                       realization is first balanced (diagonal similarity, ss_ops balance();
//                       a central H-infinity controller can have ||A|| ~ 1e11, where the
//                       unbalanced evaluation loses 3 digits), then A is reduced once to upper Hessenberg form H = Q^T A Q (orthogonal Q); each
//                       point then solves (s I - H) X = Q^T B by Gaussian elimination with
//                       adjacent-row pivoting, O(n^2) per point, no explicit inverse.
//   hinf_norm           two-step Hamiltonian method of Bruinsma and Steinbuch (1990), as SLICOT
//                       AB13DD: a lower bound from D, w = 0 and w = |pole|, then repeated
//                       imaginary-axis eigenvalue tests of the Hamiltonian at (1 + 2 rel_tol)
//                       times the bound, evaluating the geometric midpoints of the crossing
//                       intervals. The returned value is within rel_tol of the true norm.
//                       Discrete systems are mapped by the bilinear transform (norm-invariant).
//                       Throws if the system is not stable (the H-infinity norm is infinite).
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
