// margins.cpp: see margins.hpp.
#include "margins.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hc {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Root of f in log w between a and b (f(a), f(b) of opposite signs), by bisection.
template <class F>
double bisect_log(const F& f, double a, double b) {
    double fa = f(a);
    for (int k = 0; k < 60; ++k) {
        const double m = std::sqrt(a * b);
        const double fm = f(m);
        if ((fm < 0) == (fa < 0)) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    return std::sqrt(a * b);
}

}  // namespace

Margins loop_margins(const LoopResponse& loop, double w_lo, double w_hi, int n) {
    if (!(w_lo > 0) || !(w_hi > w_lo) || n < 2)
        throw std::invalid_argument("loop_margins: need 0 < w_lo < w_hi and n >= 2");
    const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
    Margins m{inf, nan, inf, nan, {}, {}};
    auto logmag = [&](double w) { return std::log(std::abs(loop(w))); };
    auto imag = [&](double w) { return loop(w).imag(); };
    std::vector<double> w(static_cast<size_t>(n));
    std::vector<std::complex<double>> l(w.size());
    for (int k = 0; k < n; ++k) {
        w[k] = std::exp(std::log(w_lo) + (std::log(w_hi) - std::log(w_lo)) * k / (n - 1));
        l[k] = loop(w[k]);
    }
    for (size_t k = 0; k + 1 < w.size(); ++k) {
        const double a0 = std::abs(l[k]) - 1.0, a1 = std::abs(l[k + 1]) - 1.0;
        if (std::isfinite(a0) && std::isfinite(a1) && (a0 < 0) != (a1 < 0)) {
            const double wc = bisect_log(logmag, w[k], w[k + 1]);
            m.gain_crossovers_rad_s.push_back(wc);
            const double pm = 180.0 + std::arg(loop(wc)) * 180.0 / kPi;  // arg in (-180, 180]: pm in (0, 360]
            const double pmw = pm > 180.0 ? pm - 360.0 : pm;
            if (std::abs(pmw) < std::abs(m.phase_margin_deg)) {
                m.phase_margin_deg = pmw;
                m.gain_crossover_rad_s = wc;
            }
        }
        const double i0 = l[k].imag(), i1 = l[k + 1].imag();
        if (l[k].real() < 0 && l[k + 1].real() < 0 && std::isfinite(i0) && std::isfinite(i1) && (i0 < 0) != (i1 < 0)) {
            const double wp = bisect_log(imag, w[k], w[k + 1]);
            const std::complex<double> lp = loop(wp);
            if (!(lp.real() < 0) || !std::isfinite(std::abs(lp))) continue;  // a pole, not a crossing
            m.phase_crossovers_rad_s.push_back(wp);
            const double gm = -20.0 * std::log10(std::abs(lp));
            if (std::abs(gm) < std::abs(m.gain_margin_db)) {
                m.gain_margin_db = gm;
                m.phase_crossover_rad_s = wp;
            }
        }
    }
    return m;
}

std::complex<double> loop_at_a_time(const Eigen::MatrixXcd& m, int i) {
    const Eigen::Index n = m.rows();
    if (m.cols() != n || i < 0 || i >= n) throw std::invalid_argument("loop_at_a_time: M must be square and 0 <= i < rows");
    if (n == 1) return -m(0, 0);
    std::vector<Eigen::Index> r;
    for (Eigen::Index k = 0; k < n; ++k)
        if (k != i) r.push_back(k);
    const Eigen::Index nr = static_cast<Eigen::Index>(r.size());
    Eigen::MatrixXcd mrr(nr, nr), mri(nr, 1), mir(1, nr);
    for (Eigen::Index a = 0; a < nr; ++a) {
        mri(a, 0) = m(r[a], i);
        mir(0, a) = m(i, r[a]);
        for (Eigen::Index b = 0; b < nr; ++b) mrr(a, b) = m(r[a], r[b]);
    }
    const Eigen::MatrixXcd closed = (Eigen::MatrixXcd::Identity(nr, nr) - mrr).fullPivLu().solve(mri);
    return -(m(i, i) + (mir * closed)(0, 0));
}

}  // namespace hc
