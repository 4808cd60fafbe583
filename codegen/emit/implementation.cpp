// implementation.cpp: see implementation.hpp.
#include "codegen/emit/implementation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "codegen/emit/antiwindup.hpp"
#include "codegen/emit/bode_plot.hpp"
#include "codegen/emit/emit.hpp"
#include "codegen/lib/spawn.hpp"
#include "codegen/reduce/reduce.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/loop_margins.hpp"

namespace hc::impl {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// Wall-time accumulators of the stages (Outcome::stage_s).
struct Stages {
    double sampled_synthesis_s = 0, reduction_s = 0, verification_s = 0, emission_s = 0, plots_s = 0;
};
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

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

[[noreturn]] void fail(const std::string& what) {
    throw std::runtime_error("codegen/emit/implementation.cpp: " + what);
}

std::string num(double v) {
    if (!std::isfinite(v)) return "null";
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}
std::string g6(double v) {
    if (!std::isfinite(v)) return "inf";
    char b[40];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}
std::string vec_json(const VectorXd& v) {
    std::string s = "[";
    for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v(i));
    return s + "]";
}
std::string mat_json(const Eigen::Matrix2d& m) {
    return "[[" + num(m(0, 0)) + ", " + num(m(0, 1)) + "], [" + num(m(1, 0)) + ", " + num(m(1, 1)) + "]]";
}

// e <- y part of the sampled analysis plant (discrete), the loop the compensator closes.
StateSpace g22_sampled(const sd::LoopSpec& s) { return sd::loop_plant(s); }

// e <- y of the continuous loop of eq 2: e = E (r - x_e), G x_e = y  =>  e = -E G^-1 y.
StateSpace g22_continuous(const sd::LoopSpec& s) {
    StateSpace g = hc::append(hc::tf2ss({-s.stiffness(0, 0)}, {1.0, s.kv[0], s.kp[0]}),
                              hc::tf2ss({-s.stiffness(1, 1)}, {1.0, s.kv[1], s.kp[1]}));
    g.ts = 0.0;
    return g;
}

// The figures of a candidate whose evaluation failed: unstable, gamma inf, sensitivities zero
// (every member set: LoopFigures{} leaves Eigen's fixed-size matrices uninitialized, which
// -Wmaybe-uninitialized reports as soon as inlining changes).
sd::LoopFigures failed_figures() {
    sd::LoopFigures f;
    f.stable = false;
    f.gamma = std::numeric_limits<double>::infinity();
    f.sff = f.sfx = f.sxx = f.sxf = Eigen::Matrix2d::Zero();
    return f;
}

struct PathResult {
    VectorXd hsv, clhsv;
    int full_order = 0;
};

// Candidates of one path: the full-order compensator and its reductions, each discretized (for
// the continuous path) and measured in the sampled loop.
PathResult add_path(const std::string& path, const StateSpace& hfull, const sd::DesignSpec& ds,
                    std::vector<Candidate>& out, Stages& st, bool closed_loop_only = false) {
    const sd::LoopSpec& s = ds.loop;
    const bool cont = !hfull.is_discrete();
    const StateSpace g22 = cont ? g22_continuous(s) : g22_sampled(s);
    auto to_d = [&](const StateSpace& h) { return cont ? hc::bilinear_c2d(h, s.ts_s, ds.impl.prewarp_rad_s) : h; };
    PathResult pr;
    pr.full_order = static_cast<int>(hfull.nx());
    // reductions first (in order), then every candidate's sampled loop (independent: two threads)
    std::vector<Candidate> cs;
    std::vector<char> made;
    auto t0 = Clock::now();
    auto push = [&](const std::string& method, int order, const std::function<StateSpace()>& make) {
        Candidate c;
        c.path = path;
        c.method = method;
        c.order = order;
        char ok = 1;
        try {
            c.h = to_d(make());
            c.order = static_cast<int>(c.h.nx());
        } catch (const std::exception& e) {
            c.note = std::string("failed: ") + e.what();
            c.fig.stable = false;
            c.fig.gamma = std::numeric_limits<double>::infinity();
            ok = 0;
        }
        cs.push_back(c);
        made.push_back(ok);
    };
    push("full", pr.full_order, [&] { return hfull; });
    red::Split sp;
    bool split_ok = true;
    try {
        sp = red::split_stable(hfull);
        pr.hsv = red::hankel_sv(sp.stable);
    } catch (const std::exception&) {
        split_ok = false;
    }
    try {
        pr.clhsv = red::closed_loop_hsv(hfull, g22);
    } catch (const std::exception&) {
        pr.clhsv.resize(0);
    }
    const int nu = split_ok ? static_cast<int>(sp.unstable.nx()) : 0;
    for (int r = 0; r < pr.full_order; ++r) {
        if (!closed_loop_only && split_ok && r >= nu && r - nu < sp.stable.nx()) {
            push("bt", r, [&] { return red::add(red::balanced_truncation(sp.stable, r - nu), sp.unstable); });
            push("bsp", r, [&] { return red::add(red::balanced_spa(sp.stable, r - nu), sp.unstable); });
        }
        if (pr.clhsv.size() > 0) push("clbt", r, [&] { return red::closed_loop_reduction(hfull, g22, r); });
    }
    st.reduction_s += since(t0);
    t0 = Clock::now();
    parallel_for(cs.size(), [&](size_t i) {
        if (!made[i]) return;
        Candidate& c = cs[i];
        try {
            c.fig = sd::evaluate(s, c.h, 2.0);
        } catch (const std::exception& e) {
            c.note = std::string("failed: ") + e.what();
            c.fig = failed_figures();
        }
    });
    st.verification_s += since(t0);
    out.insert(out.end(), cs.begin(), cs.end());
    return pr;
}

// Float32 error of a realization: golden input, convolution in double vs float32 recursion.
double float_error(const StateSpace& h, emit::Coeffs* out) {
    const MatrixXd l = emit::antiwindup_gain(h);
    const emit::Coeffs c = emit::round_to_float(h, l);
    const MatrixXd u = emit::golden_input(h.ts, 500, 1000);
    // the reference is the double-precision realization before rounding: this measures both the
    // coefficient rounding and the float32 arithmetic of the realization
    const MatrixXd y = emit::convolution_response(h, u);
    const MatrixXd y32 = emit::float32_recursion(c, u);
    const double peak = std::max(y.cwiseAbs().maxCoeff(), 1e-300);
    if (out) *out = c;
    return (y32 - y).cwiseAbs().maxCoeff() / peak;
}



// Writes DIR/NAME.gp; the scripts are run together by run_gnuplots.
void add_gnuplot(const std::string& dir, const std::string& name, const std::string& script,
                 std::vector<std::string>& names) {
    emit::write_file(dir + "/" + name + ".gp", script);
    names.push_back(name);
}

