// contact_plant.cpp: see contact_plant.hpp (derivation there and in README.md).
#include "codegen/sampled/contact_plant.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"

namespace hc::sd {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
[[noreturn]] void fail(const std::string& what) {
    throw std::runtime_error("codegen/sampled/contact_plant.cpp: " + what);
}
}  // namespace

StateSpace contact_plant(const LoopSpec& s, const MatrixXd& e_true) {
    if (!(s.ts_s > 0.0)) fail("ts_s must be > 0");
    if (s.delay_steps < 0 || s.delay_steps > 20) fail("delay_steps must be in [0, 20]");
    const int m = s.axes();
    if (e_true.rows() != m || e_true.cols() != m) fail("surface stiffness must be " + std::to_string(m) + " x " + std::to_string(m));
    const bool diagonal = MatrixXd(e_true.diagonal().asDiagonal()) == e_true;
    if (!e_true.allFinite() || !diagonal || (e_true.diagonal().array() < 0.0).any())
        fail("surface stiffness must be diagonal, finite and >= 0");
    const Eigen::FullPivLU<MatrixXd> lu(s.lambda);
    if (!lu.isInvertible()) fail("Cartesian inertia lambda is singular");
    const MatrixXd I = MatrixXd::Identity(m, m), Li = lu.inverse(), E = e_true;
    const int d = s.delay_steps, n = 2 * m + 2 * m * d;  // [x_e, xd_e] then d pairs (a, f_s) of delay line
    const double T = s.ts_s;
    // continuous part: states [x_e; xd_e], held inputs [a; f_ff; r]
    MatrixXd aug = MatrixXd::Zero(5 * m, 5 * m);
    aug.block(0, m, m, m) = I;
    aug.block(m, 0, m, m) = -Li * E;
    aug.block(m, 2 * m, m, m) = -I;
    aug.block(m, 3 * m, m, m) = -Li;
    aug.block(m, 4 * m, m, m) = Li * E;
    const MatrixXd ex = (aug * T).exp();
    const MatrixXd Ad = ex.topLeftCorner(2 * m, 2 * m), Bd = ex.block(0, 2 * m, 2 * m, 3 * m);  // columns a, f_ff, r
    MatrixXd Ka = MatrixXd::Zero(m, n);  // a_k = Ka x - y (eq 4 feedback part)
    for (int i = 0; i < m; ++i) {
        Ka(i, i) = s.kp.at(static_cast<size_t>(i));
        Ka(i, m + i) = s.kv.at(static_cast<size_t>(i));
    }
    MatrixXd Cx = MatrixXd::Zero(m, n);
    Cx.leftCols(m) = I;
    // f_s,k = E (r_k - x_e,k): map of [x; r]
    const MatrixXd Fx = -E * Cx;
    StateSpace p;
    p.ts = T;
    p.A = MatrixXd::Zero(n, n);
    p.B = MatrixXd::Zero(n, num_analysis_in(m));
    p.C = MatrixXd::Zero(num_analysis_out(m), n);
    p.D = MatrixXd::Zero(num_analysis_out(m), num_analysis_in(m));
    // held a and f_ff as maps of [x; r; y]
    MatrixXd ha_x = MatrixXd::Zero(m, n), hf_x = MatrixXd::Zero(m, n), ha_y = MatrixXd::Zero(m, m), hf_r = MatrixXd::Zero(m, m);
    const int line = 2 * m;  // first state of the delay line; one (a, f_s) pair of 2m per step
    if (d == 0) {
        ha_x = Ka;
        ha_y = -I;
        hf_x = Fx;
        hf_r = E;
    } else {
        ha_x.block(0, line + 2 * m * (d - 1), m, m) = I;
        hf_x.block(0, line + 2 * m * (d - 1) + m, m, m) = I;
    }
    p.A.topLeftCorner(2 * m, 2 * m) = Ad;
    p.A.topRows(2 * m) += Bd.leftCols(m) * ha_x + Bd.middleCols(m, m) * hf_x;
    p.B.block(0, in_r(m), 2 * m, m) = Bd.rightCols(m) + Bd.middleCols(m, m) * hf_r;
    p.B.block(0, in_y(m), 2 * m, m) = Bd.leftCols(m) * ha_y;
    if (d >= 1) {
        p.A.middleRows(line, m) = Ka;  // newest a
        p.B.block(line, in_y(m), m, m) = -I;
        p.A.middleRows(line + m, m) = Fx;  // newest f_s
        p.B.block(line + m, in_r(m), m, m) = E;
        for (int i = 1; i < d; ++i) p.A.block(line + 2 * m * i, line + 2 * m * (i - 1), 2 * m, 2 * m) = MatrixXd::Identity(2 * m, 2 * m);
    }
    // outputs, as analysis_plant with the surface's stiffness
    p.C.middleRows(out_xe(m), m) = Cx;
    p.C.middleRows(out_e(m), m) = Fx;
    p.D.block(out_e(m), in_r(m), m, m) = E;
    p.D.block(out_e(m), in_fdo(m), m, m) = -I;
    p.C.middleRows(out_fe(m), m) = -Fx;
    p.D.block(out_fe(m), in_r(m), m, m) = -E;
    p.D.block(out_fe(m), in_fdo(m), m, m) = I;
    p.C.middleRows(out_a(m), m) = Ka;
    p.D.block(out_a(m), in_y(m), m, m) = -I;
    const MatrixXd JT = s.jacobian.transpose();
    p.C.middleRows(out_tau(m), m) = JT * (s.lambda * Ka + Fx);
    p.D.block(out_tau(m), in_r(m), m, m) = JT * E;
    p.D.block(out_tau(m), in_y(m), m, m) = -JT * s.lambda;
    return p;
}

