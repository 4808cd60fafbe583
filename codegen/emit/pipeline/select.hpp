// select.hpp: stage 4 of the implementation pipeline, the choice: a pure function from the
// measured candidates and the spec's criteria to a ranked list, every candidate either ranked or
// rejected with its reason.
//
// A candidate is admissible when, in this order of rejection reasons:
//   it was built and evaluated (else its failure), its order is at most max_order (the firmware
//   executor's HC_COMP_MAX_NX; such a candidate is no fallback either), its sampled loop is stable, it is stable on
//   the stiffness range (range_required), its order is the fixed one (fixed_order >= 0);
//   with the order free: its gamma is within reduction_tol of its path's full-order gamma, a
//   full-order candidate is stable (on the range) to compare with, its path's full order is
//   stable, and its gamma is within reduction_tol of the best full-order gamma (the sampled
//   optimum in practice); its force-step peak torque is at most tau_max_nm, and its Nyquist
//   torque component at most chatter_limit times that peak.
// Ranking: the admissible ones by (order, gamma). After them, as fallbacks (emitted only with
// --force), the other candidates with a stable sampled loop (of the fixed order, if fixed), in
// tiers: 0 on the range with the force-step torque under tau_max and gamma within reduction_tol
// of the best such gamma (the Nyquist criterion relaxed), by (order, gamma); 1 the rest on the
// range under tau_max, 2 on the range above tau_max, 3 off the range, each by gamma. If nothing
// is stable, the first built candidate is the last resort (tier 4). Ties keep candidate order.
#pragma once

#include <string>
#include <vector>

#include "codegen/emit/pipeline/types.hpp"

namespace hc::impl {

struct SelectionCriteria {
    double reduction_tol = 0.0;  // relative gamma increase allowed by reduction
    double tau_max_nm = 0.0;     // force-step peak torque limit (tau_max_over_joints_n_m)
    double chatter_limit = 0.0;  // Nyquist torque / step peak torque
    int fixed_order = -1;        // >= 0: only this order; -1: the lowest admissible
    int max_order = kMaxCompensatorOrder;  // the firmware executor's largest order: above it never emitted
    bool range_required = false; // stable on the stiffness range required
};

// The criteria of the spec's [implementation] table.
SelectionCriteria criteria_of(const hc::Spec::Implementation& im);

// Tier of a ranked candidate (Ranked::tier).
constexpr int kAdmissible = -1, kLastResort = 4;

struct Ranked {
    int index = 0;  // into the candidates
    int tier = kAdmissible;
};

struct Verdict {
    bool admissible = false;
    std::string reason;  // why not admissible; empty if admissible
};

struct Selection {
    std::vector<Verdict> verdicts;  // one per candidate, in candidate order
    std::vector<Ranked> ranked;     // best first; the admissible ones first
    double best_full_gamma = 0.0;   // the best full-order gamma (inf if none is stable on the range)
    double best_fallback_gamma = 0.0;  // the best gamma of tier 0/1 (inf if none)
};

// Reads only path, full, order, failure, fig (stable, max_abs_pole, gamma, step_peak_torque_nm,
// nyquist_chatter_torque_nm) and the stiffness-check fields of each candidate.
Selection select(const std::vector<Candidate>& cs, const SelectionCriteria& cr);

// Why the candidate ranked r was chosen, as report.md and the refusal state it.
std::string choice_reason(const Selection& sel, const Ranked& r, const std::vector<Candidate>& cs, const SelectionCriteria& cr);

}  // namespace hc::impl