// One gnuplot process for all the scripts, in order, with `reset` between them (each script
// sets everything it uses, so every PNG is the one a gnuplot of its own writes: compared byte
// for byte); one process start instead of three. Messages go to DIR/impl_plots.gp.err.
void run_gnuplots(const std::string& dir, const std::vector<std::string>& names) {
    if (names.empty()) return;
    std::vector<std::string> argv{"gnuplot"};
    for (size_t i = 0; i < names.size(); ++i) {
        if (i) argv.insert(argv.end(), {"-e", "reset"});
        argv.push_back(names[i] + ".gp");
    }
    // argv in the output folder (the scripts name their files relative to it): no shell
    if (run_process(argv, dir, "", "impl_plots.gp.err") != 0)
        fail("gnuplot failed on " + printable(dir) + "/{impl_*.gp}: " + emit::read_file(dir + "/impl_plots.gp.err"));
}

// Margins of the emitted loop, one row per axis, for report.md and the loop figure's title.
std::string margins_text(const Margins& m) {
    return "GM " + (std::isfinite(m.gain_margin_db) ? g6(m.gain_margin_db) + " dB at " + g6(m.phase_crossover_rad_s) + " rad/s"
                                                    : std::string("inf (no phase crossover)")) +
           ", PM " + (std::isfinite(m.phase_margin_deg) ? g6(m.phase_margin_deg) + " deg at " + g6(m.gain_crossover_rad_s) + " rad/s"
                                                       : std::string("inf (no gain crossover)"));
}

void write_plots(const std::string& dir, const sd::DesignSpec& ds, const Candidate& chosen, const StateSpace& emitted_h,
                 const Candidate* full, const Candidate* naive, double gamma_ref, const std::array<Margins, 2>& margins) {
    const sd::LoopSpec& s = ds.loop;
    const double T = s.ts_s, wn = M_PI / T;
    std::vector<std::string> gp;
    const std::vector<double> ws = plot::log_grid(1e-2, wn, 801);
    // Bode of compensators, diagonal entries
    {
        std::vector<plot::BodeCurve> cs;
        auto add = [&](const StateSpace& h, const std::string& who, const char* style) {
            plot::BodeCurve c11{who + " H11 (x)", {}, style}, c22{who + " H22 (z)", {}, style};
            for (double w : ws) {
                const auto v = hc::transfer_at(h, std::polar(1.0, w * T));
                c11.h.push_back(v(0, 0));
                c22.h.push_back(v(1, 1));
            }
            cs.push_back(c11);
            cs.push_back(c22);
        };
        add(emitted_h, "emitted", "lw 2");
        if (full && full->h.B.cols() == 2) add(full->h, "sampled full order", "dt 2 lw 1");
        if (naive && naive->h.B.cols() == 2) add(naive->h, "continuous path (Tustin)", "dt 3 lw 1");
        plot::BodeFigure f;
        f.name = "impl_bode_compensator";
        f.title = "Compensator " + printable(ds.impl.name) + ": emitted (" + chosen.path + " " + chosen.method + ", order " +
                  std::to_string(chosen.order) + "), e -> y";
        f.magnitude = "|H| (dB re 1 m/s^2 per N)";
        f.nyquist_rad_s = wn;
        add_gnuplot(dir, f.name, plot::write_bode(dir, f, ws, cs), gp);
    }
    // the loop of each axis, broken at the compensator output (codegen/sampled/loop_margins.hpp)
    {
        const sd::SampledLoop loop(s, emitted_h);
        plot::BodeCurve lx{"L_x (x axis)", {}, "lw 2", &margins[0]}, lz{"L_z (z axis, force)", {}, "lw 2", &margins[1]};
        for (double w : ws) {
            lx.h.push_back(loop.at(0, w));
            lz.h.push_back(loop.at(1, w));
        }
        plot::BodeFigure f;
        f.name = "impl_bode_loop";
        f.title = "Sampled loop of " + printable(ds.impl.name) + " (ts " + g6(T) + " s, delay " + std::to_string(s.delay_steps) +
                  "), one axis at a time, broken at y";
        f.magnitude = "|L| (dB)";
        f.nyquist_rad_s = wn;
        add_gnuplot(dir, f.name, plot::write_bode(dir, f, ws, {lx, lz}), gp);
    }
    // sensitivities against weights (magnitude)
    {
        const StateSpace cl = sd::closed_loop_analysis(s, emitted_h);
        const StateSpace w1x = hc::bilinear_c2d(hc::tf2ss(s.w1x[0].num, s.w1x[0].den), T, s.prewarp_rad_s);
        const StateSpace w1f = hc::bilinear_c2d(hc::tf2ss(s.w1f[1].num, s.w1f[1].den), T, s.prewarp_rad_s);
        plot::BodeCurve sxx{"|S_xx,11|", {}, "lw 2"}, wx{"1/|W1x,11|", {}, "dt 2 lw 1"}, sff{"|S_ff,22|", {}, "lw 2"},
            wf{"gamma/|W1f,22|", {}, "dt 2 lw 1"};
        for (double w : ws) {
            const std::complex<double> z = std::polar(1.0, w * T);
            const auto t = hc::transfer_at(cl, z);
            const double ax = std::abs(hc::transfer_at(w1x, z)(0, 0)), af = std::abs(hc::transfer_at(w1f, z)(0, 0));
            sxx.h.push_back(std::abs(t(sd::kOutXe, sd::kInR)));
            wx.h.push_back(ax > 0 ? 1 / ax : NAN);
            sff.h.push_back(std::abs(t(sd::kOutFe + 1, sd::kInFdo + 1)));
            wf.h.push_back(af > 0 ? gamma_ref / af : NAN);
        }
        plot::BodeFigure f;
        f.name = "impl_sensitivity";
        f.title = "Sampled loop (ts " + g6(T) + " s, delay " + std::to_string(s.delay_steps) + ") with the emitted compensator";
        f.magnitude = "magnitude (dB)";
        f.phase = false;
        f.nyquist_rad_s = wn;
        add_gnuplot(dir, f.name, plot::write_bode(dir, f, ws, {sxx, wx, sff, wf}), gp);
    }
    // force step: f_s,z and torques, emitted vs naive
    {
        std::ostringstream o;
        o << "# t f_sz tau1 tau2 (emitted) f_sz tau1 tau2 (continuous path)\n";
        const MatrixXd& a = chosen.fig.step_log;
        const MatrixXd* b = (naive && naive->fig.stable) ? &naive->fig.step_log : nullptr;
        const int n = static_cast<int>(std::min<Eigen::Index>(a.cols(), static_cast<Eigen::Index>(std::lround(1.0 / T))));
        for (int k = 0; k < n; ++k) {
            o << a(0, k) << " " << a(2, k) << " " << a(3, k) << " " << a(4, k);
            if (b && k < b->cols()) o << " " << (*b)(2, k) << " " << (*b)(3, k) << " " << (*b)(4, k);
            else o << " NaN NaN NaN";
            o << "\n";
        }
        emit::write_file(dir + "/impl_force_step.dat", o.str());
        add_gnuplot(dir, "impl_force_step",
                    "set terminal pngcairo size 900,800\nset output 'impl_force_step.png'\nset multiplot layout 2,1\nset grid\n"
                    "set title 'Force step f_d,z = " + g6(chosen.fig.step_force_n) + " N in the sampled loop'\n"
                    "set ylabel 'f_s,z (N)'\nplot 'impl_force_step.dat' u 1:2 w l lw 2 t 'emitted', '' u 1:5 w l dt 2 t 'continuous path'\n"
                    "set title ''\nset xlabel 't (s)'\nset ylabel 'torque (N m)'\n"
                    "plot 'impl_force_step.dat' u 1:3 w l lw 1 t 'tau1 emitted', '' u 1:4 w l lw 1 t 'tau2 emitted', "
                    "'' u 1:6 w l dt 2 t 'tau1 continuous path', '' u 1:7 w l dt 2 t 'tau2 continuous path'\n"
                    "unset multiplot\n", gp);
    }
    run_gnuplots(dir, gp);
}

