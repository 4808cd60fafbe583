// reduce.hpp: stage 2 of the implementation pipeline: a design and its reductions, as discrete
// candidates (the continuous path discretized by Tustin at the loop's Ts, prewarped as the spec
// says). For every order r below the full one: balanced truncation ("bt") and DC-matched
// balanced SPA ("bsp") of the stable part, the unstable part kept, and closed-loop balanced
// truncation against the loop's plant ("clbt"); Reductions::closed_loop_only keeps only clbt,
// Reductions::none (a constant gain) none.
// Nothing is dropped: a failed design is one candidate carrying its failure; a reduction that
// throws at one order is a candidate of that order with the message; a stable/unstable split or
// closed-loop Hankel computation that throws is one candidate per method it disables, order -1.
#pragma once

#include <vector>

#include "codegen/emit/pipeline/types.hpp"

namespace hc::impl {

struct Reduced {
    std::vector<Candidate> candidates;  // full order first, then by order: bt, bsp, clbt
    PathHsv hsv;                        // empty where the computation failed
};

Reduced reduce(const Design& d, const Inputs& in);

// The figures of a candidate that could not be evaluated: unstable, gamma inf, sensitivities zero.
sd::LoopFigures failed_figures();

}  // namespace hc::impl
