// reduce.cpp: see reduce.hpp.
#include "codegen/reduce/reduce.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>

#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"

namespace hc::red {

namespace {

[[noreturn]] void fail(const char* where, const std::string& what) {
    throw std::runtime_error(std::string("codegen/reduce/reduce.cpp: ") + where + ": " + what);
}

// Controllability and observability gramians: A P A' - P + B B' = 0, A' Q A - Q + C' C = 0
// (discrete), A P + P A' + B B' = 0, A' Q + Q A + C' C = 0 (continuous); codegen/lib's
// Bartels-Stewart solvers.
std::pair<MatrixXd, MatrixXd> gramians_of(const StateSpace& g) {
    const MatrixXd bb = g.B * g.B.transpose(), cc = g.C.transpose() * g.C;
    if (g.is_discrete()) return {hc::dlyap(g.A, bb), hc::dlyap(g.A.transpose(), cc)};
    return {hc::lyap(g.A, bb), hc::lyap(g.A.transpose(), cc)};
}

// A realization of g whose gramians are well scaled, and them. Why: the gramians of a badly
// scaled realization (a closed loop with poles at |z| = 0.9999 has P with eigenvalues from 1e-10
// to 5e11 and negative ones of -1e-6) determine their small eigen-directions only to
// eps * ||P|| absolute, so the weak Hankel directions, and every truncation built on them, move
// with any change of rounding (a different Lyapunov solver moved the emitted gamma by 1 %). A
// diagonal state scaling (scale_states, powers of 2, exact) first makes P and Q comparable in
// every direction; the square-root balancing below then works on factors of the scaled gramians,
// which is algebraically the same balanced realization and numerically a well-conditioned one.
struct ScaledGramians {
    StateSpace g;      // scale_states(input)
    MatrixXd p, q;     // its gramians
};
ScaledGramians scaled_gramians(const StateSpace& in) {
    ScaledGramians r;
    r.g = hc::scale_states(in);
    if (!hc::is_stable(r.g)) fail("gramians", "system is unstable; split it first");
    std::tie(r.p, r.q) = gramians_of(r.g);
    return r;
}

// Square-root factor L with X ~= L L' (negative eigenvalues from round-off clamped to 0).
MatrixXd sqrt_factor(const MatrixXd& x) {
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(0.5 * (x + x.transpose()));
    const VectorXd ev = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    return es.eigenvectors() * ev.asDiagonal();
}

struct Projection {
    MatrixXd T, Ti;
    VectorXd sv;
};

Projection balancing_projection(const MatrixXd& p, const MatrixXd& q, int order) {
    const MatrixXd lc = sqrt_factor(p), lo = sqrt_factor(q);
    Eigen::JacobiSVD<MatrixXd> svd(lo.transpose() * lc, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Projection pr;
    pr.sv = svd.singularValues();
    const int n = static_cast<int>(pr.sv.size());
    if (order < 0 || order > n) fail("balance", "order out of range");
    for (int i = 0; i < order; ++i)
        if (!(pr.sv(i) > 0.0)) fail("balance", "requested order exceeds the numerically minimal order");
    const VectorXd is = pr.sv.head(order).cwiseSqrt().cwiseInverse();
    pr.T = lc * svd.matrixV().leftCols(order) * is.asDiagonal();
    pr.Ti = is.asDiagonal() * svd.matrixU().leftCols(order).transpose() * lo.transpose();
    return pr;
}

StateSpace project(const StateSpace& g, const Projection& pr) {
    StateSpace r;
    r.ts = g.ts;
    r.A = pr.Ti * g.A * pr.T;
    r.B = pr.Ti * g.B;
    r.C = g.C * pr.T;
    r.D = g.D;
    return r;
}

int minimal_order(const VectorXd& sv) {
    if (sv.size() == 0) return 0;
    const double tol = std::max(1e-13 * sv(0), 1e-300);
    int n = 0;
    while (n < sv.size() && sv(n) > tol) ++n;
    return n;
}

StateSpace residualize(const StateSpace& b, int order) {
    const int n = static_cast<int>(b.nx()), m = n - order;
    if (m == 0) return b;
    const MatrixXd A11 = b.A.topLeftCorner(order, order), A12 = b.A.topRightCorner(order, m);
    const MatrixXd A21 = b.A.bottomLeftCorner(m, order), A22 = b.A.bottomRightCorner(m, m);
    const MatrixXd B1 = b.B.topRows(order), B2 = b.B.bottomRows(m);
    const MatrixXd C1 = b.C.leftCols(order), C2 = b.C.rightCols(m);
    // discrete: x2 = (I - A22)^-1 (A21 x1 + B2 u); continuous: x2 = -A22^-1 (A21 x1 + B2 u)
    const MatrixXd M = b.is_discrete() ? MatrixXd(MatrixXd::Identity(m, m) - A22) : MatrixXd(-A22);
    Eigen::FullPivLU<MatrixXd> lu(M);
    if (!lu.isInvertible()) fail("balanced_spa", "residualized block has a pole at DC");
    // order 0 (a static result): A21 has no columns, hc::lu_solve skips Eigen's solve (UBSan)
    const MatrixXd X21 = hc::lu_solve(lu, m, A21), X2u = hc::lu_solve(lu, m, B2);
    StateSpace r;
    r.ts = b.ts;
    r.A = A11 + A12 * X21;
    r.B = B1 + A12 * X2u;
    r.C = C1 + C2 * X21;
    r.D = b.D + C2 * X2u;
    return r;
}

}  // namespace

VectorXd hankel_sv(const StateSpace& g) { return BalancedOrders(g).hsv(); }

StateSpace balanced_truncation(const StateSpace& g, int order) {
    if (order == 0 || g.nx() == 0) return hc::gain(g.D, g.ts);  // no gramians: any g
    return BalancedOrders(g).truncation(order);
}

StateSpace balanced_realization(const StateSpace& g) { return BalancedOrders(g).realization(); }

StateSpace balanced_spa(const StateSpace& g, int order) { return BalancedOrders(g).spa(order); }

namespace {

// K with its states scaled as in the scaled closed loop, and the K blocks of that loop's
// gramians (the reasons as for scaled_gramians: the loop's scaling, restricted to K's states, is
// a diagonal similarity of K alone, and the K blocks of the scaled loop's gramians are K's
// closed-loop gramians in that realization).
struct ScaledClosedLoop {
    StateSpace k;
    MatrixXd p, q;
    VectorXd t;  // K's state scaling: x_K = diag(t) x_K~
};
ScaledClosedLoop scaled_closed_loop(const StateSpace& k, const StateSpace& g22) {
    const int nm = static_cast<int>(k.nu()), nc = static_cast<int>(k.ny());
    if (g22.nu() != nc || g22.ny() != nm) fail("closed_loop_gramians", "g22 size does not match K");
    // The loop u = K m, m = g22 u with exogenous w_m added to m and w_u added to u; outputs the
    // loop signals m and u. Inputs of the open interconnection: [w_m; w_u; u], outputs
    // [m_tot; u_tot; m_tot] with u_tot = u + w_u, m_tot = g22 u_tot + w_m.
    const int ng = static_cast<int>(g22.nx());
    StateSpace po;
    po.ts = std::max(k.ts, g22.ts);
    po.A = g22.A;
    po.B = MatrixXd::Zero(ng, nm + 2 * nc);
    po.B.middleCols(nm, nc) = g22.B;
    po.B.rightCols(nc) = g22.B;
    po.C = MatrixXd::Zero(2 * nm + nc, ng);
    po.C.topRows(nm) = g22.C;
    po.C.bottomRows(nm) = g22.C;
    po.D = MatrixXd::Zero(2 * nm + nc, nm + 2 * nc);
    for (int r : {0, nm + nc}) {
        po.D.block(r, 0, nm, nm) = MatrixXd::Identity(nm, nm);
        po.D.block(r, nm, nm, nc) = g22.D;
        po.D.block(r, nm + nc, nm, nc) = g22.D;
    }
    po.D.block(nm, nm, nc, nc) = MatrixXd::Identity(nc, nc);
    po.D.block(nm, nm + nc, nc, nc) = MatrixXd::Identity(nc, nc);
    StateSpace kk = k;
    kk.ts = po.ts;  // equal within the lib's tolerance (lft checks it); the loop's step
    const StateSpace cl = hc::lft(po, kk, nm, nc);
    VectorXd t;
    const StateSpace cls = hc::scale_states(cl, &t);
    if (!hc::is_stable(cls)) fail("closed_loop_gramians", "the loop with K is unstable");
    const auto nk = k.nx();
    const auto [p, q] = gramians_of(cls);
    ScaledClosedLoop r;
    r.t = t.tail(nk);
    r.k = k;
    r.k.A = r.t.cwiseInverse().asDiagonal() * k.A * r.t.asDiagonal();
    r.k.B = r.t.cwiseInverse().asDiagonal() * k.B;
    r.k.C = k.C * r.t.asDiagonal();
    r.p = p.bottomRightCorner(nk, nk);
    r.q = q.bottomRightCorner(nk, nk);
    return r;
}

}  // namespace

std::pair<MatrixXd, MatrixXd> closed_loop_gramians(const StateSpace& k, const StateSpace& g22) {
    const ScaledClosedLoop s = scaled_closed_loop(k, g22);
    const VectorXd ti = s.t.cwiseInverse();
    return {s.t.asDiagonal() * s.p * s.t.asDiagonal(), ti.asDiagonal() * s.q * ti.asDiagonal()};
}

VectorXd closed_loop_hsv(const StateSpace& k, const StateSpace& g22) { return ClosedLoopOrders(k, g22).hsv(); }

StateSpace closed_loop_reduction(const StateSpace& k, const StateSpace& g22, int order) {
    if (order == 0 || k.nx() == 0) return hc::gain(k.D, k.ts);  // no loop gramians: any loop
    return ClosedLoopOrders(k, g22).reduction(order);
}

BalancedOrders::BalancedOrders(const StateSpace& g) : in_(g) {
    if (g.nx() == 0) return;
    ScaledGramians sg = scaled_gramians(g);
    g_ = std::move(sg.g);
    p_ = std::move(sg.p);
    q_ = std::move(sg.q);
}

VectorXd BalancedOrders::hsv() const {
    if (in_.nx() == 0) return VectorXd(0);
    return balancing_projection(p_, q_, 0).sv;
}

StateSpace BalancedOrders::truncation(int order) const {
    if (order == 0 || in_.nx() == 0) return hc::gain(in_.D, in_.ts);
    return project(g_, balancing_projection(p_, q_, order));
}

StateSpace BalancedOrders::realization() const {
    if (in_.nx() == 0) return in_;
    const Projection full = balancing_projection(p_, q_, 0);
    return project(g_, balancing_projection(p_, q_, minimal_order(full.sv)));
}

StateSpace BalancedOrders::spa(int order) const {
    const StateSpace b = realization();
    if (order > b.nx()) fail("balanced_spa", "order exceeds the numerically minimal order");
    return residualize(b, order);
}

ClosedLoopOrders::ClosedLoopOrders(const StateSpace& k, const StateSpace& g22) : in_(k) {
    if (k.nx() == 0) return;
    ScaledClosedLoop s = scaled_closed_loop(k, g22);
    k_ = std::move(s.k);
    p_ = std::move(s.p);
    q_ = std::move(s.q);
}

VectorXd ClosedLoopOrders::hsv() const {
    if (in_.nx() == 0) return VectorXd(0);
    return balancing_projection(p_, q_, 0).sv;
}

StateSpace ClosedLoopOrders::reduction(int order) const {
    if (order == 0 || in_.nx() == 0) return hc::gain(in_.D, in_.ts);
    return project(k_, balancing_projection(p_, q_, order));
}

StateSpace modal_form(const StateSpace& g) {
    const int n = static_cast<int>(g.nx());
    if (n == 0) return g;
    Eigen::EigenSolver<MatrixXd> es(g.A);
    const Eigen::VectorXcd ev = es.eigenvalues();
    const Eigen::MatrixXcd V = es.eigenvectors();
    std::vector<int> idx(n);
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](int a, int b) {
        if (std::abs(ev(a)) != std::abs(ev(b))) return std::abs(ev(a)) < std::abs(ev(b));
        if (ev(a).real() != ev(b).real()) return ev(a).real() < ev(b).real();
        return ev(a).imag() > ev(b).imag();
    });
    MatrixXd T(n, n);
    int col = 0;
    std::vector<int> block_of(n, 0);
    int nblocks = 0;
    std::vector<bool> used(n, false);
    for (int i : idx) {
        if (used[i]) continue;
        used[i] = true;
        if (std::abs(ev(i).imag()) <= 1e-12 * std::max(1.0, std::abs(ev(i)))) {
            block_of[col] = nblocks++;
            T.col(col++) = V.col(i).real().normalized();
        } else {
            // find the conjugate partner
            int j = -1;
            double bestd = 1e300;
            for (int c = 0; c < n; ++c)
                if (!used[c] && std::abs(ev(c) - std::conj(ev(i))) < bestd) { bestd = std::abs(ev(c) - std::conj(ev(i))); j = c; }
            if (j < 0) fail("modal_form", "unpaired complex eigenvalue");
            used[j] = true;
            const int p = ev(i).imag() > 0 ? i : j;
            Eigen::VectorXcd v = V.col(p);
            const double s = v.norm();
            block_of[col] = nblocks;
            T.col(col++) = v.real() / s;
            block_of[col] = nblocks++;
            T.col(col++) = v.imag() / s;
        }
    }
    Eigen::FullPivLU<MatrixXd> lu(T);
    if (!lu.isInvertible() || lu.rcond() < 1e-12) fail("modal_form", "eigenvector basis is ill-conditioned (near-defective A)");
    const MatrixXd Ti = lu.inverse();
    StateSpace m;
    m.ts = g.ts;
    m.A = Ti * g.A * T;
    m.B = Ti * g.B;
    m.C = g.C * T;
    m.D = g.D;
    // entries outside the 1x1 / 2x2 blocks are round-off: make them exact zeros
    for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c)
            if (block_of[r] != block_of[c]) m.A(r, c) = 0.0;
    return m;
}

