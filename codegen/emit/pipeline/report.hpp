// report.hpp: stage 7 of the implementation pipeline: the report fields (report.json, as JSON
// values) and the report section (report.md) of an outcome. Pure: text from data.
//
// report.json "candidates": one object per candidate, in pipeline order: path, method, order,
// stable, max_abs_pole, gamma, DC sensitivities, step peak torque and settling, Nyquist chatter
// and its torque, (checked) stiffness_worst_max_abs_pole, admissible, chosen, then name
// ("path/method/order"), full, failed, stiffness_checked, stiffness_stable,
// stiffness_worst_n_per_m, stiffness_worst_ex_n_per_m, stiffness_points_checked (the range check
// of a candidate stops at its first unstable point, visiting the stiffest surfaces first: for a
// candidate unstable on the range the stiffness_worst_* fields are that point, not the grid's
// worst), rank (1 = emitted; null = not ranked)
// and reason (why it is not the emitted one: its failure or the first criterion it misses, or
// its rank; for the emitted one why it was chosen). "selection_criteria" holds the criteria,
// "candidates_total" and "candidates_failed" the counts.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "codegen/emit/pipeline/select.hpp"
#include "codegen/emit/pipeline/types.hpp"

namespace hc::impl {

// The reference rows of the report: the sampled-data design at full order, the paper's
// continuous path at full order and at its own choice (lowest order within reduction_tol of its
// full order, else the full order). Each may be null.
struct References {
    const Candidate *sampled_full = nullptr, *naive_full = nullptr, *naive = nullptr;
};
References references_of(const std::vector<Candidate>& cs, double reduction_tol);

// What the report states that the outcome does not hold.
struct ReportContext {
    const hc::Spec& spec;  // the design's spec (Ts, delay, kind, stiffness range)
    SelectionCriteria criteria;
    bool have_continuous = false;
    double gamma_opt_continuous = 0.0;
};

// Why candidate i is not the emitted one (or, for the emitted one, the choice's reason).
std::string reason_of(const Outcome& oc, int i);

std::vector<std::pair<std::string, std::string>> report_json(const Outcome& oc, const ReportContext& cx);
std::string report_markdown(const Outcome& oc, const ReportContext& cx);

// "GM ... dB at ... rad/s, PM ... deg at ... rad/s" (or "inf (no ... crossover)").
std::string margins_text(const Margins& m);

}  // namespace hc::impl
