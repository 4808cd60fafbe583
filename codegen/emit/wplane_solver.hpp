// wplane_solver.hpp: the standard-problem solver of codegen/synth (hc::hinf_synthesize) as the
// WplaneSolver the implementation stages take. Near gamma_opt the Riccati solutions of the
// w-plane problem are ill-conditioned; if the central controller at (1 + backoff) gamma_opt is
// refused by the solver, the backoff is raised (x3, up to 5%) and the value used is returned.
#pragma once

#include "codegen/emit/implementation.hpp"

namespace hc::impl {

// gamma_rel_tol, backoff: the spec's [synthesis] values (hc::Spec::gamma_rel_tol, backoff).
WplaneSolver make_wplane_solver(double gamma_rel_tol, double backoff, double* backoff_used = nullptr);

// The continuous design for the paper's path when synthesis hands none over: the same loop in
// continuous time (sd::continuous_generalized_plant), solved by the same solver.
WplaneSolution continuous_design(const sd::LoopSpec& s, double gamma_rel_tol, double backoff);

}  // namespace hc::impl