namespace {
StiffnessPoint point_of(const StateSpace& plant, const StateSpace& h, double k, int m, int sa) {
    StiffnessPoint p;
    p.stiffness_n_per_m = k;
    const StateSpace cl = hc::lft(plant, h, m, m);
    p.max_abs_pole = hc::spectral_radius(cl.A);
    p.stable = p.max_abs_pole < 1.0;
    if (p.stable) p.sff22_dc = hc::dc_gain(cl)(out_fe(m) + sa, in_fdo(m) + sa);
    return p;
}

void check_compensator(const LoopSpec& s, const StateSpace& h) {
    const int m = s.axes();
    if (h.nu() != m || h.ny() != m)
        fail("compensator must have " + std::to_string(m) + " inputs and " + std::to_string(m) + " outputs (the loop's axes)");
    if (!h.is_discrete() || std::abs(h.ts - s.ts_s) > 1e-6 * s.ts_s)
        fail("compensator step does not match the loop step ts_s");
}

std::vector<StateSpace> plants_of(const LoopSpec& s, bool others_at_spec, const std::vector<double>& ks) {
    std::vector<StateSpace> out;
    for (double k : ks) out.push_back(contact_plant(s, surface_stiffness(s, k, others_at_spec)));
    return out;
}

// H on the contact plants of stiffness ks (plants[i] at ks[i]) of loop s.
std::vector<StiffnessPoint> sweep_of(const LoopSpec& s, const std::vector<double>& ks, const std::vector<StateSpace>& plants,
                                     const StateSpace& h) {
    check_compensator(s, h);
    std::vector<StiffnessPoint> out;
    for (size_t i = 0; i < plants.size(); ++i) out.push_back(point_of(plants[i], h, ks[i], s.axes(), step_axis(s)));
    return out;
}
}  // namespace

StateSpace closed_loop_contact(const LoopSpec& s, const MatrixXd& e_true, const StateSpace& h) {
    check_compensator(s, h);
    return hc::lft(contact_plant(s, e_true), h, s.axes(), s.axes());
}

std::string stiffness_point_text(const LoopSpec& s, double k, double other) {
    auto g6 = [](double v) {
        char b[40];
        std::snprintf(b, sizeof b, "%.6g", v);
        return std::string(std::isfinite(v) ? b : "inf");
    };
    const std::vector<int> fa = force_axes(s);
    const int xa = first_unswept_axis(s);
    std::string t;
    for (int i = 0; i < s.axes(); ++i)
        if (i != xa && (fa.empty() ? i == s.axes() - 1 : std::find(fa.begin(), fa.end(), i) != fa.end()))
            t += "E_" + s.axis_names.at(static_cast<size_t>(i)) + " = ";
    t += g6(k) + " N/m";
    if (xa >= 0) t += ", E_" + s.axis_names.at(static_cast<size_t>(xa)) + " = " + g6(other) + " N/m";
    return t;
}

int first_unswept_axis(const LoopSpec& s) {
    const std::vector<int> fa = force_axes(s);
    for (int i = 0; i < s.axes(); ++i) {
        const bool swept = fa.empty() ? i == s.axes() - 1 : std::find(fa.begin(), fa.end(), i) != fa.end();
        if (!swept) return i;
    }
    return -1;
}

MatrixXd surface_stiffness(const LoopSpec& s, double k, bool others_at_spec) {
    const int m = s.axes();
    MatrixXd e = MatrixXd::Zero(m, m);
    if (others_at_spec)
        for (int i = 0; i < m; ++i) e(i, i) = s.stiffness(i, i);
    const std::vector<int> fa = force_axes(s);
    if (fa.empty()) e(m - 1, m - 1) = k;
    for (int i : fa) e(i, i) = k;
    return e;
}

