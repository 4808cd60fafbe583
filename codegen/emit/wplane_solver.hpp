// wplane_solver.hpp: the standard-problem solver of codegen/synth (hc::hinf_synthesize) as the
// WplaneSolver the implementation stages take. Near gamma_opt the Riccati solutions of the
// w-plane problem are ill-conditioned; if the central controller at (1 + backoff) gamma_opt is
// refused by the solver, the backoff is raised (x3, up to 5%) and the value used is returned.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "codegen/emit/implementation.hpp"

namespace hc::impl {

// gamma_opt of the problems solved so far, for the solvers that share it: the designs of one
// plant at several backoffs (the candidates' rungs, the low-pass design) run one gamma
// iteration. A plant is the same iff its matrices are equal bit for bit; thread-safe.
class GammaOptMemo {
  public:
    // gamma_opt of (p, nmeas, ncon) at tol: the stored one, or iterate()'s, stored
    double find_or(const StateSpace& p, int nmeas, int ncon, double tol, const std::function<double()>& iterate);

  private:
    struct Entry {
        StateSpace p;
        int nmeas, ncon;
        double tol, gamma_opt;
    };
    std::mutex m_;
    std::vector<Entry> entries_;
};

// gamma_rel_tol, backoff: the spec's [synthesis] values (hc::Spec::gamma_rel_tol, backoff).
WplaneSolver make_wplane_solver(double gamma_rel_tol, double backoff, double* backoff_used = nullptr,
                                std::shared_ptr<GammaOptMemo> memo = nullptr);

// in.solver and in.solver_at (Inputs, codegen/emit/pipeline/types.hpp) at the spec's gamma_rel_tol
// and backoff, sharing one GammaOptMemo.
void set_wplane_solvers(Inputs& in, double gamma_rel_tol, double backoff);

// The continuous design for the paper's path when synthesis hands none over: the same loop in
// continuous time (sd::continuous_generalized_plant), solved by the same solver.
WplaneSolution continuous_design(const sd::LoopSpec& s, double gamma_rel_tol, double backoff);

}  // namespace hc::impl
