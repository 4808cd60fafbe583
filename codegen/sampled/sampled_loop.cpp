// sampled_loop.cpp: see sampled_loop.hpp (the equations are there and in README.md).
#include "codegen/sampled/sampled_loop.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"

namespace hc::sd {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
[[noreturn]] void fail(const std::string& what) {
    throw std::runtime_error("codegen/sampled/sampled_loop.cpp: " + what);
}

// The analysis outputs [x_e; e; f_e; a; tau] as maps of [x; r; fdo; y], for a plant whose first
// four states are (position error, its rate) and whose PD acts as a = Ka x - y.
void set_analysis_outputs(StateSpace& p, const LoopSpec& s, const MatrixXd& Ka) {
    const Eigen::Matrix2d I2 = Eigen::Matrix2d::Identity(), E = s.stiffness;
    MatrixXd Cx = MatrixXd::Zero(2, p.A.rows());
    Cx.leftCols(2) = I2;
    // x_e
    p.C.middleRows(kOutXe, 2) = Cx;
    // e = E (r - x_e) - fdo ; f_e = -e
    p.C.middleRows(kOutE, 2) = -E * Cx;
    p.D.block(kOutE, kInR, 2, 2) = E;
    p.D.block(kOutE, kInFdo, 2, 2) = -I2;
    p.C.middleRows(kOutFe, 2) = E * Cx;
    p.D.block(kOutFe, kInR, 2, 2) = -E;
    p.D.block(kOutFe, kInFdo, 2, 2) = I2;
    // a = Ka x - y
    p.C.middleRows(kOutA, 2) = Ka;
    p.D.block(kOutA, kInY, 2, 2) = -I2;
    // tau = J^T (Lambda a + E (r - x_e))
    const Eigen::Matrix2d JT = s.jacobian.transpose();
    p.C.middleRows(kOutTau, 2) = JT * (s.lambda * Ka - E * Cx);
    p.D.block(kOutTau, kInR, 2, 2) = JT * E;
    p.D.block(kOutTau, kInY, 2, 2) = -JT * s.lambda;
}

// The generalized plant around an analysis plant pa: inputs [d; y] (d through W2x, W2f), outputs
// the selected x_e and f_e entries through W1x, W1f, then rho tau and e. ts > 0: the weights are
// discretized by Tustin (prewarp_rad_s) at that step; ts == 0: continuous.
StateSpace weighted_plant(const LoopSpec& s, const StateSpace& pa, double ts) {
    const bool has_f = !s.w2f.isZero(0.0);
    const int nd = has_f ? 4 : 2;
    MatrixXd win = MatrixXd::Zero(kNumAnalysisIn, nd + 2);
    win.block(kInR, 0, 2, 2) = s.w2x;
    if (has_f) win.block(kInFdo, 2, 2, 2) = s.w2f;
    win.block(kInY, nd, 2, 2) = Eigen::Matrix2d::Identity();
    std::vector<int> rows;
    StateSpace wblk;
    bool first = true;
    auto add = [&](int row, const Tf& w) {
        if (w.is_zero()) return;
        rows.push_back(row);
        const StateSpace wc = hc::tf2ss(w.num, w.den);
        const StateSpace wk = ts > 0.0 ? hc::bilinear_c2d(wc, ts, s.prewarp_rad_s) : wc;
        wblk = first ? wk : hc::append(wblk, wk);
        first = false;
    };
    for (int i = 0; i < 2; ++i) add(kOutXe + i, s.w1x[i]);
    for (int i = 0; i < 2; ++i) add(kOutFe + i, s.w1f[i]);
    MatrixXd restd = MatrixXd::Identity(4, 4);
    restd.topLeftCorner(2, 2) *= s.rho;
    for (int r : {int(kOutTau), kOutTau + 1, int(kOutE), kOutE + 1}) rows.push_back(r);
    wblk = first ? hc::gain(restd, ts) : hc::append(wblk, hc::gain(restd, ts));
    MatrixXd sel = MatrixXd::Zero(static_cast<int>(rows.size()), kNumAnalysisOut);
    for (size_t i = 0; i < rows.size(); ++i) sel(static_cast<int>(i), rows[i]) = 1.0;
    StateSpace g = hc::series(hc::series(hc::gain(win, ts), pa), hc::series(hc::gain(sel, ts), wblk));
    g.ts = ts;
    return g;
}
}  // namespace

bool Tf::is_zero() const {
    for (double v : num)
        if (v != 0.0) return false;
    return true;
}

