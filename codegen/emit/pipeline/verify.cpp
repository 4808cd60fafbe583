// verify.cpp: see verify.hpp.
#include "codegen/emit/pipeline/verify.hpp"

#include <algorithm>
#include <exception>
#include <thread>

#include "codegen/emit/pipeline/reduce.hpp"
#include "codegen/sampled/loop_margins.hpp"

namespace hc::impl {

sd::StiffnessCheck range_check(const StateSpace& h, const Inputs& in) {
    const hc::Spec::Implementation& im = in.spec.implementation;
    return sd::stiffness_check(in.loop, h, im.stiffness_range_n_per_m.at(0), im.stiffness_range_n_per_m.at(1), im.stiffness_grid_points);
}

namespace {

// f(i) for i in [0, n) on up to two threads (the machine's cores, at most 2); each i is
// independent, so the results are those of the loop in order.
template <class F>
void parallel_for(size_t n, const F& f) {
    const unsigned hw = std::thread::hardware_concurrency();
    const size_t nt = std::min<size_t>(n, hw >= 2 ? 2 : 1);
    if (nt <= 1) {
        for (size_t i = 0; i < n; ++i) f(i);
        return;
    }
    std::thread other([&] { for (size_t i = 1; i < n; i += 2) f(i); });
    for (size_t i = 0; i < n; i += 2) f(i);
    other.join();
}

void check_range(Candidate& c, const Inputs& in) {
    const sd::StiffnessCheck k = range_check(c.h, in);
    c.stiffness_checked = true;
    c.stiffness_stable = k.stable;
    c.stiffness_worst_max_abs_pole = k.worst_max_abs_pole;
    c.stiffness_worst_n_per_m = k.worst_stiffness;
    c.stiffness_worst_ex = k.worst_ex;
}

}  // namespace

std::vector<Candidate> measure(std::vector<Candidate> cs, const Inputs& in) {
    parallel_for(cs.size(), [&](size_t i) {
        Candidate& c = cs[i];
        if (!c.failure.empty()) return;
        try {
            c.fig = sd::evaluate(in.loop, c.h, 2.0);
        } catch (const std::exception& e) {  // a failed evaluation is a candidate with its reason
            c.failure = std::string("failed: ") + e.what();
            c.fig = failed_figures();
        }
    });
    if (in.spec.implementation.has_stiffness_range())
        for (Candidate& c : cs)
            if (c.fig.stable && c.failure.empty()) check_range(c, in);
    return cs;
}

EmittedChecks verify_emitted(const StateSpace& emitted_h, const sd::LoopFigures& emitted, const Inputs& in) {
    EmittedChecks r;
    if (!emitted.stable) return r;
    if (in.spec.implementation.has_stiffness_range()) r.stiffness = range_check(emitted_h, in);
    r.margins = sd::sampled_loop_margins(in.loop, emitted_h);
    r.have_margins = true;
    return r;
}

}  // namespace hc::impl
