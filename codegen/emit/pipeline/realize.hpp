// realize.hpp: stage 5 of the implementation pipeline: the float32 realization of the first
// ranked candidate that has one passing the loop checks.
// For each candidate in rank order, both realizations, rounded to float32 (emit::round_to_float,
// with the anti-windup gain), go through the same checks: float32 recursion error at most
// kMaxFloat32RelErr (the loop checks run in double and do not see float32 arithmetic), sampled
// loop stable with the float32 numbers, and (stiffness range set, candidate stable on it) the
// contact plant stable over the range with them. The modal form (scaled_modal: O(nx) executor
// update) is taken when it passes and its error is at most kModalErrFactor x the balanced one's,
// else the balanced one (open-loop balanced if H is stable, closed-loop balanced otherwise) if it
// passes; a candidate neither passes is rejected with both reasons and the next one is tried.
// A constant gain (nx = 0) is realized as it is ("gain").
#pragma once

#include <utility>
#include <vector>

#include "codegen/emit/pipeline/select.hpp"
#include "codegen/emit/pipeline/types.hpp"

namespace hc::impl {

struct Realization {
    int pick = -1;               // the candidate realized
    Ranked ranked;               // its place in the selection
    bool passed = false;         // false: no ranked candidate has a passing realization; pick is
                                 // the first ranked one, in its modal form if that is finite
    std::string kind;            // "modal", "balanced", "gain" or "as designed"
    emit::Coeffs coeffs;         // the float32 numbers to emit
    RealizationCheck modal, balanced;  // of the pick (defaults for a gain)
    std::vector<std::pair<int, std::string>> rejected;  // candidates tried before, and why
};

Realization realize(const std::vector<Candidate>& cs, const std::vector<Ranked>& ranked, const Inputs& in);

// The real modal realization (codegen/reduce modal_form: 1x1 and 2x2 diagonal blocks, exact
// zeros outside them) with every block's states scaled by one power of 2,
// t_i = 2^round(log2 sqrt(|B_i| / |C_i|)), so that |B_i| / |C_i| lies in [1/2, 2].
// Why: modal_form normalizes the eigenvectors, which leaves B and C as unbalanced as the modes'
// residues (paper's design: |B| up to 128 against |C| down to 2e-4). The closed loops the loop
// checks build from such a realization are so badly scaled that their eigenvalues (from
// an unbalanced double EigenSolver) come out wrong by up to 0.23 in |z|: the modal form of
// sampled_rho100_b0.01_lp120hz failed the stiffness-range check with max |z| 1.2258 at
// E = diag(1e5, 1e6) N/m (1.0028 even in double, before any float32 rounding), where the designed
// realization, the balanced one and the same modal one balanced and solved in long double all
// give 0.999178. A power of 2 changes no mantissa: the float32 recursion computes the same
// outputs bit for bit as the unscaled modal form, and A is unchanged (block-diagonal: the
// executor's O(nx) update). Throws as modal_form does (near-defective A).
StateSpace scaled_modal(const StateSpace& h);

}  // namespace hc::impl
