// plots.cpp: see plots.hpp.
#include "codegen/emit/pipeline/plots.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>

#include "codegen/emit/bode_plot.hpp"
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
        fail_in(kFile, "gnuplot failed on " + printable(dir) + "/{impl_*.gp}: " + emit::read_file(dir + "/impl_plots.gp.err"));
}

// What every figure reads: the design, the emitted numbers and the reference rows.
struct PlotInput {
    const std::string& dir;
    const Inputs& in;
    const Candidate& chosen;
    const StateSpace& emitted_h;
    const Candidate *full, *naive;
    double gamma_ref;
    const std::array<Margins, 2>& margins;
    std::vector<double> ws;  // the frequency grid (rad/s)
};

// Bode of compensators, diagonal entries
void compensator_bode(const PlotInput& p, std::vector<std::string>& gp) {
    const sd::LoopSpec& s = p.in.loop;
    const double T = s.ts_s, wn = M_PI / T;
    const std::vector<double>& ws = p.ws;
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
    add(p.emitted_h, "emitted", "lw 2");
    if (p.full && p.full->h.B.cols() == 2) add(p.full->h, "sampled full order", "dt 2 lw 1");
    if (p.naive && p.naive->h.B.cols() == 2) add(p.naive->h, "continuous path (Tustin)", "dt 3 lw 1");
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
    plot::BodeCurve lx{"L_x (x axis)", {}, "lw 2", &p.margins[0]}, lz{"L_z (z axis, force)", {}, "lw 2", &p.margins[1]};
    for (double w : ws) {
        lx.h.push_back(loop.at(0, w));
        lz.h.push_back(loop.at(1, w));
    }
    plot::BodeFigure f;
    f.name = "impl_bode_loop";
    f.title = "Sampled loop of " + printable(p.in.spec.name) + " (ts " + g6(T) + " s, delay " + std::to_string(s.delay_steps) +
              "), one axis at a time, broken at y";
    f.magnitude = "|L| (dB)";
    f.nyquist_rad_s = wn;
    add_gnuplot(p.dir, f.name, plot::write_bode(p.dir, f, ws, {lx, lz}), gp);
}

// sensitivities against weights (magnitude)
void sensitivity_figure(const PlotInput& p, std::vector<std::string>& gp) {
    const sd::LoopSpec& s = p.in.loop;
    const double T = s.ts_s, wn = M_PI / T;
    const std::vector<double>& ws = p.ws;
    const StateSpace cl = sd::closed_loop_analysis(s, p.emitted_h);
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
    std::ostringstream o;
    o << "# t f_sz tau1 tau2 (emitted) f_sz tau1 tau2 (continuous path)\n";
    const MatrixXd& a = p.chosen.fig.step_log;
    const MatrixXd* b = (p.naive && p.naive->fig.stable) ? &p.naive->fig.step_log : nullptr;
    const int n = static_cast<int>(std::min<Eigen::Index>(a.cols(), static_cast<Eigen::Index>(std::lround(1.0 / T))));
    for (int k = 0; k < n; ++k) {
        o << a(0, k) << " " << a(2, k) << " " << a(3, k) << " " << a(4, k);
        if (b && k < b->cols()) o << " " << (*b)(2, k) << " " << (*b)(3, k) << " " << (*b)(4, k);
        else o << " NaN NaN NaN";
        o << "\n";
    }
    emit::write_file(p.dir + "/impl_force_step.dat", o.str());
    add_gnuplot(p.dir, "impl_force_step",
                "set terminal pngcairo size 900,800\nset output 'impl_force_step.png'\nset multiplot layout 2,1\nset grid\n"
                "set title 'Force step f_d,z = " + g6(p.chosen.fig.step_force_n) + " N in the sampled loop'\n"
                "set ylabel 'f_s,z (N)'\nplot 'impl_force_step.dat' u 1:2 w l lw 2 t 'emitted', '' u 1:5 w l dt 2 t 'continuous path'\n"
                "set title ''\nset xlabel 't (s)'\nset ylabel 'torque (N m)'\n"
                "plot 'impl_force_step.dat' u 1:3 w l lw 1 t 'tau1 emitted', '' u 1:4 w l lw 1 t 'tau2 emitted', "
                "'' u 1:6 w l dt 2 t 'tau1 continuous path', '' u 1:7 w l dt 2 t 'tau2 continuous path'\n"
                "unset multiplot\n", gp);
}

}  // namespace

void write_plots(const std::string& dir, const Inputs& in, const Candidate& chosen, const StateSpace& emitted_h,
                 const Candidate* full, const Candidate* naive, double gamma_ref, const std::array<Margins, 2>& margins) {
    const PlotInput p{dir, in, chosen, emitted_h, full, naive, gamma_ref, margins, plot::log_grid(1e-2, M_PI / in.loop.ts_s, 801)};
    std::vector<std::string> gp;
    compensator_bode(p, gp);
    loop_bode(p, gp);
    sensitivity_figure(p, gp);
    force_step_figure(p, gp);
    run_gnuplots(dir, gp);
}

}  // namespace hc::impl