std::vector<StiffnessPoint> stiffness_sweep(const LoopSpec& s, const StateSpace& h, bool others_at_spec,
                                            const std::vector<double>& ks) {
    check_compensator(s, h);  // before the plants' matrix exponentials
    return sweep_of(s, ks, plants_of(s, others_at_spec, ks), h);
}

StiffnessGrid stiffness_grid(const LoopSpec& s, double lo, double hi, int n) {
    StiffnessGrid g;
    g.loop = s;
    g.ks = log_grid(lo, hi, n);
    const int xa = first_unswept_axis(s);  // the E_x of the report (0 when every axis is swept)
    g.ex_spec = xa >= 0 ? s.stiffness(xa, xa) : 0.0;
    g.x_free = plants_of(s, false, g.ks);
    g.x_spec = plants_of(s, true, g.ks);
    return g;
}

namespace {
// stable and worst_* of c's two complete point sets
void summarize(StiffnessCheck& c, const StiffnessGrid& g) {
    c.points_checked = static_cast<int>(c.x_free.size() + c.x_spec.size());
    c.stable = true;
    c.worst_max_abs_pole = -1.0;
    for (const auto* set : {&c.x_free, &c.x_spec})
        for (const StiffnessPoint& p : *set) {
            c.stable = c.stable && p.stable;
            if (p.max_abs_pole > c.worst_max_abs_pole) {
                c.worst_max_abs_pole = p.max_abs_pole;
                c.worst_stiffness = p.stiffness_n_per_m;
                c.worst_ex = set == &c.x_free ? 0.0 : g.ex_spec;
            }
        }
}
}  // namespace

StiffnessCheck stiffness_check(const StiffnessGrid& g, const StateSpace& h) {
    StiffnessCheck c;
    c.x_free = sweep_of(g.loop, g.ks, g.x_free, h);
    c.x_spec = sweep_of(g.loop, g.ks, g.x_spec, h);
    summarize(c, g);
    return c;
}

StiffnessCheck stiffness_screen(const StiffnessGrid& g, const StateSpace& h) {
    check_compensator(g.loop, h);
    const int m = g.loop.axes(), sa = step_axis(g.loop);
    const size_t n = g.ks.size();
    StiffnessCheck c;
    c.x_free.resize(n);
    c.x_spec.resize(n);
    for (size_t j = 0; j < n; ++j) {
        const size_t i = n - 1 - j;
        for (const bool spec_set : {true, false}) {
            StiffnessPoint& p = (spec_set ? c.x_spec : c.x_free)[i];
            p = point_of((spec_set ? g.x_spec : g.x_free)[i], h, g.ks[i], m, sa);
            ++c.points_checked;
            if (p.stable) continue;
            c.stable = false;
            c.worst_max_abs_pole = p.max_abs_pole;
            c.worst_stiffness = p.stiffness_n_per_m;
            c.worst_ex = spec_set ? g.ex_spec : 0.0;
            c.x_free.clear();
            c.x_spec.clear();
            return c;
        }
    }
    summarize(c, g);
    return c;
}

StiffnessCheck stiffness_check(const LoopSpec& s, const StateSpace& h, double lo, double hi, int n) {
    return stiffness_check(stiffness_grid(s, lo, hi, n), h);
}

StateSpace force_lowpass(const LoopSpec& s, double fc_hz, double ts) {
    if (!(ts > 0.0) || !(fc_hz > 0.0) || !(fc_hz < 0.5 / ts)) fail("force_lowpass: need ts > 0 and 0 < fc < 1/(2 ts)");
    const double w = 2.0 * M_PI * fc_hz;
    const StateSpace lp = hc::bilinear_c2d(hc::tf2ss({w * w}, {1.0, std::sqrt(2.0) * w, w * w}), ts, w);
    const std::vector<int> fa = force_axes(s);
    StateSpace f;
    for (int i = 0; i < s.axes(); ++i) {
        const bool filtered = std::find(fa.begin(), fa.end(), i) != fa.end();
        const StateSpace blk = filtered ? lp : hc::gain(MatrixXd::Identity(1, 1), ts);
        f = i == 0 ? blk : hc::append(f, blk);
    }
    return f;
}

StateSpace with_force_lowpass(const LoopSpec& s, const StateSpace& h, double fc_hz) {
    if (h.nu() != s.axes() || !h.is_discrete())
        fail("with_force_lowpass: compensator must be discrete with " + std::to_string(s.axes()) + " inputs");
    return hc::series(force_lowpass(s, fc_hz, h.ts), h);
}

std::vector<double> log_grid(double lo, double hi, int n) {
    if (n < 2 || !(lo > 0.0) || !(hi >= lo) || !std::isfinite(hi)) fail("log_grid: need n >= 2 and 0 < lo <= hi");
    std::vector<double> g(n);
    for (int i = 0; i < n; ++i) g[i] = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
    g.back() = hi;
    return g;
}

}  // namespace hc::sd