LoopSpec paper_loop(double ts_s, int delay_steps) {
    LoopSpec s;
    s.ts_s = ts_s;
    s.delay_steps = delay_steps;
    s.kp = {400.0, 400.0};  // eq 25
    s.kv = {40.0, 40.0};
    s.stiffness = Eigen::Matrix2d::Identity() * 1e5;  // eq 24
    s.w2x = Eigen::Matrix2d::Identity() * 1e-5;       // eq 27: E^-1
    s.rho = 1e-6;                                      // eq 28
    s.jacobian << 0.0, 1.7321, 2.0, 1.0;
    s.lambda << 0.6805, -0.5773, -0.5773, 1.0417;
    s.w1x[0] = Tf{{1.0, 1.0}, {10.0, 1.0}};
    s.w1x[1] = Tf{{0.0}, {1.0}};
    s.w1f[0] = Tf{{0.0}, {1.0}};
    s.w1f[1] = Tf{{0.01, 1.0}, {0.1, 1.0}};
    return s;
}

StateSpace analysis_plant(const LoopSpec& s) {
    if (!(s.ts_s > 0.0)) fail("ts_s must be > 0");
    if (s.delay_steps < 0 || s.delay_steps > 20) fail("delay_steps must be in [0, 20]");
    const int d = s.delay_steps, n = 4 + 2 * d;
    const double T = s.ts_s;
    using Eigen::Matrix2d;
    const Matrix2d I2 = Matrix2d::Identity();
    MatrixXd Ka = MatrixXd::Zero(2, n);  // a_k = Ka x - y
    Ka(0, 0) = s.kp[0];
    Ka(1, 1) = s.kp[1];
    Ka(0, 2) = s.kv[0];
    Ka(1, 3) = s.kv[1];
    StateSpace p;
    p.ts = T;
    p.A = MatrixXd::Zero(n, n);
    p.B = MatrixXd::Zero(n, kNumAnalysisIn);
    p.C = MatrixXd::Zero(kNumAnalysisOut, n);
    p.D = MatrixXd::Zero(kNumAnalysisOut, kNumAnalysisIn);
    // a_app as a map of [x; y]
    MatrixXd app_x = MatrixXd::Zero(2, n), app_y = MatrixXd::Zero(2, 2);
    if (d == 0) {
        app_x = Ka;
        app_y = -I2;
    } else {
        app_x.block(0, 4 + 2 * (d - 1), 2, 2) = I2;
    }
    p.A.block(0, 0, 2, 2) = I2;
    p.A.block(0, 2, 2, 2) = T * I2;
    p.A.block(2, 2, 2, 2) = I2;
    p.A.topRows(2) -= 0.5 * T * T * app_x;
    p.A.middleRows(2, 2) -= T * app_x;
    p.B.block(0, kInY, 2, 2) = -0.5 * T * T * app_y;
    p.B.block(2, kInY, 2, 2) = -T * app_y;
    if (d >= 1) {
        p.A.middleRows(4, 2) = Ka;
        p.B.block(4, kInY, 2, 2) = -I2;
        for (int i = 1; i < d; ++i) p.A.block(4 + 2 * i, 4 + 2 * (i - 1), 2, 2) = I2;
    }
    set_analysis_outputs(p, s, Ka);
    return p;
}

StateSpace generalized_plant(const LoopSpec& s) {
    return weighted_plant(s, analysis_plant(s), s.ts_s);
}

StateSpace generalized_plant_of(const LoopSpec& s, const StateSpace& analysis) {
    if (analysis.nu() != kNumAnalysisIn || analysis.ny() != kNumAnalysisOut || !analysis.is_discrete())
        fail("generalized_plant_of: plant must be discrete with the analysis plant's inputs and outputs");
    return weighted_plant(s, analysis, s.ts_s);
}

static void check_h(const LoopSpec& s, const StateSpace& h) {
    if (h.nu() != 2 || h.ny() != 2) fail("compensator must have 2 inputs and 2 outputs");
    if (!h.is_discrete() || std::abs(h.ts - s.ts_s) > 1e-6 * s.ts_s)  // float32 ts allowed
        fail("compensator step does not match the loop step ts_s");
}

StateSpace closed_loop_analysis(const LoopSpec& s, const StateSpace& h) {
    check_h(s, h);
    return hc::lft(analysis_plant(s), h, 2, 2);
}

StateSpace closed_loop_weighted(const LoopSpec& s, const StateSpace& h) {
    check_h(s, h);
    return hc::lft(generalized_plant(s), h, 2, 2);
}

