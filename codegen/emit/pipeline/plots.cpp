// plots.cpp: see plots.hpp.
#include "codegen/emit/pipeline/plots.hpp"


#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>

#include "codegen/emit/bode_plot.hpp"
#include "codegen/emit/pipeline/parallel.hpp"
#include "codegen/emit/pipeline/text.hpp"
#include "codegen/lib/spawn.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/loop_margins.hpp"

namespace hc::impl {

using Eigen::MatrixXd;

namespace {

constexpr const char* kFile = "codegen/emit/pipeline/plots.cpp";

// Writes DIR/NAME.gp; the scripts are run together by run_gnuplots.
void add_gnuplot(const std::string& dir, const std::string& name, const std::string& script,
                 std::vector<std::string>& names) {
    emit::write_file(dir + "/" + name + ".gp", script);
    names.push_back(name);
}

// Two gnuplot processes on two threads (parallel.hpp), each for half of the scripts in order with `reset`
// between them (each script sets everything it uses, so every PNG is the one a gnuplot of its
// own writes: compared byte for byte); messages go to DIR/impl_plots_<k>.gp.err.
void run_gnuplots(const std::string& dir, const std::vector<std::string>& names) {
    if (names.empty()) return;
    const size_t half = (names.size() + 1) / 2;
    const std::vector<std::vector<std::string>> parts{{names.begin(), names.begin() + static_cast<long>(half)},
                                                      {names.begin() + static_cast<long>(half), names.end()}};
    int rc[2] = {0, 0};
    parallel_for(2, [&](size_t k) {  // parallel.hpp
        if (parts[k].empty()) return;
        std::vector<std::string> argv{"gnuplot"};
        for (size_t i = 0; i < parts[k].size(); ++i) {
            if (i) argv.insert(argv.end(), {"-e", "reset"});
            argv.push_back(parts[k][i] + ".gp");
        }
        // argv in the output folder (the scripts name their files relative to it): no shell
        rc[k] = run_process(argv, dir, "", "impl_plots_" + std::to_string(k + 1) + ".gp.err");
    });
    for (size_t k = 0; k < 2; ++k) {
        if (rc[k] != 0)
            fail_in(kFile, "gnuplot failed on " + printable(dir) + "/{impl_*.gp}: " +
                               emit::read_file(dir + "/impl_plots_" + std::to_string(k + 1) + ".gp.err"));
    }
}

// What every figure reads: the design, the emitted numbers and the reference rows.
struct PlotInput {
    const std::string& dir;
    const Inputs& in;
    const Candidate& chosen;
    const StateSpace& emitted_h;
    const Candidate *full, *naive;
    double gamma_ref;
    const std::vector<Margins>& margins;  // per axis
    std::vector<double> ws;  // the frequency grid (rad/s)
};

// Bode of compensators, diagonal entries
void compensator_bode(const PlotInput& p, std::vector<std::string>& gp) {
    const sd::LoopSpec& s = p.in.loop;
    const double T = s.ts_s, wn = M_PI / T;
    const std::vector<double>& ws = p.ws;
    std::vector<plot::BodeCurve> cs;
    const int m = s.axes();
    auto add = [&](const StateSpace& h, const std::string& who, const char* style) {
        std::vector<plot::BodeCurve> ci;  // the diagonal entries H_ii, one per axis
        for (int i = 0; i < m; ++i) {
            const std::string ii = std::to_string(i + 1);
            ci.push_back({who + " H" + ii + ii + " (" + s.axis_names[static_cast<size_t>(i)] + ")", {}, style});
        }
        for (double w : ws) {
            const auto v = hc::transfer_at(h, std::polar(1.0, w * T));
            for (int i = 0; i < m; ++i) ci[static_cast<size_t>(i)].h.push_back(v(i, i));
        }
        for (const plot::BodeCurve& c : ci) cs.push_back(c);
    };
    add(p.emitted_h, "emitted", "lw 2");
    if (p.full && p.full->h.B.cols() == m) add(p.full->h, "sampled full order", "dt 2 lw 1");
    if (p.naive && p.naive->h.B.cols() == m) add(p.naive->h, "continuous path (Tustin)", "dt 3 lw 1");
    plot::BodeFigure f;
    f.name = "impl_bode_compensator";
    f.title = "Compensator " + printable(p.in.spec.name) + ": emitted (" + p.chosen.path + " " + p.chosen.method + ", order " +
              std::to_string(p.chosen.order) + "), e -> y";
    f.magnitude = "|H| (dB re 1 m/s^2 per N)";
    f.nyquist_rad_s = wn;
    add_gnuplot(p.dir, f.name, plot::write_bode(p.dir, f, ws, cs), gp);
}

// the loop of each axis, broken at the compensator output (codegen/sampled/loop_margins.hpp)
void loop_bode(const PlotInput& p, std::vector<std::string>& gp) {
    const sd::LoopSpec& s = p.in.loop;
    const double T = s.ts_s, wn = M_PI / T;
    const std::vector<double>& ws = p.ws;
    const sd::SampledLoop loop(s, p.emitted_h);
    const std::vector<int> fa = sd::force_axes(s);
    std::vector<plot::BodeCurve> ls;  // L_i per axis: "L_x (x axis)", "L_z (z axis, force)"
    for (int i = 0; i < s.axes(); ++i) {
        const std::string& a = s.axis_names[static_cast<size_t>(i)];
        const bool force = std::find(fa.begin(), fa.end(), i) != fa.end();
        ls.push_back({"L_" + a + " (" + a + " axis" + (force ? ", force" : "") + ")", {}, "lw 2", &p.margins[static_cast<size_t>(i)]});
    }
    for (double w : ws)
        for (int i = 0; i < s.axes(); ++i) ls[static_cast<size_t>(i)].h.push_back(loop.at(i, w));
    plot::BodeFigure f;
    f.name = "impl_bode_loop";
    f.title = "Sampled loop of " + printable(p.in.spec.name) + " (ts " + g6(T) + " s, delay " + std::to_string(s.delay_steps) +
              "), one axis at a time, broken at y";
    f.magnitude = "|L| (dB)";
    f.nyquist_rad_s = wn;
    add_gnuplot(p.dir, f.name, plot::write_bode(p.dir, f, ws, ls), gp);
}

// sensitivities against weights (magnitude)
void sensitivity_figure(const PlotInput& p, std::vector<std::string>& gp) {
    const sd::LoopSpec& s = p.in.loop;
    const double T = s.ts_s, wn = M_PI / T;
    const std::vector<double>& ws = p.ws;
    const StateSpace cl = sd::closed_loop_analysis(s, p.emitted_h);
    const int m = s.axes(), sa = sd::step_axis(s);  // S_xx of the first axis, S_ff of the step axis
    const std::string ff = std::to_string(sa + 1) + std::to_string(sa + 1);
    // the diagonal entries W1x,11 and W1f,kk (of a full weight too: the curve then is that entry's)
    const StateSpace w1x = hc::bilinear_c2d(hc::tf2ss(s.w1x(0, 0).num, s.w1x(0, 0).den), T, s.prewarp_rad_s);
    const StateSpace w1f = hc::bilinear_c2d(hc::tf2ss(s.w1f(sa, sa).num, s.w1f(sa, sa).den), T, s.prewarp_rad_s);
    plot::BodeCurve sxx{"|S_xx,11|", {}, "lw 2"}, wx{"1/|W1x,11|", {}, "dt 2 lw 1"}, sff{"|S_ff," + ff + "|", {}, "lw 2"},
        wf{"gamma/|W1f," + ff + "|", {}, "dt 2 lw 1"};
    for (double w : ws) {
        const std::complex<double> z = std::polar(1.0, w * T);
        const auto t = hc::transfer_at(cl, z);
        const double ax = std::abs(hc::transfer_at(w1x, z)(0, 0)), af = std::abs(hc::transfer_at(w1f, z)(0, 0));
        sxx.h.push_back(std::abs(t(sd::out_xe(m), sd::in_r(m))));
        wx.h.push_back(ax > 0 ? 1 / ax : NAN);
        sff.h.push_back(std::abs(t(sd::out_fe(m) + sa, sd::in_fdo(m) + sa)));
        wf.h.push_back(af > 0 ? p.gamma_ref / af : NAN);
    }
    plot::BodeFigure f;
    f.name = "impl_sensitivity";
    f.title = "Sampled loop (ts " + g6(T) + " s, delay " + std::to_string(s.delay_steps) + ") with the emitted compensator";
    f.magnitude = "magnitude (dB)";
    f.phase = false;
    f.nyquist_rad_s = wn;
    add_gnuplot(p.dir, f.name, plot::write_bode(p.dir, f, ws, {sxx, wx, sff, wf}), gp);
}

// force step: f_s,z and torques, emitted vs naive
void force_step_figure(const PlotInput& p, std::vector<std::string>& gp) {
    const sd::LoopSpec& s = p.in.loop;
    const double T = s.ts_s;
    // columns: t, f_s of the step axis, tau per joint (emitted), the same two of the continuous path
    const int m = s.axes(), fs = sd::LoopFigures::log_fs(sd::step_axis(s));
    const std::string z = s.axis_names[static_cast<size_t>(sd::step_axis(s))];
    std::string taus;
    for (int j = 0; j < m; ++j) taus += " tau" + std::to_string(j + 1);
    std::ostringstream o;
    o << "# t f_s" << z << taus << " (emitted) f_s" << z << taus << " (continuous path)\n";
    const MatrixXd& a = p.chosen.fig.step_log;
    const MatrixXd* b = (p.naive && p.naive->fig.stable) ? &p.naive->fig.step_log : nullptr;
    const int n = static_cast<int>(std::min<Eigen::Index>(a.cols(), static_cast<Eigen::Index>(std::lround(1.0 / T))));
    for (int k = 0; k < n; ++k) {
        o << a(0, k) << " " << a(fs, k);
        for (int j = 0; j < m; ++j) o << " " << a(sd::LoopFigures::log_tau(m, j), k);
        if (b && k < b->cols()) {
            o << " " << (*b)(fs, k);
            for (int j = 0; j < m; ++j) o << " " << (*b)(sd::LoopFigures::log_tau(m, j), k);
        } else {
            for (int j = 0; j <= m; ++j) o << " NaN";
        }
        o << "\n";
    }
    std::string tau_plot;  // emitted columns 3 .. 2 + m, continuous path 4 + m .. 3 + 2m
    for (int j = 0; j < m; ++j)
        tau_plot += std::string(j ? ", '' u 1:" : "'impl_force_step.dat' u 1:") + std::to_string(3 + j) + " w l lw 1 t 'tau" +
                    std::to_string(j + 1) + " emitted'";
    for (int j = 0; j < m; ++j)
        tau_plot += ", '' u 1:" + std::to_string(4 + m + j) + " w l dt 2 t 'tau" + std::to_string(j + 1) + " continuous path'";
    emit::write_file(p.dir + "/impl_force_step.dat", o.str());
    add_gnuplot(p.dir, "impl_force_step",
                "set terminal pngcairo size 900,800\nset output 'impl_force_step.png'\nset multiplot layout 2,1\nset grid\n"
                "set title 'Force step f_d," + z + " = " + g6(p.chosen.fig.step_force_n) + " N in the sampled loop'\n"
                "set ylabel 'f_s," + z + " (N)'\nplot 'impl_force_step.dat' u 1:2 w l lw 2 t 'emitted', '' u 1:" + std::to_string(3 + m) +
                    " w l dt 2 t 'continuous path'\n"
                "set title ''\nset xlabel 't (s)'\nset ylabel 'torque (N m)'\n"
                "plot " + tau_plot + "\n"
                "unset multiplot\n", gp);
}

}  // namespace

void write_plots(const std::string& dir, const Inputs& in, const Candidate& chosen, const StateSpace& emitted_h,
                 const Candidate* full, const Candidate* naive, double gamma_ref, const std::vector<Margins>& margins) {
    const PlotInput p{dir, in, chosen, emitted_h, full, naive, gamma_ref, margins, plot::log_grid(1e-2, M_PI / in.loop.ts_s, 801)};
    std::vector<std::string> gp;
    compensator_bode(p, gp);
    loop_bode(p, gp);
    sensitivity_figure(p, gp);
    force_step_figure(p, gp);
    run_gnuplots(dir, gp);
}

}  // namespace hc::impl
