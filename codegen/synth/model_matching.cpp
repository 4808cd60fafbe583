// model_matching.cpp: see model_matching.hpp (paper eqs 9-12, 19-23).
#include "model_matching.hpp"

#include <chrono>
#include <cmath>

#include "norms.hpp"
#include "ss_ops.hpp"

namespace hc {

namespace {

// W1 (n x n) as one realization: a diagonal one entry by entry (a zero entry a zero gain, so
// that its output row stays), a full one as a transfer matrix (codegen/lib tf_matrix_ss).
StateSpace weight_system(const WeightMatrix& w) {
    if (w.is_diagonal()) {
        StateSpace G = gain(Mat(0, 0));
        for (int i = 0; i < w.n; ++i) {
            const TransferFunction& t = w(i, i);
            G = append(G, t.is_zero() ? gain(Mat::Zero(1, 1)) : tf2ss(t.num, t.den));
        }
        return G;
    }
    std::vector<std::vector<double>> num, den;
    for (const TransferFunction& t : w.entries) {
        num.push_back(t.num);
        den.push_back(t.den);
    }
    return tf_matrix_ss(w.n, w.n, num, den);
}

// Core: input u (n), states [g_i; g_i'] per axis, outputs [g; E g; s^2 g] (3n).
StateSpace core(const Spec& s) {
    const int n = s.n;
    StateSpace C;
    C.A = Mat::Zero(2 * n, 2 * n);
    C.B = Mat::Zero(2 * n, n);
    C.C = Mat::Zero(3 * n, 2 * n);
    C.D = Mat::Zero(3 * n, n);
    for (int i = 0; i < n; ++i) {
        const double kp = s.kp[static_cast<size_t>(i)], kv = s.kv[static_cast<size_t>(i)];
        const double m = s.mass_kg[static_cast<size_t>(i)], c = s.damping_n_s_per_m[static_cast<size_t>(i)],
                     k = s.stiffness_n_per_m[static_cast<size_t>(i)];
        const int p = 2 * i, v = 2 * i + 1;
        C.A(p, v) = 1.0;
        C.A(v, p) = -kp;
        C.A(v, v) = -kv;
        C.B(v, i) = 1.0;
        C.C(i, p) = 1.0;                        // g
        C.C(n + i, p) = k - m * kp;             // E g
        C.C(n + i, v) = c - m * kv;
        C.D(n + i, i) = m;
        C.C(2 * n + i, p) = -kp;                // s^2 g
        C.C(2 * n + i, v) = -kv;
        C.D(2 * n + i, i) = 1.0;
    }
    return C;
}

StateSpace rows(const StateSpace& G, int first, int count) {
    StateSpace R = G;
    R.C = G.C.middleRows(first, count);
    R.D = G.D.middleRows(first, count);
    return R;
}

}  // namespace

cplx eval_tf(const TransferFunction& tf, double w) {
    const cplx s(0.0, w);
    cplx a = 0.0, b = 0.0;
    for (double c : tf.num) a = a * s + c;
    for (double c : tf.den) b = b * s + c;
    return a / b;
}

ModelMatching build_model_matching(const Spec& s) {
    const int n = s.n;
    ModelMatching mm;
    mm.nmeas = n;
    mm.ncon = n;
    const StateSpace Co = core(s);
    mm.Ginv = rows(Co, 0, n);
    mm.EGinv = rows(Co, n, n);
    // Core with pass-through of all inputs nu = [d_x; d_f; u]: outputs [g; Eg; s2g; d_x; d_f; u].
    StateSpace C6;
    C6.A = Co.A;
    C6.B = Mat::Zero(2 * n, 3 * n);
    C6.B.rightCols(n) = Co.B;
    C6.C = Mat::Zero(6 * n, 2 * n);
    C6.C.topRows(3 * n) = Co.C;
    C6.D = Mat::Zero(6 * n, 3 * n);
    C6.D.topRightCorner(3 * n, n) = Co.D;
    C6.D.bottomRows(3 * n) = Mat::Identity(3 * n, 3 * n);
    // Static map to [a = g (into W1x); b = d_x - Eg (into W1f); z_tau; y].
    const Mat I = Mat::Identity(n, n);
    const Mat rJt = s.rho * s.jacobian.transpose();
    Mat M = Mat::Zero(4 * n, 6 * n);
    M.block(0, 0, n, n) = I;                                      // a = g
    M.block(n, n, n, n) = -I;                                     // b = -Eg ...
    M.block(n, 3 * n, n, n) = I;                                  //     + d_x
    M.block(2 * n, n, n, n) = -rJt;                               // z_tau: -rho J^T E g
    M.block(2 * n, 2 * n, n, n) = rJt * s.lambda;                 //        +rho J^T Lambda s^2 g
    M.block(2 * n, 3 * n, n, n) = rJt;                            //        +rho J^T d_x
    M.block(2 * n, 4 * n, n, n) = rJt;                            //        +rho J^T d_f
    M.block(2 * n, 5 * n, n, n) = -2.0 * rJt * s.lambda;          //        -2 rho J^T Lambda u
    M.block(3 * n, 3 * n, n, n) = I;                              // y = d_x
    const StateSpace W = append(append(weight_system(s.w1x), weight_system(s.w1f)), gain(Mat::Identity(2 * n, 2 * n)));
    mm.P = series(series(C6, gain(M)), W);
    return mm;
}

StateSpace compensator_from_q(const ModelMatching& mm, const StateSpace& Q) {
    // H = Q (I - E G^-1 Q)^-1: Q's input is e = r + (E G^-1) (Q's output), positive feedback.
    return feedback(Q, mm.EGinv, +1);
}

namespace {
CMat e_at(const Spec& s, double w) {
    CMat E = CMat::Zero(s.n, s.n);
    for (int i = 0; i < s.n; ++i) {
        const size_t k = static_cast<size_t>(i);
        E(i, i) = cplx(s.stiffness_n_per_m[k] - s.mass_kg[k] * w * w, s.damping_n_s_per_m[k] * w);
    }
    return E;
}
}  // namespace

Sensitivities sensitivities_q_at(const Spec& s, const CMat& Gi, const CMat& EGi, const CMat& q, double w) {
    const CMat E = e_at(s, w), I = CMat::Identity(s.n, s.n);
    // eq 12: S = [0 0; I I] - [-G^-1 G^-1; EG^-1 EG^-1] diag(Q, Q) diag(E, I)
    Sensitivities r;
    r.Sxx = Gi * q * E;
    r.Sxf = -Gi * q;
    r.Sff = I - EGi * q;
    r.Sfx = r.Sff * E;  // E - E G^-1 Q E
    return r;
}

Sensitivities sensitivities_h_at(const Spec& s, const CMat& Gi, const CMat& EGi, const CMat& h, double w) {
    const CMat E = e_at(s, w), I = CMat::Identity(s.n, s.n);
    const CMat Sinv = (I + EGi * h).inverse();
    Sensitivities r;  // eq 9
    r.Sxx = Gi * h * Sinv * E;
    r.Sxf = -Gi * h * Sinv;
    r.Sfx = Sinv * E;
    r.Sff = Sinv;
    return r;
}

Sensitivities sensitivities_from_q(const Spec& s, const ModelMatching& mm, const StateSpace& Q, double w) {
    return SensitivityResponse(s, mm, Q, false).at(w);
}

Sensitivities sensitivities_from_h(const Spec& s, const ModelMatching& mm, const StateSpace& H, double w) {
    return SensitivityResponse(s, mm, H, true).at(w);
}

SensitivityResponse::SensitivityResponse(const Spec& spec, const ModelMatching& mm, const StateSpace& k, bool from_h)
    : spec_(spec), gi_(mm.Ginv), egi_(mm.EGinv), k_(k), from_h_(from_h) {}

Sensitivities SensitivityResponse::at(double w) const {
    const CMat Gi = gi_.at_w(w), EGi = egi_.at_w(w), k = k_.at_w(w);
    return from_h_ ? sensitivities_h_at(spec_, Gi, EGi, k, w) : sensitivities_q_at(spec_, Gi, EGi, k, w);
}

namespace {
// A minimal realization of G that keeps the closed loop's norm: minreal's staircase tolerance is
// relative to ||[A B]||, and a controller with poles near -3e6 and a DC gain 1e5 times below its
// feedthrough (E = 1e7 N/m, rho = 1e-6) lost, at the default tolerance, the state of Hankel value
// 9e-6 that carries Q_zz(0): the loop from that Q had ||W1f S_ff|| 14.5 where K's has 0.100.
// H at that tolerance (order 4 instead of 6) gave a loop norm of 0.129 for 0.100. Tighter
// tolerances are tried in turn; G as it is when none keeps the norm to 1e-3 relative. (Rounding
// alone moves the norm of H's loop, closed through E G^-1, by 1e-5 .. 2e-4 relative: measured at
// E = 1e6 and 1e7 N/m; a dropped state that matters moves it by 30 % and more.)
template <class LoopOf>
StateSpace minimal_keeping_norm(const StateSpace& G, double norm, const LoopOf& loop_of) {
    for (double tol : {0.0, 1e-13, 1e-14, 1e-15}) {
        const StateSpace R = minreal(G, tol);
        if (R.nx() == G.nx()) return G;
        const StateSpace cl = loop_of(R);
        if (is_stable(cl) && std::abs(hinf_norm(cl).value - norm) <= 1e-3 * norm) return R;
    }
    return G;
}
}  // namespace

ContinuousDesign design_continuous(const Spec& s) {
    const auto t0 = std::chrono::steady_clock::now();
    ContinuousDesign d;
    d.mm = build_model_matching(s);
    HinfOptions o;
    o.gamma_rel_tol = s.gamma_rel_tol;
    o.backoff = s.backoff;
    d.hinf = hinf_synthesize(d.mm.P, d.mm.nmeas, d.mm.ncon, o);
    const double g = d.hinf.gamma_achieved;
    const ModelMatching& mm = d.mm;
    d.Q = minimal_keeping_norm(d.hinf.K, g, [&](const StateSpace& q) { return lft(mm.P, q, mm.nmeas, mm.ncon); });
    // H's loop through eq 11 (Q = H (I + E G^-1 H)^-1), so the same norm must come back
    d.H = minimal_keeping_norm(compensator_from_q(mm, d.Q), g, [&](const StateSpace& h) {
        return lft(mm.P, feedback(h, mm.EGinv, -1), mm.nmeas, mm.ncon);
    });
    d.synthesis_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return d;
}

}  // namespace hc
