// contact_plant.cpp: see contact_plant.hpp (derivation there and in README.md).
#include "codegen/sampled/contact_plant.hpp"

#include <cmath>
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

StateSpace contact_plant(const LoopSpec& s, const Eigen::Matrix2d& e_true) {
    if (!(s.ts_s > 0.0)) fail("ts_s must be > 0");
    if (s.delay_steps < 0 || s.delay_steps > 20) fail("delay_steps must be in [0, 20]");
    if (!e_true.allFinite() || e_true(0, 1) != 0.0 || e_true(1, 0) != 0.0 || e_true(0, 0) < 0.0 || e_true(1, 1) < 0.0)
        fail("surface stiffness must be diagonal, finite and >= 0");
    const Eigen::FullPivLU<Eigen::Matrix2d> lu(s.lambda);
    if (!lu.isInvertible()) fail("Cartesian inertia lambda is singular");
    using Eigen::Matrix2d;
    const Matrix2d I2 = Matrix2d::Identity(), Li = lu.inverse(), E = e_true;
    const int d = s.delay_steps, n = 4 + 4 * d;  // [x_e, xd_e] then d pairs (a, f_s) of delay line
    const double T = s.ts_s;
    // continuous part: states [x_e; xd_e], held inputs [a; f_ff; r]
    MatrixXd aug = MatrixXd::Zero(10, 10);
    aug.block(0, 2, 2, 2) = I2;
    aug.block(2, 0, 2, 2) = -Li * E;
    aug.block(2, 4, 2, 2) = -I2;
    aug.block(2, 6, 2, 2) = -Li;
    aug.block(2, 8, 2, 2) = Li * E;
    const MatrixXd ex = (aug * T).exp();
    const MatrixXd Ad = ex.topLeftCorner(4, 4), Bd = ex.block(0, 4, 4, 6);  // columns a, f_ff, r
    MatrixXd Ka = MatrixXd::Zero(2, n);  // a_k = Ka x - y (eq 4 feedback part)
    Ka(0, 0) = s.kp[0];
    Ka(1, 1) = s.kp[1];
    Ka(0, 2) = s.kv[0];
    Ka(1, 3) = s.kv[1];
    MatrixXd Cx = MatrixXd::Zero(2, n);
    Cx.leftCols(2) = I2;
    // f_s,k = E (r_k - x_e,k): map of [x; r]
    const MatrixXd Fx = -E * Cx;
    StateSpace p;
    p.ts = T;
    p.A = MatrixXd::Zero(n, n);
    p.B = MatrixXd::Zero(n, kNumAnalysisIn);
    p.C = MatrixXd::Zero(kNumAnalysisOut, n);
    p.D = MatrixXd::Zero(kNumAnalysisOut, kNumAnalysisIn);
    // held a and f_ff as maps of [x; r; y]
    MatrixXd ha_x = MatrixXd::Zero(2, n), hf_x = MatrixXd::Zero(2, n), ha_y = MatrixXd::Zero(2, 2), hf_r = MatrixXd::Zero(2, 2);
    if (d == 0) {
        ha_x = Ka;
        ha_y = -I2;
        hf_x = Fx;
        hf_r = E;
    } else {
        ha_x.block(0, 4 + 4 * (d - 1), 2, 2) = I2;
        hf_x.block(0, 4 + 4 * (d - 1) + 2, 2, 2) = I2;
    }
    p.A.topLeftCorner(4, 4) = Ad;
    p.A.topRows(4) += Bd.leftCols(2) * ha_x + Bd.middleCols(2, 2) * hf_x;
    p.B.block(0, kInR, 4, 2) = Bd.rightCols(2) + Bd.middleCols(2, 2) * hf_r;
    p.B.block(0, kInY, 4, 2) = Bd.leftCols(2) * ha_y;
    if (d >= 1) {
        p.A.middleRows(4, 2) = Ka;  // newest a
        p.B.block(4, kInY, 2, 2) = -I2;
        p.A.middleRows(6, 2) = Fx;  // newest f_s
        p.B.block(6, kInR, 2, 2) = E;
        for (int i = 1; i < d; ++i) p.A.block(4 + 4 * i, 4 + 4 * (i - 1), 4, 4) = Eigen::Matrix4d::Identity();
    }
    // outputs, as analysis_plant with the surface's stiffness
    p.C.middleRows(kOutXe, 2) = Cx;
    p.C.middleRows(kOutE, 2) = Fx;
    p.D.block(kOutE, kInR, 2, 2) = E;
    p.D.block(kOutE, kInFdo, 2, 2) = -I2;
    p.C.middleRows(kOutFe, 2) = -Fx;
    p.D.block(kOutFe, kInR, 2, 2) = -E;
    p.D.block(kOutFe, kInFdo, 2, 2) = I2;
    p.C.middleRows(kOutA, 2) = Ka;
    p.D.block(kOutA, kInY, 2, 2) = -I2;
    const Matrix2d JT = s.jacobian.transpose();
    p.C.middleRows(kOutTau, 2) = JT * (s.lambda * Ka + Fx);
    p.D.block(kOutTau, kInR, 2, 2) = JT * E;
    p.D.block(kOutTau, kInY, 2, 2) = -JT * s.lambda;
    return p;
}