void figures_json(std::vector<std::pair<std::string, std::string>>& j, const std::string& prefix, const Candidate& c) {
    j.emplace_back(prefix + "gamma", num(c.fig.gamma));
    j.emplace_back(prefix + "max_abs_pole", num(c.fig.max_abs_pole));
    j.emplace_back(prefix + "order", std::to_string(c.order));
    j.emplace_back(prefix + "reduction_method", "\"" + c.method + "\"");
    j.emplace_back(prefix + "sff22_dc", num(c.fig.stable ? c.fig.sff(1, 1) : NAN));
    j.emplace_back(prefix + "sxx11_dc", num(c.fig.stable ? c.fig.sxx(0, 0) : NAN));
    j.emplace_back(prefix + "step_peak_torque_nm", num(c.fig.stable ? c.fig.step_peak_torque_nm : NAN));
    j.emplace_back(prefix + "step_settling_s", num(c.fig.stable ? c.fig.step_settling_s : NAN));
    j.emplace_back(prefix + "nyquist_chatter", num(c.fig.stable ? c.fig.nyquist_chatter : NAN));
    j.emplace_back(prefix + "nyquist_chatter_torque_nm", num(c.fig.stable ? c.fig.nyquist_chatter_torque_nm : NAN));
}

}  // namespace

StateSpace scaled_modal(const StateSpace& h) {
    StateSpace m = red::modal_form(h);
    const Eigen::Index n = m.nx();
    for (Eigen::Index i = 0; i < n;) {
        const Eigen::Index bs = i + 1 < n && (m.A(i, i + 1) != 0.0 || m.A(i + 1, i) != 0.0) ? 2 : 1;
        const double nb = m.B.middleRows(i, bs).norm(), nc = m.C.middleCols(i, bs).norm();
        if (nb > 0 && nc > 0 && std::isfinite(nb / nc)) {
            const double t = std::ldexp(1.0, static_cast<int>(std::lround(0.5 * std::log2(nb / nc))));
            m.B.middleRows(i, bs) /= t;
            m.C.middleCols(i, bs) *= t;
        }
        i += bs;
    }
    return m;
}

double impedance_gain(double kp, double kv, double stiffness, double zeta) {
    if (!(zeta > 0 && stiffness > 0)) fail("impedance_gain: zeta and stiffness must be > 0");
    const double wn = kv / (2 * zeta);
    return std::max(0.0, (wn * wn - kp) / stiffness);
}