LoopFigures evaluate(const LoopSpec& s, const StateSpace& h, double step_duration_s) {
    LoopFigures f;
    const StateSpace cl = closed_loop_analysis(s, h);
    f.max_abs_pole = hc::spectral_radius(cl.A);
    f.stable = f.max_abs_pole < 1.0;
    f.sff.setZero();
    f.sfx.setZero();
    f.sxx.setZero();
    f.sxf.setZero();
    if (!f.stable) {
        f.gamma = std::numeric_limits<double>::infinity();
        return f;
    }
    f.gamma = hc::hinf_norm(closed_loop_weighted(s, h)).value;
    const MatrixXd dc = hc::dc_gain(cl);
    f.sxx = dc.block(kOutXe, kInR, 2, 2);
    f.sxf = dc.block(kOutXe, kInFdo, 2, 2);
    f.sfx = dc.block(kOutFe, kInR, 2, 2);
    f.sff = dc.block(kOutFe, kInFdo, 2, 2);
    const int steps = static_cast<int>(std::lround(step_duration_s / s.ts_s));
    MatrixXd u = MatrixXd::Zero(4, steps);
    u.row(kInFdo + 1).setConstant(f.step_force_n);
    const MatrixXd y = hc::simulate(cl, u);
    f.step_log.resize(7, steps);
    for (int k = 0; k < steps; ++k) {
        const double fsx = u(kInFdo, k) - y(kOutFe, k), fsz = u(kInFdo + 1, k) - y(kOutFe + 1, k);
        f.step_log.col(k) << k * s.ts_s, fsx, fsz, y(kOutTau, k), y(kOutTau + 1, k), y(kOutA, k),
            y(kOutA + 1, k);
        f.step_peak_torque_nm = std::max(f.step_peak_torque_nm,
                                         std::max(std::abs(y(kOutTau, k)), std::abs(y(kOutTau + 1, k))));
    }
    // Nyquist component over 20 ms windows (at least 16 samples)
    const int M = std::max(16, static_cast<int>(std::lround(0.02 / s.ts_s)));
    for (int ax = 0; ax < 2; ++ax) {
        f.nyquist_chatter = std::max(f.nyquist_chatter, nyquist_amplitude(y.row(kOutA + ax).transpose(), M));
        f.nyquist_chatter_torque_nm = std::max(f.nyquist_chatter_torque_nm, nyquist_amplitude(y.row(kOutTau + ax).transpose(), M));
    }
    const double fin = f.step_log(2, steps - 1), band = 0.02 * std::abs(f.step_force_n);
    int last = -1;
    for (int k = 0; k < steps; ++k)
        if (std::abs(f.step_log(2, k) - fin) > band) last = k;
    f.step_settling_s = (last + 1) * s.ts_s;
    return f;
}

double nyquist_amplitude(const Eigen::VectorXd& sig, int m) {
    if (m < 2) fail("nyquist_amplitude: window must have >= 2 samples");
    std::vector<double> w(m);
    double wsum = 0;
    for (int j = 0; j < m; ++j) wsum += (w[j] = 0.5 - 0.5 * std::cos(2 * M_PI * (j + 0.5) / m));
    // the window's sign (-1)^(k-j) is (-1)^j times (-1)^k, and negating every term of a sum negates
    // it exactly: |acc| with the signed weights sw[j] = (-1)^j w[j] is bit for bit the same
    std::vector<double> sw(m);
    for (int j = 0; j < m; ++j) sw[j] = j % 2 == 0 ? w[j] : -w[j];
    // every window's sum in the order j = 0 .. m-1, accumulated over all windows at once (the
    // inner loop over windows has no dependence: it vectorizes; each sum is the same)
    const Eigen::Index nw = sig.size() - (m - 1);
    if (nw <= 0) return 0.0;
    std::vector<double> acc(static_cast<size_t>(nw), 0.0);
    for (int j = 0; j < m; ++j) {
        const double* x = sig.data() + (m - 1 - j);
        for (Eigen::Index k = 0; k < nw; ++k) acc[static_cast<size_t>(k)] += sw[j] * x[k];
    }
    double best = 0;
    for (double a : acc) best = std::max(best, std::abs(a) / wsum);
    return best;
}

}  // namespace hc::sd

namespace hc::sd {

StateSpace continuous_generalized_plant(const LoopSpec& s) {
    using Eigen::Matrix2d;
    const Matrix2d I2 = Matrix2d::Identity();
    StateSpace p;  // analysis plant, inputs [r; fdo; y], outputs as analysis_plant
    p.ts = 0.0;
    MatrixXd Ka = MatrixXd::Zero(2, 4);
    Ka(0, 0) = s.kp[0];
    Ka(1, 1) = s.kp[1];
    Ka(0, 2) = s.kv[0];
    Ka(1, 3) = s.kv[1];
    p.A = MatrixXd::Zero(4, 4);
    p.A.block(0, 2, 2, 2) = I2;
    p.A.bottomRows(2) = -Ka;
    p.B = MatrixXd::Zero(4, kNumAnalysisIn);
    p.B.block(2, kInY, 2, 2) = I2;
    p.C = MatrixXd::Zero(kNumAnalysisOut, 4);
    p.D = MatrixXd::Zero(kNumAnalysisOut, kNumAnalysisIn);
    set_analysis_outputs(p, s, Ka);
    return weighted_plant(s, p, 0.0);
}

}  // namespace hc::sd
