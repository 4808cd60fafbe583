// reduce.cpp: see reduce.hpp.
#include "codegen/emit/pipeline/reduce.hpp"

#include <exception>
#include <functional>
#include <memory>

#include "codegen/reduce/reduce.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/loop_margins.hpp"

namespace hc::impl {

namespace {

// e <- y of the loop the compensator closes: the sampled analysis plant's (discrete H) or, for
// a continuous H, eq 2's: e = E (r - x_e), G x_e = y  =>  e = -E G^-1 y.
StateSpace g22_of(const sd::LoopSpec& s, bool continuous) {
    if (!continuous) return sd::loop_plant(s);
    StateSpace g;
    for (int i = 0; i < s.axes(); ++i) {
        const size_t k = static_cast<size_t>(i);
        const StateSpace gi = hc::tf2ss({-s.stiffness(i, i)}, {1.0, s.kv[k], s.kp[k]});
        g = i == 0 ? gi : hc::append(g, gi);
    }
    g.ts = 0.0;
    return g;
}

Candidate failed(const std::string& path, const std::string& method, int order, const std::string& why) {
    Candidate c;
    c.path = path;
    c.method = method;
    c.order = order;
    c.full = method == "full" || method == "gain";
    c.failure = why;
    c.fig = failed_figures();
    return c;
}

// Builds one candidate: make() then Tustin for a continuous design; its failure if either throws.
Candidate made(const std::string& path, const std::string& method, int order, const std::function<StateSpace()>& make,
               const std::function<StateSpace(const StateSpace&)>& to_d) {
    try {
        Candidate c;
        c.path = path;
        c.method = method;
        c.full = method == "full" || method == "gain";
        c.h = to_d(make());
        c.order = static_cast<int>(c.h.nx());
        return c;
    } catch (const std::exception& e) {  // a failed reduction is a candidate with its reason
        return failed(path, method, order, std::string("failed: ") + e.what());
    }
}

}  // namespace

sd::LoopFigures failed_figures() {
    // every member set (sensitivities empty: an unstable loop has none)
    sd::LoopFigures f;
    f.stable = false;
    f.gamma = std::numeric_limits<double>::infinity();
    return f;
}

Reduced reduce(const Design& d, const Inputs& in) {
    Reduced out;
    const char* full_method = d.reductions == Reductions::none ? "gain" : "full";
    if (!d.failure.empty()) {
        out.candidates.push_back(failed(d.path, full_method, -1, d.failure));
        return out;
    }
    const sd::LoopSpec& s = in.loop;
    const bool cont = !d.h.is_discrete();
    const StateSpace& hfull = d.h;
    auto to_d = [&](const StateSpace& h) { return cont ? hc::bilinear_c2d(h, s.ts_s, in.spec.implementation.prewarp_rad_s) : h; };
    const int n = static_cast<int>(hfull.nx());
    out.candidates.push_back(made(d.path, full_method, n, [&] { return hfull; }, to_d));
    if (d.reductions == Reductions::none) return out;
    const bool open_loop = d.reductions == Reductions::all;
    const StateSpace g22 = g22_of(s, cont);
    red::Split sp;
    std::unique_ptr<red::BalancedOrders> bal;  // the gramians once for every order (reduce.hpp)
    bool split_ok = open_loop;
    if (open_loop) try {
        sp = red::split_stable(hfull);
        bal = std::make_unique<red::BalancedOrders>(sp.stable);
        out.hsv.hsv = bal->hsv();
    } catch (const std::exception& e) {  // no bt/bsp: one candidate per method says why
        split_ok = false;
        for (const char* m : {"bt", "bsp"})
            out.candidates.push_back(failed(d.path, m, -1, std::string("failed: stable/unstable split or Hankel values: ") + e.what()));
    }
    bool cl_ok = true;
    std::unique_ptr<red::ClosedLoopOrders> clb;
    try {
        clb = std::make_unique<red::ClosedLoopOrders>(hfull, g22);
        out.hsv.clhsv = clb->hsv();
    } catch (const std::exception& e) {  // no clbt: one candidate says why
        cl_ok = false;
        out.hsv.clhsv.resize(0);
        out.candidates.push_back(failed(d.path, "clbt", -1, std::string("failed: closed-loop Hankel values: ") + e.what()));
    }
    if (cl_ok && out.hsv.clhsv.size() == 0) cl_ok = false;
    const int nu = split_ok ? static_cast<int>(sp.unstable.nx()) : 0;
    for (int r = 0; r < n; ++r) {
        if (split_ok && r >= nu && r - nu < sp.stable.nx()) {
            out.candidates.push_back(made(d.path, "bt", r, [&] { return red::add(bal->truncation(r - nu), sp.unstable); }, to_d));
            out.candidates.push_back(made(d.path, "bsp", r, [&] { return red::add(bal->spa(r - nu), sp.unstable); }, to_d));
        }
        if (cl_ok) out.candidates.push_back(made(d.path, "clbt", r, [&] { return clb->reduction(r); }, to_d));
    }
    return out;
}

}  // namespace hc::impl
