// candidates.cpp: see candidates.hpp.
#include "codegen/emit/pipeline/candidates.hpp"

#include <chrono>
#include <exception>
#include <future>

#include "codegen/emit/pipeline/text.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"

namespace hc::impl {

namespace {

constexpr const char* kFile = "codegen/emit/pipeline/candidates.cpp";
using Clock = std::chrono::steady_clock;

// A loop's generalized plant in the w-plane: what every design of that loop solves.
StateSpace wplane_plant(const sd::LoopSpec& s) { return hc::to_wplane(sd::generalized_plant(s)); }

// The w-plane design of plant pw, mapped back to the z-plane at step ts.
StateSpace sampled_design(const StateSpace& pw, int ncon, double ts, const WplaneSolver& solve, double* gamma_opt, double* backoff) {
    const WplaneSolution sol = solve(pw, ncon, ncon);
    if (gamma_opt) *gamma_opt = sol.gamma_opt;
    if (backoff) *backoff = sol.backoff;
    return hc::from_wplane(sol.k, ts);
}

// The same design at the next two rungs of the solver's backoff ladder (x3 each, up to 5%)
// above the one it settled on, as candidates "<path>_b<backoff>" (closed-loop reductions). Near
// gamma_opt the central controller is ill-determined: whether the solver accepts it at the
// spec's backoff can change with a rounding of the data (the paper's Lambda printed to four
// digits or a quarter of the way to the exact values: J 1e-5 apart), and the accepted controller then has a lightly damped
// pole pair near Nyquist (force-step torque 110 N m against 36 at the next rung). With the rungs
// above as candidates, the selection sees the better damped designs either way.
void add_backoff_rungs(const Inputs& in, const StateSpace& pw, double ts, const std::string& path, double settled, Designs& d) {
    if (!in.solver_at || !(settled > 0.0)) return;
    double b = settled;
    for (int k = 0; k < 2; ++k) {
        b *= 3.0;
        if (b > 0.05 * 1.0001) return;
        const std::string name = path + "_b" + g6(b);
        try {
            double used = b;
            const WplaneSolution sol = in.solver_at(pw, b, &used);
            if (used != b) return;  // refused at b: the next rung is tried by the solver itself
            d.list.push_back({name, hc::from_wplane(sol.k, ts), Reductions::closed_loop_only, ""});
        } catch (const std::exception& e) {  // a failed design is a candidate with its reason
            d.list.push_back({name, StateSpace{}, Reductions::closed_loop_only, std::string("failed: design (backoff ") + g6(b) + "): " + e.what()});
            return;
        }
    }
}

// The rho x100 designs with the force low-pass, one per force_lowpass_hz entry.
std::vector<Design> lowpass_designs(const Inputs& in, const sd::LoopSpec& s2) {
    const hc::Spec::Implementation& im = in.spec.implementation;
    std::vector<Design> out;
    double used = im.force_lowpass_backoff;
    try {
        const StateSpace pw = wplane_plant(s2);
        const WplaneSolution sol = in.solver_at ? in.solver_at(pw, im.force_lowpass_backoff, &used) : in.solver(pw, s2.axes(), s2.axes());
        const StateSpace h = hc::from_wplane(sol.k, s2.ts_s);
        for (double fc : im.force_lowpass_hz)
            out.push_back({"sampled_rho100_b" + g6(used) + "_lp" + g6(fc) + "hz", sd::with_force_lowpass(s2, h, fc),
                           Reductions::closed_loop_only, ""});
    } catch (const std::exception& e) {  // a failed design is a candidate with its reason
        out.clear();
        for (double fc : im.force_lowpass_hz)
            out.push_back({"sampled_rho100_b" + g6(used) + "_lp" + g6(fc) + "hz", StateSpace{}, Reductions::closed_loop_only,
                           std::string("failed: design (rho x100, backoff ") + g6(im.force_lowpass_backoff) + ", low-pass " +
                               g6(fc) + " Hz): " + e.what()});
    }
    return out;
}

// The rho x100 design and its rungs, then the low-pass designs (lowpass_designs).
std::vector<Design> rho100_designs(const Inputs& in) {
    sd::LoopSpec s2 = in.loop;
    s2.rho *= 100.0;
    Designs d;
    try {
        const StateSpace pw2 = wplane_plant(s2);
        double b = 0.0;
        d.list.push_back({"sampled_rho100", sampled_design(pw2, s2.axes(), s2.ts_s, in.solver, nullptr, &b), Reductions::all, ""});
        add_backoff_rungs(in, pw2, s2.ts_s, "sampled_rho100", b, d);
    } catch (const std::exception& e) {  // a failed design is a candidate with its reason
        d.list.push_back({"sampled_rho100", StateSpace{}, Reductions::all, std::string("failed: design (rho x100): ") + e.what()});
    }
    if (!in.spec.implementation.force_lowpass_hz.empty())
        for (Design& x : lowpass_designs(in, s2)) d.list.push_back(std::move(x));
    return d.list;
}

// The spec's design and its rungs here, the rho x100 ones on a second thread meanwhile (the
// solver is a pure function of its arguments); the list in that order either way.
void add_sampled(const Inputs& in, Designs& d) {
    const sd::LoopSpec& s = in.loop;
    const double ts = s.ts_s;
    std::future<std::vector<Design>> rho100 = std::async(std::launch::async, [&in] { return rho100_designs(in); });
    const StateSpace pw = wplane_plant(s);
    d.list.push_back({kPathSampled, sampled_design(pw, s.axes(), ts, in.solver, &d.gamma_opt_discrete, &d.sampled_backoff), Reductions::all, ""});
    add_backoff_rungs(in, pw, ts, kPathSampled, d.sampled_backoff, d);
    for (Design& x : rho100.get()) d.list.push_back(std::move(x));
}

}  // namespace

Designs design_candidates(const Inputs& in) {
    const sd::LoopSpec& s = in.loop;
    Designs d;
    if (in.spec.compensator_kind == "constant") {
        const std::vector<double>& g = in.spec.compensator_gain;
        d.list.push_back({kPathConstant, hc::gain(Eigen::Map<const Eigen::VectorXd>(g.data(), s.axes()).asDiagonal(), s.ts_s), Reductions::none, ""});
        return d;
    }
    const auto t0 = Clock::now();
    if (in.solver) add_sampled(in, d);
    d.synthesis_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (in.have_continuous) d.list.push_back({kPathContinuous, in.h_continuous, Reductions::all, ""});
    if (d.list.empty()) fail_in(kFile, "no design: neither a sampled-data solver nor a continuous design was given");
    return d;
}

}  // namespace hc::impl

namespace hc::impl {

const Candidate* full_of(const std::vector<Candidate>& cs, const std::string& path) {
    for (const Candidate& c : cs)
        if (c.path == path && c.full) return &c;
    return nullptr;
}

}  // namespace hc::impl