Outcome run_implementation(const Inputs& in) {
    const auto t0 = std::chrono::steady_clock::now();
    Outcome oc;
    oc.spec = in.spec;
    oc.spec_sha256 = in.spec.sha256;
    const sd::DesignSpec& ds = oc.spec;
    const sd::LoopSpec& s = ds.loop;
    const sd::ImplSpec& im = ds.impl;
    emit::check_name(im.name);
    PathResult ps, pn;
    Stages st;
    if (im.kind == "constant") {
        Candidate c;
        c.path = "constant";
        c.method = "gain";
        c.order = 0;
        c.h = hc::gain(Eigen::Vector2d(im.gain[0], im.gain[1]).asDiagonal(), s.ts_s);
        const auto tv = Clock::now();
        c.fig = sd::evaluate(s, c.h, 2.0);
        st.verification_s += since(tv);
        oc.candidates.push_back(c);
    } else {
        if (in.solver) {
            auto ts0 = Clock::now();
            const StateSpace pd = sd::generalized_plant(s);
            const StateSpace pw = hc::to_wplane(pd);
            const WplaneSolution sol = in.solver(pw, 2, 2);
            oc.gamma_opt_discrete = sol.gamma_opt;
            StateSpace hd = hc::from_wplane(sol.k, s.ts_s);
            st.sampled_synthesis_s += since(ts0);
            ps = add_path("sampled", hd, ds, oc.candidates, st);
            // the same design with the torque weight rho raised 100x: it penalizes the Nyquist
            // component of the command that the force cannot see; judged with the spec's weights
            bool solved = false;
            try {
                sd::LoopSpec s2 = s;
                s2.rho *= 100.0;
                ts0 = Clock::now();
                const WplaneSolution sol2 = in.solver(hc::to_wplane(sd::generalized_plant(s2)), 2, 2);
                const StateSpace hd2 = hc::from_wplane(sol2.k, s.ts_s);
                st.sampled_synthesis_s += since(ts0);
                solved = true;
                add_path("sampled_rho100", hd2, ds, oc.candidates, st);
            } catch (const std::exception&) {
                if (!solved) st.sampled_synthesis_s += since(ts0);
            }
            // the rho x100 design at force_lowpass_backoff with a low-pass on the z force error
            // ahead of it: rolls off H where a stiffer surface's contact mode sits
            // (codegen/sampled/README.md, "Stiffness robustness"); full order and closed-loop
            // balanced reductions only (the open-loop ones of the filtered H were all unstable)
            if (!im.force_lowpass_hz.empty()) try {
                sd::LoopSpec s2 = s;
                s2.rho *= 100.0;
                double used = im.force_lowpass_backoff;
                const WplaneSolution sol3 = in.solver_at ? in.solver_at(hc::to_wplane(sd::generalized_plant(s2)), im.force_lowpass_backoff, &used)
                                                         : in.solver(hc::to_wplane(sd::generalized_plant(s2)), 2, 2);
                const StateSpace h3 = hc::from_wplane(sol3.k, s.ts_s);
                for (double fc : im.force_lowpass_hz)
                    add_path("sampled_rho100_b" + g6(used) + "_lp" + g6(fc) + "hz", sd::with_force_lowpass(h3, fc), ds,
                             oc.candidates, st, true);
            } catch (const std::exception&) {
            }
        }
        if (in.have_continuous) pn = add_path("naive", in.h_continuous, ds, oc.candidates, st);
        if (oc.candidates.empty()) fail("no design: neither a sampled-data solver nor a continuous design was given");
    }
    oc.hsv_sampled = ps.hsv;
    oc.hsv_naive = pn.hsv;
    oc.clhsv_sampled = ps.clhsv;
    oc.clhsv_naive = pn.clhsv;
    // --- the stiffness range: every stable candidate on the contact plant over the grid
    const bool ranged = im.has_stiffness_range();
    if (ranged)
        for (Candidate& c : oc.candidates) {
            if (!c.fig.stable || !c.note.empty()) continue;
            const sd::StiffnessCheck k = sd::stiffness_check(s, c.h, im.stiffness_range[0], im.stiffness_range[1], im.stiffness_grid_points);
            c.stiffness_checked = true;
            c.stiffness_stable = k.stable;
            c.stiffness_worst_max_abs_pole = k.worst_max_abs_pole;
            c.stiffness_worst_n_per_m = k.worst_stiffness;
            c.stiffness_worst_ex = k.worst_ex;
        }
    auto range_ok = [&](const Candidate& c) { return !ranged || c.stiffness_stable; };
    // --- the choice
    auto full_of = [&](const std::string& path) -> const Candidate* {
        for (const Candidate& c : oc.candidates)
            if (c.path == path && (c.method == "full" || c.method == "gain")) return &c;
        return nullptr;
    };
    double best_full = std::numeric_limits<double>::infinity();
    for (const Candidate& c : oc.candidates)
        if ((c.method == "full" || c.method == "gain") && c.fig.stable && range_ok(c)) best_full = std::min(best_full, c.fig.gamma);
    const double tol = im.reduction_tol;
    for (Candidate& c : oc.candidates) {
        const Candidate* f = full_of(c.path);
        std::string why;
        if (!c.note.empty()) why = c.note;
        else if (!c.fig.stable) why = "unstable sampled loop (max |z| " + g6(c.fig.max_abs_pole) + ")";
        else if (!range_ok(c))
            why = "unstable on the stiffness range (max |z| " + g6(c.stiffness_worst_max_abs_pole) + " at E_z = " +
                  g6(c.stiffness_worst_n_per_m) + " N/m, E_x = " + g6(c.stiffness_worst_ex) + " N/m)";
        else if (im.order >= 0 && c.order != im.order) why = "order fixed at " + std::to_string(im.order);
        else if (im.order < 0 && f && c.fig.gamma > (1 + tol) * f->fig.gamma) why = "gamma above its full order by more than reduction_tol";
        else if (im.order < 0 && !std::isfinite(best_full)) why = "no full-order candidate is stable (on the range): no reference gamma to be within reduction_tol of";
        else if (im.order < 0 && f && !std::isfinite(f->fig.gamma)) why = "its path's full order is unstable: no reference gamma to be within reduction_tol of";
        else if (im.order < 0 && c.fig.gamma > (1 + tol) * best_full) why = "gamma above the sampled-data optimum by more than reduction_tol";
        else if (c.fig.step_peak_torque_nm > std::max(im.tau_max_nm[0], im.tau_max_nm[1])) why = "force-step torque above tau_max";
        else if (c.fig.nyquist_chatter_torque_nm > im.chatter_limit * c.fig.step_peak_torque_nm) why = "Nyquist torque component above chatter_limit";
        c.admissible = why.empty();
        if (!c.admissible && c.note.empty()) c.note = why;
    }
    // preference: admissible by (order, gamma); then the other stable ones by gamma
    std::vector<int> pref, rest;
    for (int i = 0; i < static_cast<int>(oc.candidates.size()); ++i) {
        const Candidate& c = oc.candidates[i];
        if (c.admissible) pref.push_back(i);
        else if (c.fig.stable && (im.order < 0 || c.order == im.order)) rest.push_back(i);
    }
    std::sort(pref.begin(), pref.end(), [&](int x, int y) {
        const Candidate &a = oc.candidates[x], &b = oc.candidates[y];
        return a.order != b.order ? a.order < b.order : a.fig.gamma < b.fig.gamma;
    });
    // fallback tiers: torque under tau_max first, and among those the lowest order within
    // reduction_tol of the best such gamma (the Nyquist criterion relaxed); then the others by gamma
    const double tmax = std::max(im.tau_max_nm[0], im.tau_max_nm[1]);
    double best_feasible = std::numeric_limits<double>::infinity();
    for (int i : rest)
        if (oc.candidates[i].fig.step_peak_torque_nm <= tmax && range_ok(oc.candidates[i])) best_feasible = std::min(best_feasible, oc.candidates[i].fig.gamma);
    auto tier = [&](int i) {
        const Candidate& c = oc.candidates[i];
        if (!range_ok(c)) return 3;
        if (c.fig.step_peak_torque_nm > tmax) return 2;
        return c.fig.gamma <= (1 + tol) * best_feasible ? 0 : 1;
    };
    std::sort(rest.begin(), rest.end(), [&](int x, int y) {
        const Candidate &a = oc.candidates[x], &b = oc.candidates[y];
        const int ta = tier(x), tb = tier(y);
        if (ta != tb) return ta < tb;
        if (ta == 0 && a.order != b.order) return a.order < b.order;
        return a.fig.gamma < b.fig.gamma;
    });
    const size_t n_pref = pref.size();
    pref.insert(pref.end(), rest.begin(), rest.end());
    if (pref.empty()) pref.push_back(0);
    const auto tr = Clock::now();  // the realizations and the emitted numbers: verification
    const StateSpace g22 = g22_sampled(s);
    emit::Coeffs co;
    double em = std::numeric_limits<double>::infinity(), eb = em;
    int pick = -1;
    for (size_t pi = 0; pi < pref.size(); ++pi) {
        Candidate& c = oc.candidates[pref[pi]];
        if (c.h.nx() == 0) {
            co = emit::round_to_float(c.h, MatrixXd::Zero(0, 2));
            oc.realization = "gain";
            em = eb = 0;
            pick = pref[pi];
            break;
        }
        // both realizations, float32-rounded, through the same loop checks: the sampled loop
        // with the float32 numbers stable, and (stiffness range set, candidate stable on it) the
        // contact plant stable over the whole range with the float32 numbers
        const bool need_range = ranged && c.stiffness_stable;
        auto check = [&](const std::function<StateSpace()>& make) {
            RealizationCheck r;
            try {
                const StateSpace h = make();
                if (h.nx() != c.h.nx()) {
                    r.note = "order " + std::to_string(h.nx()) + " instead of " + std::to_string(c.h.nx());
                    return r;
                }
                r.err = float_error(h, &r.k);
            } catch (const std::exception& e) {
                r.note = std::string("failed: ") + e.what();
                return r;
            }
            if (!std::isfinite(r.err)) {
                r.note = "non-finite float32 error";
                return r;
            }
            // the loop checks below run in double on the float32-rounded coefficients and do
            // not see the float32 arithmetic; this bound does (cancelling modes of a
            // near-non-minimal H)
            if (!(r.err <= kMaxFloat32RelErr)) {
                r.note = "float32 recursion error " + g6(r.err) + " above " + g6(kMaxFloat32RelErr);
                return r;
            }
            r.cl_max_abs_pole = hc::spectral_radius(sd::closed_loop_analysis(s, r.k.h).A);
            if (!(r.cl_max_abs_pole < 1.0)) {
                r.note = "sampled loop unstable with the float32 numbers (max |z| " + g6(r.cl_max_abs_pole) + ")";
                return r;
            }
            if (need_range) {
                const sd::StiffnessCheck sk = sd::stiffness_check(s, r.k.h, im.stiffness_range[0], im.stiffness_range[1], im.stiffness_grid_points);
                r.stiffness_worst = sk.worst_max_abs_pole;
                r.stiffness_stable = sk.stable;
                if (!sk.stable) {
                    r.note = "unstable on the stiffness range with the float32 numbers (max |z| " + g6(sk.worst_max_abs_pole) +
                             " at E_z = " + g6(sk.worst_stiffness) + " N/m, E_x = " + g6(sk.worst_ex) + " N/m)";
                    return r;
                }
            }
            r.ok = true;
            return r;
        };
        const RealizationCheck rm = check([&] { return scaled_modal(c.h); });
        const RealizationCheck rb = check([&] {
            return hc::spectral_radius(c.h.A) < 1.0 ? red::balanced_realization(c.h) : red::closed_loop_reduction(c.h, g22, static_cast<int>(c.h.nx()));
        });
        em = rm.err;
        eb = rb.err;
        oc.modal_check = rm;
        oc.balanced_check = rb;
        if (rm.ok || rb.ok) {
            // the block-diagonal modal form (O(nx) update in the executor) unless only the
            // balanced one passes or the modal error exceeds kModalErrFactor x the balanced
            const bool use_modal = rm.ok && (!rb.ok || rm.err <= kModalErrFactor * rb.err);
            oc.realization = use_modal ? "modal" : "balanced";
            co = use_modal ? rm.k : rb.k;
            pick = pref[pi];
            break;
        }
        const double e1 = rm.err;
        const emit::Coeffs& cm = rm.k;
        c.note = "no float32-rounded realization passes the loop checks (modal: " + rm.note + "; balanced: " + rb.note + ")";
        c.admissible = false;
        if (pi + 1 == pref.size()) {  // nothing survives rounding: take the first, refused below unless force
            pick = pref[0];
            const Candidate& f = oc.candidates[pick];
            co = std::isfinite(e1) ? cm : emit::round_to_float(f.h, MatrixXd::Zero(f.h.nx(), 2));
            oc.realization = std::isfinite(e1) ? "modal" : "as designed";
        }
    }
    oc.chosen = pick;
    {
        const Candidate& c = oc.candidates[pick];
        const bool was_pref = std::find(pref.begin(), pref.begin() + static_cast<long>(n_pref), pick) != pref.begin() + static_cast<long>(n_pref);
        if (was_pref)
            oc.reason = "lowest order (" + std::to_string(c.order) + ") among candidates that are stable in the sampled loop (also after float32 rounding), within reduction_tol = " +
                        g6(tol) + " of their path's full-order gamma and of the best full-order gamma (" + g6(best_full) +
                        "), with force-step torque under tau_max and Nyquist torque component under chatter_limit = " + g6(im.chatter_limit) +
                        " of the peak; ties broken by gamma";
        else if (c.fig.stable && !range_ok(c))
            oc.reason = "no candidate keeps the loop stable on the whole stiffness range; emitting the stable candidate with the lowest gamma whose float32 realization keeps the nominal loop stable";
        else if (c.fig.stable)
            oc.reason = c.fig.step_peak_torque_nm <= tmax
                            ? "no candidate met every criterion (see the notes); relaxing the Nyquist criterion: the lowest order among stable candidates whose force-step torque stays under tau_max and whose gamma is within reduction_tol of the best such gamma (" +
                                  g6(best_feasible) + "), and whose float32 realization keeps the loop stable"
                            : "no candidate met every criterion and none keeps the force-step torque under tau_max; emitting the stable candidate with the lowest gamma whose float32 realization keeps the loop stable";
        else
            oc.reason = "no candidate has a stable sampled loop";
    }
    const Candidate& ch = oc.candidates[pick];
    // not meeting what the spec asks is an error unless the caller asked to emit anyway
    {
        const bool was_pref = std::find(pref.begin(), pref.begin() + static_cast<long>(n_pref), pick) != pref.begin() + static_cast<long>(n_pref);
        if (!was_pref && !in.force)
            fail("refusing to emit " + im.name + ": no candidate meets every criterion of the spec (" + oc.reason +
                 "); the best fallback, " + ch.path + "/" + ch.method + " order " + std::to_string(ch.order) + ": gamma " +
                 g6(ch.fig.gamma) + " against the sampled-data optimum " + g6(oc.gamma_opt_discrete) +
                 " (reduction_tol " + g6(tol) + "), force-step peak torque " + g6(ch.fig.step_peak_torque_nm) +
                 " N m (tau_max " + g6(tmax) + "), Nyquist torque " + g6(ch.fig.nyquist_chatter_torque_nm) +
                 " N m, its note: " + (ch.note.empty() ? std::string("-") : ch.note) +
                 "; every candidate is in report.md's table of the --force run; rerun with --force to emit it anyway");
    }
    oc.float_err_modal = em;
    oc.float_err_balanced = eb;
    // --- verification before writing, from the float32 numbers
    const sd::LoopFigures pre = sd::evaluate(s, co.h, 2.0);
    st.verification_s += since(tr);
    const auto te = Clock::now();
    if (!pre.stable && !in.force)
        fail("refusing to emit " + im.name + ": the sampled loop with the float32 coefficients is unstable (max |z| = " +
             g6(pre.max_abs_pole) + "); rerun with --force to emit anyway");
    emit::DesignData dd;
    dd.name = im.name;
    dd.version = in.version;
    dd.spec_path = in.spec.path;
    dd.spec_sha256 = oc.spec_sha256;
    dd.coeffs = co;
    dd.kp = s.kp;
    dd.kv = s.kv;
    dd.tau_max_nm = im.tau_max_nm;
    dd.stiffness_max_n_per_m = std::max({im.stiffness_range[1], s.stiffness(0, 0), s.stiffness(1, 1)});
    dd.delay_steps = s.delay_steps;
    oc.emitted_order = ch.h.nx() == 0 ? 0 : static_cast<int>(co.h.nx());
    const Candidate* fs = full_of("sampled");
    oc.full_order = fs ? fs->order : (full_of("naive") ? full_of("naive")->order : 0);
    dd.banner = {"design: " + im.name + ", kind " + im.kind + ", path " + ch.path + ", method " + ch.method + ", order " +
                     std::to_string(oc.emitted_order) + " (full " + std::to_string(oc.full_order) + "), realization " + oc.realization,
                 "ts " + g6(s.ts_s) + " s, delay " + std::to_string(s.delay_steps) + " step(s)",
                 "gamma: continuous opt " + (in.have_continuous ? g6(in.gamma_opt_continuous) : std::string("n/a")) +
                     ", sampled-data opt " + (oc.gamma_opt_discrete > 0 ? g6(oc.gamma_opt_discrete) : std::string("n/a")) +
                     ", emitted (float32 in the sampled loop) " + g6(pre.gamma),
                 "sampled loop: max |z| " + g6(pre.max_abs_pole) + ", S_ff,22(1) " + g6(pre.sff(1, 1)) + ", S_xx,11(1) " + g6(pre.sxx(0, 0))};
    emit::write_compensator(in.out_dir, dd);
    const emit::Coeffs back = emit::read_compensator(in.out_dir + "/compensator.c", im.name);
    if (back.h.A != co.h.A || back.h.B != co.h.B || back.h.C != co.h.C || back.h.D != co.h.D || back.l != co.l)
        fail("re-read coefficients of " + in.out_dir + "/compensator.c differ from those written");
    // back.h is bit for bit co.h (checked above) and evaluate is a function of its inputs: the
    // figures of the re-read numbers are pre's
    oc.emitted = pre;
    if (ranged && oc.emitted.stable)
        oc.emitted_stiffness = sd::stiffness_check(s, back.h, im.stiffness_range[0], im.stiffness_range[1], im.stiffness_grid_points);
    const emit::GoldenStats gs = emit::write_golden(in.out_dir, dd);
    oc.golden_rel_err = gs.rel_err;
    oc.golden_snr_db = gs.snr_db;
    oc.golden_tol_rel = gs.tol_rel;
    oc.golden_tol_snr_db = gs.tol_snr_db;
    if (oc.emitted.stable) {
        emit::DcSens dc{oc.emitted.sff, oc.emitted.sfx, oc.emitted.sxx, oc.emitted.sxf, s.ts_s, s.delay_steps};
        emit::write_sampled_dc(in.out_dir, im.name, dc);
    }
    // --- naive reference: its path's own choice (lowest order within tol of its full order)
    const Candidate* nv = nullptr;
    if (const Candidate* nf = full_of("naive")) {
        for (const Candidate& c : oc.candidates)
            if (c.path == "naive" && c.fig.stable && c.fig.gamma <= (1 + tol) * nf->fig.gamma && (!nv || c.order < nv->order))
                nv = &c;
        if (!nv) nv = nf;
    }
    Candidate em_c = ch;
    em_c.fig = oc.emitted;
    em_c.order = oc.emitted_order;
    st.emission_s += since(te);
    const auto tp = Clock::now();
    if (oc.emitted.stable) {
        oc.emitted_margins = sd::sampled_loop_margins(s, back.h);
        oc.have_margins = true;
    }
    if (oc.emitted.stable)
        write_plots(in.out_dir, ds, em_c, back.h, fs, nv, oc.emitted.gamma, oc.emitted_margins);
    st.plots_s += since(tp);
    oc.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    oc.stage_s = {{"sampled_synthesis_s", st.sampled_synthesis_s}, {"reduction_s", st.reduction_s},
                  {"verification_s", st.verification_s}, {"emission_s", st.emission_s}, {"plots_s", st.plots_s}};
    // --- report fields
    auto& j = oc.json;
    j.emplace_back("ts_s", num(s.ts_s));
    j.emplace_back("delay_steps", std::to_string(s.delay_steps));
    j.emplace_back("compensator_kind", "\"" + im.kind + "\"");
    j.emplace_back("gamma_opt_discrete", oc.gamma_opt_discrete > 0 ? num(oc.gamma_opt_discrete) : "null");
    j.emplace_back("gamma_emitted", num(oc.emitted.gamma));
    j.emplace_back("emitted_max_abs_pole", num(oc.emitted.max_abs_pole));
    j.emplace_back("emitted_closed_loop_stable", oc.emitted.stable ? "true" : "false");
    j.emplace_back("emitted_order", std::to_string(oc.emitted_order));
    j.emplace_back("full_order", std::to_string(oc.full_order));
    j.emplace_back("emitted_path", "\"" + ch.path + "\"");
    j.emplace_back("reduction_method", "\"" + ch.method + "\"");
    j.emplace_back("realization", "\"" + oc.realization + "\"");
    j.emplace_back("float32_rel_err_modal", num(em));
    j.emplace_back("float32_rel_err_balanced", num(eb));
    auto rc_json = [&](const RealizationCheck& r) {
        return "{\"float32_rel_err\": " + num(r.err) + ", \"closed_loop_max_abs_pole\": " + num(r.cl_max_abs_pole) +
               ", \"stiffness_worst_max_abs_pole\": " + num(r.stiffness_worst) + ", \"passes_loop_checks\": " +
               (r.ok ? "true" : "false") + ", \"note\": \"" + r.note + "\"}";
    };
    if (oc.realization == "modal" || oc.realization == "balanced") {
        j.emplace_back("realization_modal", rc_json(oc.modal_check));
        j.emplace_back("realization_balanced", rc_json(oc.balanced_check));
    }
    j.emplace_back("sff22_dc_emitted", num(oc.emitted.stable ? oc.emitted.sff(1, 1) : NAN));
    j.emplace_back("sxx11_dc_emitted", num(oc.emitted.stable ? oc.emitted.sxx(0, 0) : NAN));
    j.emplace_back("sff_dc_emitted", mat_json(oc.emitted.sff));
    j.emplace_back("sfx_dc_emitted", mat_json(oc.emitted.sfx));
    j.emplace_back("step_force_n", num(oc.emitted.step_force_n));
    j.emplace_back("step_peak_torque_nm", num(oc.emitted.stable ? oc.emitted.step_peak_torque_nm : NAN));
    j.emplace_back("step_settling_s", num(oc.emitted.stable ? oc.emitted.step_settling_s : NAN));
    j.emplace_back("nyquist_chatter", num(oc.emitted.stable ? oc.emitted.nyquist_chatter : NAN));
    j.emplace_back("nyquist_chatter_torque_nm", num(oc.emitted.stable ? oc.emitted.nyquist_chatter_torque_nm : NAN));
    if (ranged) {
        const sd::StiffnessCheck& k = oc.emitted_stiffness;
        std::string ks = "[", a0 = "[", a1 = "[";
        for (size_t i = 0; i < k.x_free.size(); ++i) {
            ks += std::string(i ? ", " : "") + num(k.x_free[i].stiffness_n_per_m);
            a0 += std::string(i ? ", " : "") + num(k.x_free[i].max_abs_pole);
            a1 += std::string(i ? ", " : "") + num(k.x_spec[i].max_abs_pole);
        }
        j.emplace_back("stiffness_range_n_per_m", "[" + num(im.stiffness_range[0]) + ", " + num(im.stiffness_range[1]) + "]");
        j.emplace_back("stiffness_grid_n_per_m", ks + "]");
        j.emplace_back("emitted_stiffness_max_abs_pole_x_free", a0 + "]");
        j.emplace_back("emitted_stiffness_max_abs_pole_x_spec", a1 + "]");
        j.emplace_back("emitted_stiffness_stable", oc.emitted.stable && k.stable ? "true" : "false");
        j.emplace_back("emitted_stiffness_worst_max_abs_pole", num(k.worst_max_abs_pole));
    }
    if (oc.have_margins)
        for (int a = 0; a < 2; ++a) {
            const Margins& m = oc.emitted_margins[static_cast<size_t>(a)];
            const std::string p = a ? "loop_z_" : "loop_x_";
            j.emplace_back(p + "gain_margin_db", num(m.gain_margin_db));
            j.emplace_back(p + "phase_crossover_rad_s", num(m.phase_crossover_rad_s));
            j.emplace_back(p + "phase_margin_deg", num(m.phase_margin_deg));
            j.emplace_back(p + "gain_crossover_rad_s", num(m.gain_crossover_rad_s));
        }
    j.emplace_back("golden_rel_err", num(gs.rel_err));
    j.emplace_back("golden_snr_db", num(gs.snr_db));
    j.emplace_back("hsv_sampled", vec_json(ps.hsv));
    j.emplace_back("closed_loop_hsv_sampled", vec_json(ps.clhsv));
    j.emplace_back("hsv_naive", vec_json(pn.hsv));
    j.emplace_back("closed_loop_hsv_naive", vec_json(pn.clhsv));
    if (nv) figures_json(j, "naive_", *nv);
    if (fs) figures_json(j, "sampled_full_", *fs);
    {
        std::string a = "[";
        for (size_t i = 0; i < oc.candidates.size(); ++i) {
            const Candidate& c = oc.candidates[i];
            a += std::string(i ? ", " : "") + "{\"path\": \"" + c.path + "\", \"method\": \"" + c.method + "\", \"order\": " +
                 std::to_string(c.order) + ", \"stable\": " + (c.fig.stable ? "true" : "false") + ", \"max_abs_pole\": " +
                 num(c.fig.max_abs_pole) + ", \"gamma\": " + num(c.fig.gamma) + ", \"sff22_dc\": " +
                 num(c.fig.stable ? c.fig.sff(1, 1) : NAN) + ", \"sxx11_dc\": " + num(c.fig.stable ? c.fig.sxx(0, 0) : NAN) +
                 ", \"step_peak_torque_nm\": " + num(c.fig.stable ? c.fig.step_peak_torque_nm : NAN) +
                 ", \"step_settling_s\": " + num(c.fig.stable ? c.fig.step_settling_s : NAN) +
                 ", \"nyquist_chatter\": " + num(c.fig.stable ? c.fig.nyquist_chatter : NAN) +
                 ", \"nyquist_chatter_torque_nm\": " + num(c.fig.stable ? c.fig.nyquist_chatter_torque_nm : NAN) +
                 (c.stiffness_checked ? ", \"stiffness_worst_max_abs_pole\": " + num(c.stiffness_worst_max_abs_pole) : std::string()) +
                 ", \"admissible\": " + (c.admissible ? "true" : "false") + ", \"chosen\": " +
                 (static_cast<int>(i) == pick ? "true" : "false") + "}";
        }
        j.emplace_back("candidates", a + "]");
    }
    j.emplace_back("implementation_s", num(oc.time_s));
    // --- report section
    std::ostringstream md;
    md << "## Implementation: the sampled loop (ts = " << g6(s.ts_s) << " s, delay " << s.delay_steps << " step(s))\n\n";
    md << "| | gamma (weighted norm) | max abs pole | order | S_ff,22(DC) | S_xx,11(DC) | step peak torque (N m) | settling (s) | Nyquist chatter (m/s^2) | Nyquist torque (N m) |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|\n";
    if (in.have_continuous) md << "| continuous optimum (s-plane, synthesis) | " << g6(in.gamma_opt_continuous) << " | | | | | | | | |\n";
    if (oc.gamma_opt_discrete > 0) md << "| sampled-data optimum (gamma_opt_discrete) | " << g6(oc.gamma_opt_discrete) << " | | | | | | | | |\n";
    auto row = [&](const std::string& label, const sd::LoopFigures& f, int order) {
        md << "| " << label << " | " << g6(f.gamma) << " | " << g6(f.max_abs_pole) << " | " << order << " | "
           << (f.stable ? g6(f.sff(1, 1)) : "-") << " | " << (f.stable ? g6(f.sxx(0, 0)) : "-") << " | "
           << (f.stable ? g6(f.step_peak_torque_nm) : "-") << " | " << (f.stable ? g6(f.step_settling_s) : "-") << " | "
           << (f.stable ? g6(f.nyquist_chatter) : "-") << " | " << (f.stable ? g6(f.nyquist_chatter_torque_nm) : "-") << " |\n";
    };
    row("**emitted** (float32, re-read): " + ch.path + " " + ch.method, oc.emitted, oc.emitted_order);
    if (fs) row("sampled-data design, full order", fs->fig, fs->order);
    if (const Candidate* nf = full_of("naive")) row("continuous path, full order, Tustin", nf->fig, nf->order);
    if (nv && nv != full_of("naive")) row("continuous path, its own reduction (naive_*)", nv->fig, nv->order);
    md << "\n**Emitted:** " << ch.path << " / " << ch.method << " / order " << oc.emitted_order << ", realization "
       << oc.realization << " (float32 relative error: modal " << g6(em) << ", balanced " << g6(eb)
       << "). Why: " << oc.reason << ".\n\n";
    if (oc.realization == "modal" || oc.realization == "balanced") {
        md << "**Realization** (the emitted candidate, float32 numbers, the same loop checks for both):\n\n"
              "| realization | executor update | float32 rel. error | sampled loop max abs z | stiffness range worst max abs z | passes |\n"
              "|---|---|---|---|---|---|\n";
        auto rrow = [&](const char* name, const char* cost, const RealizationCheck& r) {
            md << "| " << name << " | " << cost << " | " << g6(r.err) << " | " << g6(r.cl_max_abs_pole) << " | "
               << (std::isfinite(r.stiffness_worst) ? g6(r.stiffness_worst) : std::string("-")) << " | "
               << (r.ok ? std::string("yes") : "no: " + r.note) << " |\n";
        };
        rrow("modal (1x1/2x2 blocks, power-of-2 scaled B/C)", "O(nx): block-diagonal A", oc.modal_check);
        rrow("balanced", "O(nx^2): dense A", oc.balanced_check);
        md << "\nRule: a realization passes when its float32 error is at most " << g6(kMaxFloat32RelErr)
           << " and both loop checks hold with its float32 numbers; the modal form is emitted when it passes and its error is at most "
           << g6(kModalErrFactor) << "x the balanced one's (the factor the golden-vector tolerance allows), else the balanced one if it passes.\n\n";
    }
    if (ranged) {
        const sd::StiffnessCheck& k = oc.emitted_stiffness;
        md << "**Stiffness range** " << g6(im.stiffness_range[0]) << " ... " << g6(im.stiffness_range[1])
           << " N/m: the emitted float32 compensator in the contact plant (the contact force acting on the arm between "
              "samples, its J^T f_s cancellation delayed with the torque; codegen/sampled/contact_plant.hpp), max |z| of "
              "the closed loop per surface stiffness E_z, with the x axis free (E_x = 0, the HIL's frictionless surface) "
              "and with E_x = "
           << g6(s.stiffness(0, 0)) << " N/m (eq 24). Stable on the whole range: " << (k.stable ? "yes" : "**no**")
           << "; worst max |z| " << g6(k.worst_max_abs_pole) << " (margin " << g6(1.0 - k.worst_max_abs_pole)
           << ") at E_z = " << g6(k.worst_stiffness) << " N/m.\n\n| E_z (N/m) | max abs z, E_x = 0 | max abs z, E_x = "
           << g6(s.stiffness(0, 0)) << " | S_ff,22(1), E_x = 0 |\n|---|---|---|---|\n";
        for (size_t i = 0; i < k.x_free.size(); ++i)
            md << "| " << g6(k.x_free[i].stiffness_n_per_m) << " | " << g6(k.x_free[i].max_abs_pole) << " | "
               << g6(k.x_spec[i].max_abs_pole) << " | " << (k.x_free[i].stable ? g6(k.x_free[i].sff22_dc) : "-") << " |\n";
        md << "\n";
    }
    auto hsv_md = [&](const char* label, const VectorXd& v) {
        if (v.size() == 0) return;
        md << "- " << label << ":";
        for (Eigen::Index i = 0; i < v.size(); ++i) md << " " << g6(v(i));
        md << "\n";
    };
    md << "Hankel singular values (kept: the first emitted_order of the method used):\n\n";
    hsv_md("sampled-data H_d, open loop (stable part)", ps.hsv);
    hsv_md("sampled-data H_d, closed-loop weighted", ps.clhsv);
    hsv_md("continuous H, open loop (stable part)", pn.hsv);
    hsv_md("continuous H, closed-loop weighted", pn.clhsv);
    md << "\nAll candidates, each measured in the sampled loop (" << oc.candidates.size() << "):\n\n";
    md << "| path | method | order | stable | max abs pole | gamma | S_ff,22(DC) | S_xx,11(DC) | peak torque | settling | Nyquist chatter | Nyquist torque | admissible / note |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < oc.candidates.size(); ++i) {
        const Candidate& c = oc.candidates[i];
        const auto& f = c.fig;
        md << "| " << c.path << " | " << c.method << " | " << c.order << " | " << (f.stable ? "yes" : "no") << " | "
           << g6(f.max_abs_pole) << " | " << g6(f.gamma) << " | " << (f.stable ? g6(f.sff(1, 1)) : "-") << " | "
           << (f.stable ? g6(f.sxx(0, 0)) : "-") << " | " << (f.stable ? g6(f.step_peak_torque_nm) : "-") << " | "
           << (f.stable ? g6(f.step_settling_s) : "-") << " | " << (f.stable ? g6(f.nyquist_chatter) : "-") << " | "
           << (f.stable ? g6(f.nyquist_chatter_torque_nm) : "-") << " | "
           << (static_cast<int>(i) == pick ? "**chosen**" : (c.admissible ? "admissible" : c.note)) << " |\n";
    }
    md << "\nGolden vectors: float32 recursion vs double convolution, max relative error " << g6(gs.rel_err) << ", SNR "
       << g6(gs.snr_db) << " dB (recommended tolerance " << g6(gs.tol_rel) << ", " << g6(gs.tol_snr_db) << " dB).\n\n";
    if (oc.have_margins)
        md << "**Margins** of the sampled loop with the emitted numbers, one axis at a time (broken at the compensator "
              "output y, the other axis closed; codegen/sampled/loop_margins.hpp): x: "
           << margins_text(oc.emitted_margins[0]) << "; z: " << margins_text(oc.emitted_margins[1]) << ".\n\n";
    if (oc.emitted.stable)
        md << "![compensator Bode](impl_bode_compensator.png)\n\n![sampled loop Bode with margins](impl_bode_loop.png)\n\n"
              "![sampled-loop sensitivities](impl_sensitivity.png)\n\n"
              "![force step](impl_force_step.png)\n\n";
    md << "Implementation stages took " << g6(oc.time_s) << " s.\n";
    oc.markdown = md.str();
    return oc;
}

}  // namespace hc::impl
