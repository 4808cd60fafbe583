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
// 2m states are (position error, its rate) and whose PD acts as a = Ka x - y.
void set_analysis_outputs(StateSpace& p, const LoopSpec& s, const MatrixXd& Ka) {
    const int m = s.axes();
    const MatrixXd I = MatrixXd::Identity(m, m), E = s.stiffness;
    MatrixXd Cx = MatrixXd::Zero(m, p.A.rows());
    Cx.leftCols(m) = I;
    // x_e
    p.C.middleRows(out_xe(m), m) = Cx;
    // e = E (r - x_e) - fdo ; f_e = -e
    p.C.middleRows(out_e(m), m) = -E * Cx;
    p.D.block(out_e(m), in_r(m), m, m) = E;
    p.D.block(out_e(m), in_fdo(m), m, m) = -I;
    p.C.middleRows(out_fe(m), m) = E * Cx;
    p.D.block(out_fe(m), in_r(m), m, m) = -E;
    p.D.block(out_fe(m), in_fdo(m), m, m) = I;
    // a = Ka x - y
    p.C.middleRows(out_a(m), m) = Ka;
    p.D.block(out_a(m), in_y(m), m, m) = -I;
    // tau = J^T (Lambda a + E (r - x_e))
    const MatrixXd JT = s.jacobian.transpose();
    p.C.middleRows(out_tau(m), m) = JT * (s.lambda * Ka - E * Cx);
    p.D.block(out_tau(m), in_r(m), m, m) = JT * E;
    p.D.block(out_tau(m), in_y(m), m, m) = -JT * s.lambda;
}

// a_k = Ka x - y: the PD gains of eq 4 on the first 2m states (x_e, then xd_e), of nx states.
MatrixXd pd_gains(const LoopSpec& s, int nx) {
    const int m = s.axes();
    MatrixXd Ka = MatrixXd::Zero(m, nx);
    for (int i = 0; i < m; ++i) {
        Ka(i, i) = s.kp.at(static_cast<size_t>(i));
        Ka(i, m + i) = s.kv.at(static_cast<size_t>(i));
    }
    return Ka;
}

