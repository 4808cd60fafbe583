// verify.cpp: see verify.hpp.
#include "codegen/emit/pipeline/verify.hpp"

#include <algorithm>
#include <exception>
#include <thread>

#include "codegen/emit/pipeline/reduce.hpp"
#include "codegen/sampled/loop_margins.hpp"

namespace hc::impl {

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

void check_range(Candidate& c, const sd::DesignSpec& ds) {
    const sd::ImplSpec& im = ds.impl;
    const sd::StiffnessCheck k = sd::stiffness_check(ds.loop, c.h, im.stiffness_range[0], im.stiffness_range[1], im.stiffness_grid_points);
    c.stiffness_checked = true;
    c.stiffness_stable = k.stable;
    c.stiffness_worst_max_abs_pole = k.worst_max_abs_pole;
    c.stiffness_worst_n_per_m = k.worst_stiffness;
    c.stiffness_worst_ex = k.worst_ex;
}

}  // namespace

std::vector<Candidate> measure(std::vector<Candidate> cs, const sd::DesignSpec& ds) {
    parallel_for(cs.size(), [&](size_t i) {
        Candidate& c = cs[i];
        if (!c.failure.empty()) return;
        try {
            c.fig = sd::evaluate(ds.loop, c.h, 2.0);
        } catch (const std::exception& e) {  // a failed evaluation is a candidate with its reason
            c.failure = std::string("failed: ") + e.what();
            c.fig = failed_figures();
        }
    });
    if (ds.impl.has_stiffness_range())
        for (Candidate& c : cs)
            if (c.fig.stable && c.failure.empty()) check_range(c, ds);
    return cs;
}

EmittedChecks verify_emitted(const StateSpace& emitted_h, const sd::LoopFigures& emitted, const sd::DesignSpec& ds) {
    EmittedChecks r;
    if (!emitted.stable) return r;
    const sd::ImplSpec& im = ds.impl;
    if (im.has_stiffness_range())
        r.stiffness = sd::stiffness_check(ds.loop, emitted_h, im.stiffness_range[0], im.stiffness_range[1], im.stiffness_grid_points);
    r.margins = sd::sampled_loop_margins(ds.loop, emitted_h);
    r.have_margins = true;
    return r;
}

}  // namespace hc::impl