Split split_stable(const StateSpace& g) {
    const StateSpace m = modal_form(g);
    const int n = static_cast<int>(m.nx());
    std::vector<int> st, un;
    // modal_form keeps 1x1 / 2x2 blocks; walk them
    int i = 0;
    while (i < n) {
        const int bs = (i + 1 < n && m.A(i + 1, i) != 0.0) ? 2 : 1;
        const std::complex<double> lam = bs == 1 ? std::complex<double>(m.A(i, i), 0.0)
                                                 : std::complex<double>(m.A(i, i), std::sqrt(std::abs(m.A(i, i + 1) * m.A(i + 1, i))));
        const bool stable = g.is_discrete() ? std::abs(lam) < 1.0 : lam.real() < 0.0;
        for (int b = 0; b < bs; ++b) (stable ? st : un).push_back(i + b);
        i += bs;
    }
    auto pick = [&](const std::vector<int>& ix, bool with_d) {
        StateSpace s;
        s.ts = g.ts;
        const int k = static_cast<int>(ix.size());
        s.A.resize(k, k);
        s.B.resize(k, m.nu());
        s.C.resize(m.ny(), k);
        for (int r = 0; r < k; ++r) {
            for (int c = 0; c < k; ++c) s.A(r, c) = m.A(ix[r], ix[c]);
            s.B.row(r) = m.B.row(ix[r]);
            s.C.col(r) = m.C.col(ix[r]);
        }
        s.D = with_d ? m.D : MatrixXd::Zero(m.ny(), m.nu());
        return s;
    };
    return {pick(st, true), pick(un, false)};
}

StateSpace add(const StateSpace& g1, const StateSpace& g2) {
    StateSpace s = hc::append(g1, g2);
    MatrixXd in(g1.nu() + g2.nu(), g1.nu());
    in << MatrixXd::Identity(g1.nu(), g1.nu()), MatrixXd::Identity(g1.nu(), g1.nu());
    MatrixXd out(g1.ny(), g1.ny() + g2.ny());
    out << MatrixXd::Identity(g1.ny(), g1.ny()), MatrixXd::Identity(g1.ny(), g1.ny());
    s.B = s.B * in;
    s.C = out * s.C;
    s.D = out * s.D * in;
    return s;
}

}  // namespace hc::red