// The generalized plant around an analysis plant pa: inputs [d; y] (d through W2x, W2f), outputs
// the selected x_e and f_e entries through W1x, W1f, then rho tau and e. ts > 0: the weights are
// discretized by Tustin (prewarp_rad_s) at that step; ts == 0: continuous.
StateSpace weighted_plant(const LoopSpec& s, const StateSpace& pa, double ts) {
    const int m = s.axes();
    const bool has_f = !s.w2f.isZero(0.0);
    const int nd = has_f ? 2 * m : m;
    MatrixXd win = MatrixXd::Zero(num_analysis_in(m), nd + m);
    win.block(in_r(m), 0, m, m) = s.w2x;
    if (has_f) win.block(in_fdo(m), m, m, m) = s.w2f;
    win.block(in_y(m), nd, m, m) = MatrixXd::Identity(m, m);
    std::vector<int> rows;
    std::vector<StateSpace> blocks;
    auto add = [&](int out0, const TfMatrix& w) {
        if (w.is_diagonal()) {  // entry by entry, the zero ones dropped
            for (int i = 0; i < m; ++i) {
                const Tf& t = w(i, i);
                if (t.is_zero()) continue;
                rows.push_back(out0 + i);
                const StateSpace wc = hc::tf2ss(t.num, t.den);
                blocks.push_back(ts > 0.0 ? hc::bilinear_c2d(wc, ts, s.prewarp_rad_s) : wc);
            }
            return;
        }
        // a full matrix on its nonzero columns (the errors it weighs), its zero rows dropped
        std::vector<int> r, c;
        for (int i = 0; i < m; ++i) {
            if (!w.row_is_zero(i)) r.push_back(i);
            if (!w.col_is_zero(i)) c.push_back(i);
        }
        std::vector<std::vector<double>> num, den;
        for (int i : r)
            for (int j : c) {
                num.push_back(w(i, j).num);
                den.push_back(w(i, j).den);
            }
        for (int j : c) rows.push_back(out0 + j);
        const StateSpace wc = hc::tf_matrix_ss(static_cast<int>(r.size()), static_cast<int>(c.size()), num, den);
        blocks.push_back(ts > 0.0 ? hc::bilinear_c2d(wc, ts, s.prewarp_rad_s) : wc);
    };
    add(out_xe(m), s.w1x);
    add(out_fe(m), s.w1f);
    MatrixXd restd = MatrixXd::Identity(2 * m, 2 * m);
    restd.topLeftCorner(m, m) *= s.rho;
    for (int i = 0; i < m; ++i) rows.push_back(out_tau(m) + i);
    for (int i = 0; i < m; ++i) rows.push_back(out_e(m) + i);
    StateSpace wblk = blocks.empty() ? hc::gain(restd, ts) : blocks.front();
    for (size_t b = 1; b < blocks.size(); ++b) wblk = hc::append(wblk, blocks[b]);
    if (!blocks.empty()) wblk = hc::append(wblk, hc::gain(restd, ts));
    MatrixXd sel = MatrixXd::Zero(static_cast<int>(rows.size()), num_analysis_out(m));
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

TfMatrix TfMatrix::diagonal(const std::vector<Tf>& d) {
    TfMatrix w;
    w.n = static_cast<int>(d.size());
    w.entries.assign(d.size() * d.size(), Tf{});
    for (int i = 0; i < w.n; ++i) w.entries[static_cast<size_t>(i * w.n + i)] = d[static_cast<size_t>(i)];
    return w;
}

bool TfMatrix::is_diagonal() const {
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            if (i != j && !(*this)(i, j).is_zero()) return false;
    return true;
}

bool TfMatrix::row_is_zero(int i) const {
    for (int j = 0; j < n; ++j)
        if (!(*this)(i, j).is_zero()) return false;
    return true;
}

bool TfMatrix::col_is_zero(int j) const {
    for (int i = 0; i < n; ++i)
        if (!(*this)(i, j).is_zero()) return false;
    return true;
}

std::vector<int> force_axes(const LoopSpec& s) {
    std::vector<int> f;
    for (int i = 0; i < s.w1f.n; ++i)
        if (!s.w1f.row_is_zero(i) || !s.w1f.col_is_zero(i)) f.push_back(i);
    return f;
}

int step_axis(const LoopSpec& s) {
    const std::vector<int> f = force_axes(s);
    return f.empty() ? s.axes() - 1 : f.back();
}

LoopSpec paper_loop(double ts_s, int delay_steps) {
    LoopSpec s;
    s.ts_s = ts_s;
    s.delay_steps = delay_steps;
    s.axis_names = {"x", "z"};
    s.kp = {400.0, 400.0};  // eq 25
    s.kv = {40.0, 40.0};
    s.stiffness = MatrixXd::Identity(2, 2) * 1e5;  // eq 24
    s.w2x = MatrixXd::Identity(2, 2) * 1e-5;       // eq 27: E^-1
    s.w2f = MatrixXd::Zero(2, 2);
    s.rho = 1e-6;                                   // eq 28
    s.jacobian.resize(2, 2);
    s.lambda.resize(2, 2);
    s.jacobian << 0.0, 1.7321, 2.0, 1.0;
    s.lambda << 0.6805, -0.5773, -0.5773, 1.0417;
    s.w1x = TfMatrix::diagonal({Tf{{1.0, 1.0}, {10.0, 1.0}}, Tf{{0.0}, {1.0}}});
    s.w1f = TfMatrix::diagonal({Tf{{0.0}, {1.0}}, Tf{{0.01, 1.0}, {0.1, 1.0}}});
    return s;
}

StateSpace analysis_plant(const LoopSpec& s) {
    if (!(s.ts_s > 0.0)) fail("ts_s must be > 0");
    if (s.delay_steps < 0 || s.delay_steps > 20) fail("delay_steps must be in [0, 20]");
    const int m = s.axes(), d = s.delay_steps, n = 2 * m + m * d;
    const double T = s.ts_s;
    const MatrixXd I = MatrixXd::Identity(m, m);
    const MatrixXd Ka = pd_gains(s, n);  // a_k = Ka x - y
    StateSpace p;
    p.ts = T;
    p.A = MatrixXd::Zero(n, n);
    p.B = MatrixXd::Zero(n, num_analysis_in(m));
    p.C = MatrixXd::Zero(num_analysis_out(m), n);
    p.D = MatrixXd::Zero(num_analysis_out(m), num_analysis_in(m));
    // a_app as a map of [x; y]
    MatrixXd app_x = MatrixXd::Zero(m, n), app_y = MatrixXd::Zero(m, m);
    if (d == 0) {
        app_x = Ka;
        app_y = -I;
    } else {
        app_x.block(0, 2 * m + m * (d - 1), m, m) = I;
    }
    p.A.block(0, 0, m, m) = I;
    p.A.block(0, m, m, m) = T * I;
    p.A.block(m, m, m, m) = I;
    p.A.topRows(m) -= 0.5 * T * T * app_x;
    p.A.middleRows(m, m) -= T * app_x;
    p.B.block(0, in_y(m), m, m) = -0.5 * T * T * app_y;
    p.B.block(m, in_y(m), m, m) = -T * app_y;
    if (d >= 1) {
        p.A.middleRows(2 * m, m) = Ka;
        p.B.block(2 * m, in_y(m), m, m) = -I;
        for (int i = 1; i < d; ++i) p.A.block(2 * m + m * i, 2 * m + m * (i - 1), m, m) = I;
    }
    set_analysis_outputs(p, s, Ka);
    return p;
}

StateSpace generalized_plant(const LoopSpec& s) {
    return weighted_plant(s, analysis_plant(s), s.ts_s);
}

StateSpace generalized_plant_of(const LoopSpec& s, const StateSpace& analysis) {
    const int m = s.axes();
    if (analysis.nu() != num_analysis_in(m) || analysis.ny() != num_analysis_out(m) || !analysis.is_discrete())
        fail("generalized_plant_of: plant must be discrete with the analysis plant's inputs and outputs");
    return weighted_plant(s, analysis, s.ts_s);
}

static void check_h(const LoopSpec& s, const StateSpace& h) {
    const int m = s.axes();
    if (h.nu() != m || h.ny() != m)
        fail("compensator must have " + std::to_string(m) + " inputs and " + std::to_string(m) + " outputs (the loop's axes)");
    if (!h.is_discrete() || std::abs(h.ts - s.ts_s) > 1e-6 * s.ts_s)  // float32 ts allowed
        fail("compensator step does not match the loop step ts_s");
}

StateSpace closed_loop_analysis(const LoopSpec& s, const StateSpace& h) {
    check_h(s, h);
    return hc::lft(analysis_plant(s), h, s.axes(), s.axes());
}

StateSpace closed_loop_weighted(const LoopSpec& s, const StateSpace& h) {
    check_h(s, h);
    return hc::lft(generalized_plant(s), h, s.axes(), s.axes());
}

LoopFigures evaluate(const LoopSpec& s, const StateSpace& h, double step_duration_s) {
    LoopFigures f;
    const int m = s.axes(), sa = step_axis(s);
    const StateSpace cl = closed_loop_analysis(s, h);
    f.max_abs_pole = hc::spectral_radius(cl.A);
    f.stable = f.max_abs_pole < 1.0;
    f.step_axis = sa;
    f.sff = f.sfx = f.sxx = f.sxf = MatrixXd::Zero(m, m);
    if (!f.stable) {
        f.gamma = std::numeric_limits<double>::infinity();
        return f;
    }
    f.gamma = hc::hinf_norm(closed_loop_weighted(s, h)).value;
    const MatrixXd dc = hc::dc_gain(cl);
    f.sxx = dc.block(out_xe(m), in_r(m), m, m);
    f.sxf = dc.block(out_xe(m), in_fdo(m), m, m);
    f.sfx = dc.block(out_fe(m), in_r(m), m, m);
    f.sff = dc.block(out_fe(m), in_fdo(m), m, m);
    const int steps = static_cast<int>(std::lround(step_duration_s / s.ts_s));
    MatrixXd u = MatrixXd::Zero(2 * m, steps);
    u.row(in_fdo(m) + sa).setConstant(f.step_force_n);
    const MatrixXd y = hc::simulate(cl, u);
    f.step_log.resize(1 + 3 * m, steps);
    for (int k = 0; k < steps; ++k) {
        f.step_log(0, k) = k * s.ts_s;
        for (int i = 0; i < m; ++i) {
            f.step_log(LoopFigures::log_fs(i), k) = u(in_fdo(m) + i, k) - y(out_fe(m) + i, k);
            f.step_log(LoopFigures::log_tau(m, i), k) = y(out_tau(m) + i, k);
            f.step_log(LoopFigures::log_a(m, i), k) = y(out_a(m) + i, k);
        }
        double peak = 0.0;
        for (int i = 0; i < m; ++i) peak = std::max(peak, std::abs(y(out_tau(m) + i, k)));
        f.step_peak_torque_nm = std::max(f.step_peak_torque_nm, peak);
    }
    // Nyquist component over 20 ms windows (at least 16 samples)
    const int M = std::max(16, static_cast<int>(std::lround(0.02 / s.ts_s)));
    for (int ax = 0; ax < m; ++ax) {
        f.nyquist_chatter = std::max(f.nyquist_chatter, nyquist_amplitude(y.row(out_a(m) + ax).transpose(), M));
        f.nyquist_chatter_torque_nm = std::max(f.nyquist_chatter_torque_nm, nyquist_amplitude(y.row(out_tau(m) + ax).transpose(), M));
    }
    const int row = LoopFigures::log_fs(sa);
    const double fin = f.step_log(row, steps - 1), band = 0.02 * std::abs(f.step_force_n);
    int last = -1;
    for (int k = 0; k < steps; ++k)
        if (std::abs(f.step_log(row, k) - fin) > band) last = k;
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
    const int m = s.axes();
    const MatrixXd I = MatrixXd::Identity(m, m);
    StateSpace p;  // analysis plant, inputs [r; fdo; y], outputs as analysis_plant
    p.ts = 0.0;
    const MatrixXd Ka = pd_gains(s, 2 * m);
    p.A = MatrixXd::Zero(2 * m, 2 * m);
    p.A.block(0, m, m, m) = I;
    p.A.bottomRows(m) = -Ka;
    p.B = MatrixXd::Zero(2 * m, num_analysis_in(m));
    p.B.block(m, in_y(m), m, m) = I;
    p.C = MatrixXd::Zero(num_analysis_out(m), 2 * m);
    p.D = MatrixXd::Zero(num_analysis_out(m), num_analysis_in(m));
    set_analysis_outputs(p, s, Ka);
    return weighted_plant(s, p, 0.0);
}

}  // namespace hc::sd
