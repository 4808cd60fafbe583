// reduce.hpp: compensator order reduction (discrete or continuous hc::StateSpace).
//
//   hankel_sv            Hankel singular values of a stable system (sqrt eig(P Q)).
//   balanced_truncation  square-root balanced truncation (Moore; Tombs-Postlethwaite form):
//                        P = Lc Lc', Q = Lo Lo', Lo' Lc = U S V', T = Lc V_r S_r^-1/2.
//   balanced_spa         balanced singular perturbation, DC matched: balance to the numerically
//                        minimal order, then residualize the weak states at z = 1 (or s = 0).
//   closed_loop_reduction frequency-weighted (closed-loop) balancing of K in the manner of
//                        SLICOT SB16AD / Octave spaconred: the gramians of K's states in the
//                        loop u = K m, m = G22 u with exogenous signals added to m and u and
//                        both loop signals as outputs (controllability from [w_m; w_u],
//                        observability at [m; u]): the input weight is (I - G22 K)^-1, the output
//                        weight the closed loop seen by K. Without a loop (G22 = 0) they are K's
//                        own gramians. Works for unstable K as long as the loop is stable.
//   split_stable         G = G_s + G_u by a real modal (block-diagonal) decomposition.
//   modal_form           real block-diagonal realization (1x1 and 2x2 blocks), sorted by |pole|.
// Open-loop methods need a stable system; use split_stable and reduce the stable part.
// Every function throws with a message naming the condition on bad input.
#pragma once

#include "codegen/lib/state_space.hpp"

namespace hc::red {

using Eigen::MatrixXd;
using Eigen::VectorXd;

VectorXd hankel_sv(const StateSpace& g);
StateSpace balanced_truncation(const StateSpace& g, int order);
StateSpace balanced_spa(const StateSpace& g, int order);
// Balanced realization (gramians equal and diagonal) of the numerically minimal part, full order.
StateSpace balanced_realization(const StateSpace& g);

// Gramians of K's states in the closed loop with g22 (u -> m). Returned as (P_kk, Q_kk).
std::pair<MatrixXd, MatrixXd> closed_loop_gramians(const StateSpace& k, const StateSpace& g22);
// Hankel-like singular values of K under the closed-loop weights: sqrt eig(P_kk Q_kk).
VectorXd closed_loop_hsv(const StateSpace& k, const StateSpace& g22);
StateSpace closed_loop_reduction(const StateSpace& k, const StateSpace& g22, int order);

// The reductions of one system at every order from its gramians computed once (the functions
// above make one of these per call): hsv(), truncation(r), realization() and spa(r) of
// BalancedOrders(g), hsv() and reduction(r) of ClosedLoopOrders(k, g22). The constructors throw
// on an unstable g or loop.
class BalancedOrders {
  public:
    explicit BalancedOrders(const StateSpace& g);
    VectorXd hsv() const;
    StateSpace truncation(int order) const;
    StateSpace realization() const;
    StateSpace spa(int order) const;

  private:
    StateSpace in_, g_;  // g_: scale_states(in_)
    MatrixXd p_, q_;     // g_'s gramians
};
class ClosedLoopOrders {
  public:
    ClosedLoopOrders(const StateSpace& k, const StateSpace& g22);
    VectorXd hsv() const;
    StateSpace reduction(int order) const;

  private:
    StateSpace in_, k_;  // k_: K with its states scaled as in the scaled loop
    MatrixXd p_, q_;     // K's blocks of that loop's gramians
};

struct Split {
    StateSpace stable, unstable;  // g = stable + unstable; the D term sits in `stable`
};
Split split_stable(const StateSpace& g);
StateSpace modal_form(const StateSpace& g);
StateSpace add(const StateSpace& g1, const StateSpace& g2);  // parallel sum

}  // namespace hc::red
