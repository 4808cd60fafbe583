// verify.cpp: see verify.hpp.
#include "codegen/emit/pipeline/verify.hpp"

#include <algorithm>
#include <exception>

#include "codegen/emit/pipeline/parallel.hpp"
#include "codegen/emit/pipeline/reduce.hpp"
#include "codegen/emit/pipeline/text.hpp"
#include "codegen/sampled/loop_margins.hpp"

namespace hc::impl {

namespace {
constexpr const char* kFile = "codegen/emit/pipeline/verify.cpp";
}  // namespace

sd::StiffnessCheck range_check(const StateSpace& h, const Inputs& in) {
    if (!in.spec.implementation.has_stiffness_range()) fail_in(kFile, "range_check: the spec has no stiffness_range_n_per_m");
    return sd::stiffness_check(in.range, h);
}

namespace {

// a candidate's range check stops at its first unstable point: that is enough to rank it, and
// most candidates fail at the stiffest surface, the first point visited (on the paper's spec 57 of
// the 73 with a stable loop: 1 point of 18 each)
void check_range(Candidate& c, const Inputs& in) {
    const sd::StiffnessCheck k = sd::stiffness_screen(in.range, c.h);
    c.stiffness_checked = true;
    c.stiffness_stable = k.stable;
    c.stiffness_worst_max_abs_pole = k.worst_max_abs_pole;
    c.stiffness_worst_n_per_m = k.worst_stiffness;
    c.stiffness_worst_ex = k.worst_ex;
    c.stiffness_points_checked = k.points_checked;
    c.stiffness_worst_at = sd::stiffness_point_text(in.loop, k.worst_stiffness, k.worst_ex);
}

}  // namespace

std::vector<Candidate> measure(std::vector<Candidate> cs, const Inputs& in) {
    parallel_for(cs.size(), [&](size_t i) {
        Candidate& c = cs[i];
        if (!c.failure.empty()) return;
        try {
            c.fig = sd::evaluate(in.loop, c.h, 2.0);
            if (in.spec.implementation.has_stiffness_range() && c.fig.stable) check_range(c, in);
        } catch (const std::exception& e) {  // a failed evaluation is a candidate with its reason
            c.failure = std::string("failed: ") + e.what();
            c.fig = failed_figures();
            c.stiffness_checked = false;
        }
    });
    return cs;
}

EmittedChecks verify_emitted(const StateSpace& emitted_h, const sd::LoopFigures& emitted, const Inputs& in) {
    EmittedChecks r;
    if (!emitted.stable) return r;
    parallel_for(2, [&](size_t i) {  // the two checks on two threads (parallel.hpp)
        if (i == 0 && in.spec.implementation.has_stiffness_range()) r.stiffness = range_check(emitted_h, in);
        if (i == 1) r.margins = sd::sampled_loop_margins(in.loop, emitted_h);
    });
    r.have_margins = true;
    return r;
}

}  // namespace hc::impl
