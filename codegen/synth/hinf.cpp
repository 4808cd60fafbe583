// hinf.cpp: see hinf.hpp for the problem, method and error contract.
#include "hinf.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "norms.hpp"
#include "ss_ops.hpp"

namespace hc {

namespace {

struct Scaled {
    // Normalized plant (D12 = [0; I], D21 = [0 I], D22 = 0) and the maps back.
    Mat A, B1, B2, C1, C2, D11, D12, D21;
    Mat Tu;  // u = Tu u~
    Mat Ty;  // y~ = Ty y
    Eigen::Index n, m1, m2, p1, p2;
};

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

// The normalized plant's states scaled by a diagonal similarity (powers of 2, Parlett-Reinsch
// on the system matrix [A B1 B2; C1 C2 0]: ss_ops scale_states()). The controller's input-output map
// does not depend on the plant's state coordinates, so nothing is mapped back. Why: the D12
// scaling multiplies B2 by 1/sigma(D12) (~1e6 for the paper's rho) and a stiff surface puts
// E ~ 1e6 into C2 and into the couplings of the force weight; the Hamiltonians built from that
// realization lost the feasibility test (sampled design at E = 1e6 N/m: "Fl(P, K) not stable",
// at 1e7: no feasible gamma, at 1e5: X not positive semidefinite at 1.001 gamma_opt).
void balance_states(Scaled& s) {
    if (s.n == 0) return;
    StateSpace g;
    g.A = s.A;
    g.B.resize(s.n, s.m1 + s.m2);
    g.B << s.B1, s.B2;
    g.C.resize(s.p1 + s.p2, s.n);
    g.C << s.C1, s.C2;
    g.D = Mat::Zero(s.p1 + s.p2, s.m1 + s.m2);
    const StateSpace b = scale_states(g);
    s.A = b.A;
    s.B1 = b.B.leftCols(s.m1);
    s.B2 = b.B.rightCols(s.m2);
    s.C1 = b.C.topRows(s.p1);
    s.C2 = b.C.bottomRows(s.p2);
}

Scaled normalize(const StateSpace& P, int nmeas, int ncon) {
    check_ss(P, "hinf");
    if (P.is_discrete()) throw NumericsError("hinf: the plant must be continuous (map a discrete plant to the w-plane first)");
    Scaled s;
    s.n = P.nx();
    s.m2 = ncon;
    s.p2 = nmeas;
    s.m1 = P.nu() - ncon;
    s.p1 = P.ny() - nmeas;
    if (ncon < 1 || nmeas < 1 || s.m1 < 0 || s.p1 < 0)
        throw NumericsError("hinf: nmeas/ncon do not fit the plant's outputs/inputs");
    const Mat B1 = P.B.leftCols(s.m1), B2 = P.B.rightCols(s.m2);
    const Mat C1 = P.C.topRows(s.p1), C2 = P.C.bottomRows(s.p2);
    const Mat D11 = P.D.topLeftCorner(s.p1, s.m1), D12 = P.D.topRightCorner(s.p1, s.m2);
    const Mat D21 = P.D.bottomLeftCorner(s.p2, s.m1);
    if (s.p1 < s.m2)
        throw HinfAssumptionError("hinf assumption violated: D12 does not have full column rank (fewer error outputs than controls)");
    if (s.m1 < s.p2)
        throw HinfAssumptionError("hinf assumption violated: D21 does not have full row rank (fewer disturbances than measurements)");
    // D12 = U S V^T (U p1 x p1 full), rank check.
    Eigen::JacobiSVD<Mat> s12(D12, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vec& sv12 = s12.singularValues();
    // Rank: relative to the largest singular value, and (absolute) to the plant scale: the paper's
    // D12 has singular values ~4e-12 of ||C1||, so the absolute floor is 1e-15 of that scale.
    const double pscale = std::max({1.0, P.A.norm(), P.B.norm(), P.C.norm(), P.D.norm()});
    if (!(sv12(0) > 0.0) || sv12(s.m2 - 1) <= 1e-12 * sv12(0) || sv12(s.m2 - 1) <= 1e-15 * pscale)
        throw HinfAssumptionError("hinf assumption violated: D12 does not have full column rank (singular values " +
                                  fmt(sv12(0)) + " ... " + fmt(sv12(s.m2 - 1)) + ")");
    Eigen::JacobiSVD<Mat> s21(D21, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vec& sv21 = s21.singularValues();
    if (!(sv21(0) > 0.0) || sv21(s.p2 - 1) <= 1e-12 * sv21(0) || sv21(s.p2 - 1) <= 1e-15 * pscale)
        throw HinfAssumptionError("hinf assumption violated: D21 does not have full row rank (singular values " +
                                  fmt(sv21(0)) + " ... " + fmt(sv21(s.p2 - 1)) + ")");
    // Uz = [U(:, m2:), U(:, :m2)] so that Uz^T D12 = [0; S V^T].
    const Mat U12 = s12.matrixU();
    Mat Uz(s.p1, s.p1);
    Uz << U12.rightCols(s.p1 - s.m2), U12.leftCols(s.m2);
    s.Tu = s12.matrixV() * sv12.head(s.m2).cwiseInverse().asDiagonal();
    // D21 = U S V^T: Ty = S^-1 U^T; Vw = [V(:, p2:), V(:, :p2)] so that Ty D21 Vw = [0 I].
    s.Ty = sv21.head(s.p2).cwiseInverse().asDiagonal() * s21.matrixU().transpose();
    const Mat V21 = s21.matrixV();
    Mat Vw(s.m1, s.m1);
    Vw << V21.rightCols(s.m1 - s.p2), V21.leftCols(s.p2);
    s.A = P.A;
    s.B1 = B1 * Vw;
    s.B2 = B2 * s.Tu;
    s.C1 = Uz.transpose() * C1;
    s.C2 = s.Ty * C2;
    s.D11 = Uz.transpose() * D11 * Vw;
    s.D12 = Uz.transpose() * D12 * s.Tu;
    s.D21 = s.Ty * D21 * Vw;
    // Clean the exact structure (rounding of order eps in the zero blocks).
    s.D12.topRows(s.p1 - s.m2).setZero();
    s.D12.bottomRows(s.m2) = Mat::Identity(s.m2, s.m2);
    s.D21.leftCols(s.m1 - s.p2).setZero();
    s.D21.rightCols(s.p2) = Mat::Identity(s.p2, s.p2);
    balance_states(s);
    return s;
}

double d11_bound(const Scaled& s) {
    const auto r1 = s.p1 - s.m2, c1 = s.m1 - s.p2;
    const Mat top = s.D11.topRows(r1);      // [D1111 D1112]
    const Mat left = s.D11.leftCols(c1);    // [D1111; D1121]
    auto smax = [](const Mat& M) { return M.size() ? Eigen::JacobiSVD<Mat>(M).singularValues()(0) : 0.0; };
    return std::max(smax(top), smax(left));
}

// gamma -> infinity checks (H2-type Hamiltonians): imaginary-axis zeros and stabilizability.
void check_assumptions(const Scaled& s) {
    const auto n = s.n;
    if (n == 0) return;
    // X side: P12 = (A, B2, C1, D12) with D12 = [0; I]: Ax = A - B2 D12^T C1, Qx = C1^T (I - D12 D12^T) C1.
    const Mat Ax = s.A - s.B2 * s.D12.transpose() * s.C1;
    const Mat Px = Mat::Identity(s.p1, s.p1) - s.D12 * s.D12.transpose();
    Mat Hx(2 * n, 2 * n);
    Hx << Ax, -s.B2 * s.B2.transpose(), -s.C1.transpose() * Px * s.C1, -Ax.transpose();
    try {
        ham_ric(Hx);
    } catch (const RiccatiError& e) {
        if (e.kind() == RiccatiError::kImaginaryAxis)
            throw HinfAssumptionError(
                "hinf assumption violated: [A - jwI, B2; C1, D12] loses column rank on the imaginary axis "
                "(P12 has an invariant zero, or an uncontrollable/unobservable mode, on the imaginary axis)");
        throw HinfAssumptionError("hinf assumption violated: (A, B2) is not stabilizable");
    }
    const Mat Ay = s.A - s.B1 * s.D21.transpose() * s.C2;
    const Mat Py = Mat::Identity(s.m1, s.m1) - s.D21.transpose() * s.D21;
    Mat Hy(2 * n, 2 * n);
    Hy << Ay.transpose(), -s.C2.transpose() * s.C2, -s.B1 * Py * s.B1.transpose(), -Ay;
    try {
        ham_ric(Hy);
    } catch (const RiccatiError& e) {
        if (e.kind() == RiccatiError::kImaginaryAxis)
            throw HinfAssumptionError(
                "hinf assumption violated: [A - jwI, B1; C2, D21] loses row rank on the imaginary axis "
                "(P21 has an invariant zero, or an uncontrollable/unobservable mode, on the imaginary axis)");
        throw HinfAssumptionError("hinf assumption violated: (C2, A) is not detectable");
    }
}

struct Riccatis {
    Mat X, Y, F, L;
    Mat Rinv_unused;
};

// Feasibility at gamma: returns false (with reason) or fills X, Y, F, L.
bool solve_at(const Scaled& s, double g, Riccatis& out, std::string* why) {
    const auto n = s.n, m1 = s.m1, m2 = s.m2, p1 = s.p1, p2 = s.p2;
    const auto m = m1 + m2, p = p1 + p2;
    Mat B(n, m), C(p, n), D1s(p1, m), Ds1(p, m1);
    B << s.B1, s.B2;
    C << s.C1, s.C2;
    D1s << s.D11, s.D12;
    Ds1 << s.D11, s.D21;
    Mat R = D1s.transpose() * D1s;
    R.topLeftCorner(m1, m1) -= g * g * Mat::Identity(m1, m1);
    Mat Rt = Ds1 * Ds1.transpose();
    Rt.topLeftCorner(p1, p1) -= g * g * Mat::Identity(p1, p1);
    Eigen::FullPivLU<Mat> luR(R), luRt(Rt);
    if (!luR.isInvertible() || !luRt.isInvertible()) {
        if (why) *why = "R singular";
        return false;
    }
    // Hx = [A 0; -C1^T C1, -A^T] - [B; -C1^T D1*] R^-1 [D1*^T C1, B^T]
    Mat left(2 * n, m), right(m, 2 * n);
    left << B, -s.C1.transpose() * D1s;
    right << D1s.transpose() * s.C1, B.transpose();
    Mat Hx = Mat::Zero(2 * n, 2 * n);
    Hx.topLeftCorner(n, n) = s.A;
    Hx.bottomLeftCorner(n, n) = -s.C1.transpose() * s.C1;
    Hx.bottomRightCorner(n, n) = -s.A.transpose();
    Hx -= left * luR.solve(right);
    // Jy = [A^T 0; -B1 B1^T, -A] - [C^T; -B1 D*1^T] Rt^-1 [D*1 B1^T, C]
    Mat lefty(2 * n, p), righty(p, 2 * n);
    lefty << C.transpose(), -s.B1 * Ds1.transpose();
    righty << Ds1 * s.B1.transpose(), C;
    Mat Jy = Mat::Zero(2 * n, 2 * n);
    Jy.topLeftCorner(n, n) = s.A.transpose();
    Jy.bottomLeftCorner(n, n) = -s.B1 * s.B1.transpose();
    Jy.bottomRightCorner(n, n) = -s.A;
    Jy -= lefty * luRt.solve(righty);
    try {
        out.X = ham_ric(Hx).X;
        out.Y = ham_ric(Jy).X;
    } catch (const RiccatiError& e) {
        if (why) *why = e.what();
        return false;
    }
    auto psd = [](const Mat& X) {
        if (X.size() == 0) return true;
        Eigen::SelfAdjointEigenSolver<Mat> es(X);
        const double big = es.eigenvalues().cwiseAbs().maxCoeff();
        return es.eigenvalues().minCoeff() >= -(1e-8 * big + 1e-12 * std::max(1.0, big));
    };
    if (!psd(out.X)) {
        if (why) *why = "X not positive semidefinite";
        return false;
    }
    if (!psd(out.Y)) {
        if (why) *why = "Y not positive semidefinite";
        return false;
    }
    if (n > 0) {
        Eigen::EigenSolver<Mat> es(out.X * out.Y, false);
        const double rho = es.eigenvalues().cwiseAbs().maxCoeff();
        if (!(rho < g * g)) {
            if (why) *why = "rho(XY) >= gamma^2";
            return false;
        }
    }
    out.F = -luR.solve(D1s.transpose() * s.C1 + B.transpose() * out.X);
    out.L = -luRt.solve((s.B1 * Ds1.transpose() + out.Y * C.transpose()).transpose()).transpose();
    // Rt is symmetric, so L = -(B1 D*1^T + Y C^T) Rt^-1 = -(Rt^-1 (B1 D*1^T + Y C^T)^T)^T.
    return true;
}

// Glover-Doyle central controller for the normalized plant (Zhou, Doyle, Glover 1996, thm 17.?;
// SLICOT SB10RD).
StateSpace central_normalized(const Scaled& s, double g, const Riccatis& r) {
    const auto n = s.n, m1 = s.m1, m2 = s.m2, p1 = s.p1, p2 = s.p2;
    const auto r1 = p1 - m2, c1 = m1 - p2;
    const Mat D1111 = s.D11.topLeftCorner(r1, c1), D1112 = s.D11.topRightCorner(r1, p2);
    const Mat D1121 = s.D11.bottomLeftCorner(m2, c1), D1122 = s.D11.bottomRightCorner(m2, p2);
    const double g2 = g * g;
    Mat Dh11, Dh12, Dh21;
    {
        const Mat Mr = g2 * Mat::Identity(r1, r1) - D1111 * D1111.transpose();  // r1 x r1
        const Mat Mc = g2 * Mat::Identity(c1, c1) - D1111.transpose() * D1111;  // c1 x c1
        Eigen::LLT<Mat> lr(Mr), lc(Mc);
        if ((r1 > 0 && lr.info() != Eigen::Success) || (c1 > 0 && lc.info() != Eigen::Success))
            throw HinfInfeasible("hinf: gamma below the D11 bound");
        const Mat MrInvD1112 = r1 > 0 ? Mat(lr.solve(D1112)) : Mat(Mat::Zero(0, p2));
        Dh11 = -D1121 * D1111.transpose() * MrInvD1112 - D1122;
        Mat S12 = Mat::Identity(m2, m2) - (c1 > 0 ? Mat(D1121 * lc.solve(D1121.transpose())) : Mat(Mat::Zero(m2, m2)));
        Mat S21 = Mat::Identity(p2, p2) - D1112.transpose() * MrInvD1112;
        Eigen::LLT<Mat> l12(0.5 * (S12 + S12.transpose())), l21(0.5 * (S21 + S21.transpose()));
        if (l12.info() != Eigen::Success || l21.info() != Eigen::Success)
            throw HinfInfeasible("hinf: gamma too small for the feedthrough (D11) part");
        Dh12 = l12.matrixL();                 // Dh12 Dh12^T = S12
        Dh21 = l21.matrixL().transpose();     // Dh21^T Dh21 = S21
    }
    const Mat F12 = r.F.middleRows(c1, p2), F2 = r.F.bottomRows(m2);
    const Mat L12 = r.L.middleCols(r1, m2), L2 = r.L.rightCols(p2);
    Mat B(n, m1 + m2);
    B << s.B1, s.B2;
    const Mat Zinv = Mat::Identity(n, n) - r.Y * r.X / g2;
    Eigen::FullPivLU<Mat> lz(Zinv);
    if (n > 0 && !lz.isInvertible()) throw HinfInfeasible("hinf: I - Y X / gamma^2 is singular");
    auto Z = [&](const Mat& M) { return n > 0 ? Mat(lz.solve(M)) : M; };
    const Mat Bh2 = Z(s.B2 + L12) * Dh12;
    const Mat Ch2 = -Dh21 * (s.C2 + F12);
    const Mat Dh12inv = Dh12.inverse(), Dh21inv = Dh21.inverse();
    const Mat Bh1 = -Z(L2) + Bh2 * Dh12inv * Dh11;
    const Mat Ch1 = F2 + Dh11 * Dh21inv * Ch2;
    const Mat Ah = s.A + B * r.F + Bh1 * Dh21inv * Ch2;
    StateSpace K;
    K.A = Ah;
    K.B = Bh1;
    K.C = Ch1;
    K.D = Dh11;
    return K;
}

StateSpace unscale(const Scaled& s, const StateSpace& Kn, const Mat& D22) {
    StateSpace K0 = scale_io(Kn, s.Tu, s.Ty);
    if (D22.norm() == 0.0) return K0;
    // u = K0 (y - D22 u): negative feedback of K0 with D22.
    return feedback(K0, gain(D22), -1);
}

}  // namespace

StateSpace hinf_central(const StateSpace& P, int nmeas, int ncon, double gamma) {
    Scaled s = normalize(P, nmeas, ncon);
    if (!(gamma > d11_bound(s))) throw HinfInfeasible("hinf: gamma is not above the D11 bound " + fmt(d11_bound(s)));
    Riccatis r;
    std::string why;
    if (!solve_at(s, gamma, r, &why)) throw HinfInfeasible("hinf: gamma = " + fmt(gamma) + " is not feasible: " + why);
    const Mat D22 = P.D.bottomRightCorner(nmeas, ncon);
    return scale_states(unscale(s, central_normalized(s, gamma, r), D22));
}

namespace {
// The bisection of hinf_gamma_opt on the normalized problem.
double gamma_iteration(const Scaled& s, const HinfOptions& opts, int* iterations) {
    Riccatis r;
    // Upper bound: start above the D11 bound, double until feasible.
    double lo = d11_bound(s);
    // First guess: just above the D11 bound, or 1e-3 of the feedthrough scale; small gammas far
    // below the optimum are never tried (there X, Y tend to 0 and their signs are rounding).
    const double dscale = s.D11.size() ? Eigen::JacobiSVD<Mat>(s.D11).singularValues()(0) : 0.0;
    double hi = std::max({lo * (1.0 + 64.0 * opts.gamma_rel_tol), 1e-3 * dscale, 1e-3});
    std::string why;
    int it = 0;
    while (!solve_at(s, hi, r, &why)) {
        lo = hi;
        hi *= 2.0;
        ++it;
        if (hi > opts.gamma_max)
            throw NumericsError("hinf: no feasible gamma below gamma_max = " + fmt(opts.gamma_max) + " (last: " + why + ")");
    }
    // bounded: the tolerance has a floor of 8 ulp (below it hi - lo > tol * hi never ends, as
    // gamma_rel_tol = 1e-17 did) and the bisection at most 200 steps (2^-200 of the bracket)
    const double rel_tol = std::max(opts.gamma_rel_tol, 8.0 * std::numeric_limits<double>::epsilon());
    for (int steps = 0; hi - lo > rel_tol * hi && hi > 1e-12 && steps < 200; ++steps) {
        const double mid = 0.5 * (lo + hi);
        if (solve_at(s, mid, r, nullptr))
            hi = mid;
        else
            lo = mid;
        ++it;
    }
    if (iterations) *iterations = it;
    return hi;
}
}  // namespace

double hinf_gamma_opt(const StateSpace& P, int nmeas, int ncon, const HinfOptions& opts, int* iterations) {
    const Scaled s = normalize(P, nmeas, ncon);
    check_assumptions(s);
    return gamma_iteration(s, opts, iterations);
}

HinfResult hinf_synthesize(const StateSpace& P, int nmeas, int ncon, const HinfOptions& opts) {
    Scaled s = normalize(P, nmeas, ncon);
    check_assumptions(s);
    HinfResult res;
    res.gamma_lower_bound = d11_bound(s);
    Riccatis r;
    std::string why;
    res.gamma_opt = opts.gamma_opt > 0.0 ? opts.gamma_opt : gamma_iteration(s, opts, &res.iterations);
    const double hi = res.gamma_opt;
    res.gamma = (1.0 + opts.backoff) * hi;
    if (!solve_at(s, res.gamma, r, &why))
        throw NumericsError("hinf: backed-off gamma " + fmt(res.gamma) + " is not feasible: " + why);
    const Mat D22 = P.D.bottomRightCorner(nmeas, ncon);
    res.K = unscale(s, central_normalized(s, res.gamma, r), D22);
    if (opts.scale_controller) res.K = scale_states(res.K);
    // Independent verification on the realized controller.
    res.closed_loop = lft(P, res.K, nmeas, ncon);
    res.closed_loop_stable = is_stable(res.closed_loop);
    if (!res.closed_loop_stable)
        throw NumericsError("hinf: verification failed: the closed loop Fl(P, K) of the central controller is not stable");
    res.gamma_achieved = hinf_norm(res.closed_loop, 1e-9).value;
    if (!(res.gamma_achieved <= res.gamma * (1.0 + 1e-6)))
        throw NumericsError("hinf: verification failed: ||Fl(P, K)||_inf = " + fmt(res.gamma_achieved) +
                            " exceeds gamma = " + fmt(res.gamma));
    return res;
}

}  // namespace hc
