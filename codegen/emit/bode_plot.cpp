// bode_plot.cpp: see bode_plot.hpp.
#include "codegen/emit/bode_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "codegen/emit/emit.hpp"

namespace hc::plot {

namespace {

std::string g(double v, const char* f = "%.6g") {
    if (!std::isfinite(v)) return "NaN";
    char b[48];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

std::string quoted(std::string s) {
    for (char& c : s)
        if (c == '\'') c = ' ';
    return "'" + s + "'";
}

// Phase in degrees, unwrapped along the grid (jumps over 180 deg taken as wraps).
std::vector<double> unwrapped_deg(const std::vector<std::complex<double>>& h) {
    std::vector<double> p(h.size(), NAN);
    double prev = NAN, offset = 0;
    for (size_t k = 0; k < h.size(); ++k) {
        if (!std::isfinite(std::abs(h[k])) || std::abs(h[k]) == 0) continue;
        const double a = std::arg(h[k]) * 180.0 / M_PI;
        if (std::isfinite(prev)) {
            while (a + offset - prev > 180.0) offset -= 360.0;
            while (a + offset - prev < -180.0) offset += 360.0;
        }
        p[k] = a + offset;
        prev = p[k];
    }
    return p;
}

// Linear interpolation of y over log w at x (NaN outside the grid).
double at_log(const std::vector<double>& w, const std::vector<double>& y, double x) {
    for (size_t k = 0; k + 1 < w.size(); ++k)
        if (w[k] <= x && x <= w[k + 1]) {
            const double t = (std::log(x) - std::log(w[k])) / (std::log(w[k + 1]) - std::log(w[k]));
            return y[k] + t * (y[k + 1] - y[k]);
        }
    return NAN;
}

}  // namespace

std::vector<double> log_grid(double lo, double hi, int n) {
    std::vector<double> w(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) w[static_cast<size_t>(k)] = std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * k / (n - 1));
    return w;
}

std::string write_bode(const std::string& dir, const BodeFigure& fig, const std::vector<double>& w,
                       const std::vector<BodeCurve>& curves) {
    std::vector<std::vector<double>> db, ph;
    std::ostringstream dat;
    dat << fig.header << "# " << fig.name << ": w_rad_s";
    for (const BodeCurve& c : curves) {
        if (c.h.size() != w.size()) throw std::invalid_argument("write_bode: curve '" + c.legend + "' has the wrong length");
        std::vector<double> d(w.size());
        for (size_t k = 0; k < w.size(); ++k) d[k] = 20.0 * std::log10(std::abs(c.h[k]));
        db.push_back(d);
        ph.push_back(unwrapped_deg(c.h));
        dat << " | " << c.legend << " | dB" << (fig.phase ? ", phase deg" : "");
    }
    dat << "\n";
    for (size_t k = 0; k < w.size(); ++k) {
        dat << g(w[k], "%.9g");
        for (size_t i = 0; i < curves.size(); ++i) {
            dat << " " << g(db[i][k], "%.9g");
            if (fig.phase) dat << " " << g(ph[i][k], "%.9g");
        }
        dat << "\n";
    }
    emit::write_file(dir + "/" + fig.name + ".dat", dat.str());

    const int per = fig.phase ? 2 : 1;
    // a label reads away from the plot's edge: right-aligned, left of its arrow, in the right half
    const double w_mid = std::sqrt(w.front() * w.back());
    auto side = [&](double w0) { return w0 > w_mid ? std::string(" right offset char -1, char ") : std::string(" left offset char 1, char "); };
    // magnitude range: gnuplot's, but at most 140 dB below the top of the data (a zero on the
    // unit circle at pi / ts would otherwise take the whole panel)
    double top = -INFINITY, bottom = INFINITY;
    for (const auto& d : db)
        for (double v : d)
            if (std::isfinite(v)) top = std::max(top, v), bottom = std::min(bottom, v);
    std::string yrange;
    if (std::isfinite(top) && bottom < top - 140.0) yrange = "set yrange [" + g(20.0 * std::floor((top - 140.0) / 20.0)) + ":*]\n";
    std::ostringstream gp, mag_marks, ph_marks;
    int tag = 1;
    for (size_t i = 0; i < curves.size(); ++i) {
        const Margins* m = curves[i].margins;
        if (!m) continue;
        const std::string lc = " lc " + std::to_string(i + 1);
        if (std::isfinite(m->gain_margin_db)) {
            const double w0 = m->phase_crossover_rad_s;
            const int t = tag++;
            mag_marks << "set arrow " << t << " from " << g(w0) << ", " << g(-m->gain_margin_db) << " to " << g(w0)
                      << ", 0 heads filled lw 2" << lc << "\n"
                      << "set label " << t << " " << quoted("GM " + g(m->gain_margin_db, "%.3g") + " dB at " + g(w0, "%.4g") + " rad/s")
                      << " at " << g(w0) << ", " << g(-m->gain_margin_db / 2) << side(w0) << (i % 2 ? "-1" : "1")
                      << " tc lt " << i + 1 << " front\n";
        }
        if (fig.phase && std::isfinite(m->phase_margin_deg)) {
            const double w0 = m->gain_crossover_rad_s;
            const double p = at_log(w, ph[i], w0);
            if (std::isfinite(p)) {
                const int t = tag++;
                const double ref = -180.0 + 360.0 * std::round((p - m->phase_margin_deg + 180.0) / 360.0);
                ph_marks << "set arrow " << t << " from " << g(w0) << ", " << g(ref) << " to " << g(w0) << ", "
                         << g(ref + m->phase_margin_deg) << " heads filled lw 2" << lc << "\n"
                         << "set arrow " << t + 100 << " from graph 0, first " << g(ref) << " to graph 1, first " << g(ref)
                         << " nohead dt 3 lc 'black'\n"
                         << "set label " << t << " "
                         << quoted("PM " + g(m->phase_margin_deg, "%.3g") + " deg at " + g(w0, "%.4g") + " rad/s") << " at "
                         << g(w0) << ", " << g(ref + m->phase_margin_deg / 2) << side(w0) << (i % 2 ? "-1" : "1")
                         << " tc lt " << i + 1 << " front\n";
            }
        }
    }
    std::string nyq;
    if (fig.nyquist_rad_s > 0 && fig.nyquist_rad_s < 0.999 * w.back())
        nyq = "set arrow 999 from " + g(fig.nyquist_rad_s) + ", graph 0 to " + g(fig.nyquist_rad_s) +
              ", graph 1 nohead dt 4 lc 'gray40'\n";
    auto plot_cmd = [&](int col_off) {
        std::string s = "plot ";
        for (size_t i = 0; i < curves.size(); ++i)
            s += std::string(i ? ", " : "") + (i ? "''" : quoted(fig.name + ".dat")) + " using 1:" +
                 std::to_string(2 + per * static_cast<int>(i) + col_off) + " with lines " + curves[i].style + " lc " +
                 std::to_string(i + 1) + " title " + (col_off ? "''" : quoted(curves[i].legend));
        return s + "\n";
    };
    gp << fig.header << "set terminal pngcairo size " << fig.width << "," << (fig.phase ? fig.height : fig.height * 3 / 4) << " noenhanced\n"
       << "set output " << quoted(fig.name + ".png") << "\nset datafile missing 'NaN'\nset logscale x\nset grid\n"
       << "set xrange [" << g(w.front(), "%.9g") << ":" << g(w.back(), "%.9g") << "]\n"
       << "set format x '%.0e'\nset lmargin 12\nset rmargin 4\n"
       << "set key outside top center horizontal maxrows " << std::max<size_t>(1, (curves.size() + 1) / 2) << " samplen 2\nset offsets 0, 0, 3, 3\n";
    if (fig.phase) gp << "set multiplot layout 2,1 title " << quoted(fig.title) << "\nunset xlabel\n";
    else gp << "set title " << quoted(fig.title) << "\nset xlabel 'frequency (rad/s)'\n";
    gp << "set ylabel " << quoted(fig.magnitude) << "\n" << yrange
       << "set arrow 998 from graph 0, first 0 to graph 1, first 0 nohead dt 3 lc 'black'\n"
       << nyq << mag_marks.str() << plot_cmd(0);
    if (fig.phase) {
        gp << "unset arrow\nunset label\nunset key\nset xlabel 'frequency (rad/s)'\nset ylabel 'phase (deg)'\nset yrange [*:*]\nset ytics 90\n"
           << nyq << ph_marks.str() << plot_cmd(1) << "unset multiplot\n";
    }
    return gp.str();
}

}  // namespace hc::plot