namespace {
StiffnessPoint point_of(const StateSpace& plant, const StateSpace& h, double k) {
    StiffnessPoint p;
    p.stiffness_n_per_m = k;
    const StateSpace cl = hc::lft(plant, h, 2, 2);
    p.max_abs_pole = hc::spectral_radius(cl.A);
    p.stable = p.max_abs_pole < 1.0;
    if (p.stable) p.sff22_dc = hc::dc_gain(cl)(kOutFe + 1, kInFdo + 1);
    return p;
}

void check_compensator(const LoopSpec& s, const StateSpace& h) {
    if (h.nu() != 2 || h.ny() != 2) fail("compensator must have 2 inputs and 2 outputs");
    if (!h.is_discrete() || std::abs(h.ts - s.ts_s) > 1e-6 * s.ts_s)
        fail("compensator step does not match the loop step ts_s");
}

std::vector<StateSpace> plants_of(const LoopSpec& s, double ex, const std::vector<double>& ks) {
    std::vector<StateSpace> out;
    for (double k : ks) {
        Eigen::Matrix2d e = Eigen::Matrix2d::Zero();
        e(0, 0) = ex;
        e(1, 1) = k;
        out.push_back(contact_plant(s, e));
    }
    return out;
}

std::vector<StiffnessPoint> sweep_of(const StiffnessGrid& g, const std::vector<StateSpace>& plants, const StateSpace& h) {
    check_compensator(g.loop, h);
    std::vector<StiffnessPoint> out;
    for (size_t i = 0; i < plants.size(); ++i) out.push_back(point_of(plants[i], h, g.ks[i]));
    return out;
}
}  // namespace

StateSpace closed_loop_contact(const LoopSpec& s, const Eigen::Matrix2d& e_true, const StateSpace& h) {
    check_compensator(s, h);
    return hc::lft(contact_plant(s, e_true), h, 2, 2);
}

std::vector<StiffnessPoint> stiffness_sweep(const LoopSpec& s, const StateSpace& h, double ex,
                                            const std::vector<double>& ks) {
    check_compensator(s, h);
    const std::vector<StateSpace> plants = plants_of(s, ex, ks);
    std::vector<StiffnessPoint> out;
    for (size_t i = 0; i < plants.size(); ++i) out.push_back(point_of(plants[i], h, ks[i]));
    return out;
}

StiffnessGrid stiffness_grid(const LoopSpec& s, double lo, double hi, int n) {
    StiffnessGrid g;
    g.loop = s;
    g.ks = log_grid(lo, hi, n);
    g.ex_spec = s.stiffness(0, 0);
    g.x_free = plants_of(s, 0.0, g.ks);
    g.x_spec = plants_of(s, g.ex_spec, g.ks);
    return g;
}

StiffnessCheck stiffness_check(const StiffnessGrid& g, const StateSpace& h) {
    StiffnessCheck c;
    c.x_free = sweep_of(g, g.x_free, h);
    c.x_spec = sweep_of(g, g.x_spec, h);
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
    return c;
}

StiffnessCheck stiffness_check(const LoopSpec& s, const StateSpace& h, double lo, double hi, int n) {
    return stiffness_check(stiffness_grid(s, lo, hi, n), h);
}

StateSpace force_lowpass(double fc_hz, double ts) {
    if (!(ts > 0.0) || !(fc_hz > 0.0) || !(fc_hz < 0.5 / ts)) fail("force_lowpass: need ts > 0 and 0 < fc < 1/(2 ts)");
    const double w = 2.0 * M_PI * fc_hz;
    const StateSpace lp = hc::bilinear_c2d(hc::tf2ss({w * w}, {1.0, std::sqrt(2.0) * w, w * w}), ts, w);
    return hc::append(hc::gain(MatrixXd::Identity(1, 1), ts), lp);
}

StateSpace with_force_lowpass(const StateSpace& h, double fc_hz) {
    if (h.nu() != 2 || !h.is_discrete()) fail("with_force_lowpass: compensator must be discrete with 2 inputs");
    return hc::series(force_lowpass(fc_hz, h.ts), h);
}

std::vector<double> log_grid(double lo, double hi, int n) {
    if (n < 2 || !(lo > 0.0) || !(hi >= lo) || !std::isfinite(hi)) fail("log_grid: need n >= 2 and 0 < lo <= hi");
    std::vector<double> g(n);
    for (int i = 0; i < n; ++i) g[i] = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
    g.back() = hi;
    return g;
}

}  // namespace hc::sd
