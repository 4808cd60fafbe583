// loop_margins.cpp: see loop_margins.hpp.
#include "codegen/sampled/loop_margins.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_map>


namespace hc::sd {

StateSpace loop_plant(const LoopSpec& s) {
    const StateSpace p = analysis_plant(s);
    StateSpace g;
    g.ts = p.ts;
    g.A = p.A;
    const int m = s.axes();
    g.B = p.B.middleCols(in_y(m), m);
    g.C = p.C.middleRows(out_e(m), m);
    g.D = p.D.block(out_e(m), in_y(m), m, m);
    return g;
}

namespace {
const StateSpace& checked_h(const LoopSpec& s, const StateSpace& h) {
    const int m = s.axes();
    if (!(h.ts > 0) || std::abs(h.ts - s.ts_s) > 1e-6 * s.ts_s || h.B.cols() != m || h.C.rows() != m || h.D.rows() != m ||
        h.D.cols() != m)
        throw std::invalid_argument("codegen/sampled/loop_margins.cpp: H must be discrete at ts " + std::to_string(s.ts_s) +
                                    " s with " + std::to_string(m) + " inputs and " + std::to_string(m) + " outputs");
    return h;
}
}  // namespace

SampledLoop::SampledLoop(const LoopSpec& s, const StateSpace& h)
    : h_(checked_h(s, h)), g22_(loop_plant(s)), ts_(s.ts_s), nyquist_(M_PI / s.ts_s) {}

Eigen::MatrixXcd SampledLoop::matrix_at(double w) const {
    const std::complex<double> z = std::polar(1.0, w * ts_);
    return h_.at_s(z) * g22_.at_s(z);
}

std::complex<double> SampledLoop::at(int axis, double w) const { return loop_at_a_time(matrix_at(w), axis); }

std::vector<Margins> sampled_loop_margins(const LoopSpec& s, const StateSpace& h) {
    const SampledLoop l(s, h);
    std::unordered_map<double, Eigen::MatrixXcd> m_at;  // the loop matrix once per w: every axis sweeps the same grid
    auto loop_at = [&](int axis, double w) {
        auto it = m_at.find(w);
        if (it == m_at.end()) it = m_at.emplace(w, l.matrix_at(w)).first;
        return loop_at_a_time(it->second, axis);
    };
    std::vector<Margins> m(static_cast<size_t>(s.axes()));
    for (int axis = 0; axis < s.axes(); ++axis)
        m[static_cast<size_t>(axis)] =
            loop_margins([&](double w) { return loop_at(axis, w); }, 1e-2, (1.0 - 1e-9) * l.nyquist_rad_s());
    return m;
}

}  // namespace hc::sd
