// norms.cpp: see norms.hpp.
#include "norms.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "ss_ops.hpp"

namespace hc {

FreqResp::FreqResp(const StateSpace& Gin) : ts_(Gin.ts) {
    check_ss(Gin, "FreqResp");
    const StateSpace G = scale_states(Gin);  // diagonal similarity first: see norms.hpp
    D_ = G.D;
    if (G.nx() == 0) {
        H_ = Mat(0, 0);
        Bt_ = Mat(0, G.nu());
        Ct_ = Mat(G.ny(), 0);
        return;
    }
    Eigen::HessenbergDecomposition<Mat> hd(G.A);
    const Mat Q = hd.matrixQ();
    H_ = hd.matrixH();
    Bt_ = Q.transpose() * G.B;
    Ct_ = G.C * Q;
}

namespace {
inline double mag2(cplx a) { return a.real() * a.real() + a.imag() * a.imag(); }
}  // namespace

CMat FreqResp::at_s(cplx s) const {
    const Eigen::Index n = H_.rows(), m = Bt_.cols();
    // (s I - H) X = Bt, row-major copies so that the row operations are contiguous
    Eigen::Matrix<cplx, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M = -H_.cast<cplx>(), X = Bt_.cast<cplx>();
    M.diagonal().array() += s;
    // Upper Hessenberg LU with partial pivoting between rows k and k+1.
    for (Eigen::Index k = 0; k + 1 < n; ++k) {
        if (mag2(M(k + 1, k)) > mag2(M(k, k))) {
            M.row(k).swap(M.row(k + 1));
            X.row(k).swap(X.row(k + 1));
        }
        if (M(k + 1, k) == 0.0) continue;
        const cplx l = M(k + 1, k) / M(k, k);
        cplx* r1 = &M(k + 1, 0);
        const cplx* r0 = &M(k, 0);
        for (Eigen::Index j = k; j < n; ++j) r1[j] -= l * r0[j];
        cplx* x1 = &X(k + 1, 0);
        const cplx* x0 = &X(k, 0);
        for (Eigen::Index j = 0; j < m; ++j) x1[j] -= l * x0[j];
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {
        if (M(i, i) == 0.0) throw NumericsError("FreqResp: evaluation point is a pole of the system");
        cplx* xi = &X(i, 0);
        for (Eigen::Index j = i + 1; j < n; ++j) {
            const cplx mij = M(i, j);
            const cplx* xj = &X(j, 0);
            for (Eigen::Index c = 0; c < m; ++c) xi[c] -= mij * xj[c];
        }
        for (Eigen::Index c = 0; c < m; ++c) xi[c] /= M(i, i);
    }
    CMat out = D_.cast<cplx>();
    out.noalias() += Ct_.cast<cplx>() * X;
    return out;
}

CMat FreqResp::at_w(double w) const {
    if (ts_ > 0.0) return at_s(std::polar(1.0, w * ts_));
    return at_s(cplx(0.0, w));
}

double sigma_max(const CMat& M) {
    if (M.size() == 0) return 0.0;
    // the largest eigenvalue of the smaller Gram matrix: sigma_max to a relative error of a few
    // eps (the squaring costs accuracy only in the small singular values), at a sixth of a
    // JacobiSVD's time on the 6 x 4 weighted channels (measured)
    const CMat g = M.cols() <= M.rows() ? CMat(M.adjoint() * M) : CMat(M * M.adjoint());
    const Eigen::SelfAdjointEigenSolver<CMat> es(g, Eigen::EigenvaluesOnly);
    return std::sqrt(std::max(0.0, es.eigenvalues()(g.rows() - 1)));
}

CMat transfer_at(const StateSpace& Gin, cplx p) {
    check_ss(Gin, "transfer_at");
    const StateSpace G = scale_states(Gin);
    CMat h = G.D.cast<cplx>();
    const auto n = G.nx();
    if (n == 0 || G.nu() == 0 || G.ny() == 0) return h;
    CMat m = -G.A.cast<cplx>();
    m.diagonal().array() += p;
    Eigen::PartialPivLU<CMat> lu(m);
    const CMat x = lu.solve(G.B.cast<cplx>());
    if (!x.allFinite()) throw NumericsError("transfer_at: evaluation point is a pole of the system");
    return h + G.C.cast<cplx>() * x;
}

Mat dc_gain(const StateSpace& Gin) {
    check_ss(Gin, "dc_gain");
    const StateSpace G = scale_states(Gin);
    const auto n = G.nx();
    if (n == 0 || G.nu() == 0) return G.D;
    const Mat I = Mat::Identity(n, n);
    const Mat m = G.is_discrete() ? Mat(I - G.A) : Mat(-G.A);
    // slow poles (z ~ 1 - 1e-5) make I - A badly scaled but regular: solve, then check the residual
    Eigen::PartialPivLU<Mat> lu(m);
    const Mat x = lu.solve(G.B);
    if (!x.allFinite() || (m * x - G.B).norm() > 1e-9 * (m.norm() * x.norm() + G.B.norm()))
        throw NumericsError("dc_gain: the system has a pole at DC (z = 1, s = 0)");
    return G.D + G.C * x;
}

CVec poles(const StateSpace& G) {
    check_ss(G, "poles");
    return eigenvalues(G.A);  // of the scaled A: see linalg.hpp
}

bool is_stable(const StateSpace& G, double margin) {
    const CVec p = poles(G);
    for (Eigen::Index i = 0; i < p.size(); ++i) {
        if (G.is_discrete() ? !(std::abs(p(i)) < 1.0 - margin) : !(p(i).real() < -margin)) return false;
    }
    return true;
}

NormResult hinf_norm(const StateSpace& Gin, double rel_tol) {
    check_ss(Gin, "hinf_norm");
    if (!is_stable(Gin)) throw NumericsError("hinf_norm: system is not stable (the H-infinity norm is infinite)");
    const bool disc = Gin.is_discrete();
    const StateSpace G = disc ? scale_states(bilinear_d2c(scale_states(Gin))) : scale_states(Gin);
    const double alpha = disc ? 2.0 / Gin.ts : 0.0;
    auto to_w = [&](double wc) {
        if (!disc) return wc;
        if (std::isinf(wc)) return M_PI / Gin.ts;
        return 2.0 / Gin.ts * std::atan(wc / alpha);
    };
    NormResult r;
    r.value = sigma_max(G.D.cast<cplx>());
    r.peak_w = std::numeric_limits<double>::infinity();
    const auto n = G.nx();
    if (n == 0 || G.nu() == 0 || G.ny() == 0) {
        r.peak_w = to_w(r.peak_w);
        return r;
    }
    // The values are those of the system itself: for a discrete one at z = (alpha + j w) / (alpha - j w)
    // (the unit-circle point of w-plane frequency w), not of its w-plane image, whose evaluation
    // near z = -1 (poles there make I + A nearly singular in the map) read up to 1.6e-3 high on
    // the sampled loops. The w-plane system serves the Hamiltonian test alone.
    const FreqResp fr(disc ? scale_states(Gin) : G);
    auto try_w = [&](double w) {
        const double s = sigma_max(disc ? fr.at_s(std::isinf(w) ? cplx(-1.0, 0.0) : cplx(alpha, w) / cplx(alpha, -w)) : fr.at_w(w));
        if (s > r.value) {
            r.value = s;
            r.peak_w = w;
        }
        return s;
    };
    try_w(0.0);
    const CVec p = poles(G);
    double pmin = std::numeric_limits<double>::infinity(), pmax = 0.0;
    for (Eigen::Index i = 0; i < p.size(); ++i) {
        const double a = std::abs(p(i));
        try_w(a);
        if (a > 0.0) pmin = std::min(pmin, a);
        pmax = std::max(pmax, a);
    }
    // A coarse logarithmic sweep (10 points per decade, 0.1 min|p| to 10 max|p|) makes the starting
    // bound robust for badly scaled systems; the Hamiltonian iteration below then refines it.
    if (pmax > 0.0)
        for (double w = 0.1 * pmin; w <= 10.0 * pmax; w *= std::pow(10.0, 0.1)) try_w(w);
    const Mat& A = G.A;
    const Mat& B = G.B;
    const Mat& C = G.C;
    const Mat& D = G.D;
    const auto m = G.nu(), q = G.ny();
    // a local refinement around the peak (golden section in log w over one sweep step each side):
    // where the eigenvalue test sees no crossing of a flat peak, the bound sits on a sweep point.
    // Refining before the test makes its first Hamiltonian usually the certificate (measured on
    // the paper's spec: 88 eigenvalue problems for its 81 norms instead of 215); after a test
    // that raised the bound, the new peak is refined in turn. The bracket ends at 1e-9 in log w:
    // near a peak sigma is quadratic in w, so the value is then exact to far below rounding.
    auto refine = [&] {
        if (std::isfinite(r.peak_w) && r.peak_w > 0.0) {
            const double gr = (std::sqrt(5.0) - 1.0) / 2.0;
            double a = std::log(r.peak_w) - 0.1 * std::log(10.0), b = std::log(r.peak_w) + 0.1 * std::log(10.0);
            double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
            double f1 = try_w(std::exp(x1)), f2 = try_w(std::exp(x2));
            for (int it = 0; it < 60 && b - a > 1e-9; ++it) {
                if (f1 > f2) {
                    b = x2; x2 = x1; f2 = f1; x1 = b - gr * (b - a); f1 = try_w(std::exp(x1));
                } else {
                    a = x1; x1 = x2; f1 = f2; x2 = a + gr * (b - a); f2 = try_w(std::exp(x2));
                }
            }
        }
    };
    refine();
    for (int it = 0; it < 60; ++it) {
        if (r.value == 0.0) break;
        const double g = (1.0 + 2.0 * rel_tol) * r.value;
        // H = [A + B R^-1 D^T C, B R^-1 B^T; -C^T (I + D R^-1 D^T) C, -(A + B R^-1 D^T C)^T],
        // R = g^2 I - D^T D: j w is an eigenvalue iff g is a singular value of G(j w).
        const Mat R = g * g * Mat::Identity(m, m) - D.transpose() * D;
        Eigen::LLT<Mat> llt(R);
        const Mat F = A + B * llt.solve(D.transpose() * C);
        Mat H(2 * n, 2 * n);
        H << F, B * llt.solve(B.transpose()),
            -C.transpose() * (Mat::Identity(q, q) + D * llt.solve(D.transpose())) * C, -F.transpose();
        // eigenvalues of the scaled H (a similarity: the same eigenvalues, computed accurately)
        const CVec ev = eigenvalues(H);
        std::vector<double> ws;
        const double hscale = H.norm();
        for (Eigen::Index i = 0; i < ev.size(); ++i) {
            // lenient on purpose (see norms.hpp): a candidate costs one evaluation, a missed one
            // the peak (the w-plane Hamiltonians of the sampled loops put their imaginary-axis
            // eigenvalues up to 1e-3 |l| off the axis)
            const double tol = 1e-2 * std::abs(ev(i)) + 1e-13 * hscale + 1e-300;
            if (std::abs(ev(i).real()) <= tol && ev(i).imag() >= 0.0) ws.push_back(ev(i).imag());
        }
        if (ws.empty()) break;
        std::sort(ws.begin(), ws.end());
        const double before = r.value;
        if (ws.size() == 1) {
            try_w(ws[0]);
        } else {
            for (double w : ws) try_w(w);  // the candidates themselves, then the midpoints
            for (size_t i = 0; i + 1 < ws.size(); ++i) {
                const double lo = ws[i], hi = ws[i + 1];
                try_w(lo > 0.0 ? std::sqrt(lo * hi) : 0.5 * hi);
            }
        }
        if (!(r.value > before)) break;
        refine();
    }
    r.peak_w = to_w(r.peak_w);
    return r;
}

double h2_norm(const StateSpace& G) {
    check_ss(G, "h2_norm");
    if (!is_stable(G)) throw NumericsError("h2_norm: system is not stable");
    if (G.is_discrete()) {
        const Mat P = dlyap(G.A, G.B * G.B.transpose());
        return std::sqrt(std::max(0.0, (G.C * P * G.C.transpose() + G.D * G.D.transpose()).trace()));
    }
    if (G.D.norm() != 0.0) throw NumericsError("h2_norm: continuous system with D != 0 has infinite H2 norm");
    const Mat P = lyap(G.A, G.B * G.B.transpose());
    return std::sqrt(std::max(0.0, (G.C * P * G.C.transpose()).trace()));
}

namespace {
// Square-root factor R with R R^T = P for symmetric P >= 0 (negative rounding clipped to 0).
Mat sqrt_factor(const Mat& P) {
    Eigen::SelfAdjointEigenSolver<Mat> es(0.5 * (P + P.transpose()));
    Vec d = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    return es.eigenvectors() * d.asDiagonal();
}
}  // namespace

Vec hankel_sv(const StateSpace& G) {
    check_ss(G, "hankel_sv");
    if (!is_stable(G)) throw NumericsError("hankel_sv: system is not stable");
    if (G.nx() == 0) return Vec(0);
    Mat P, Q;
    if (G.is_discrete()) {
        P = dlyap(G.A, G.B * G.B.transpose());
        Q = dlyap(G.A.transpose(), G.C.transpose() * G.C);
    } else {
        P = lyap(G.A, G.B * G.B.transpose());
        Q = lyap(G.A.transpose(), G.C.transpose() * G.C);
    }
    const Mat M = sqrt_factor(Q).transpose() * sqrt_factor(P);
    Eigen::JacobiSVD<Mat> svd(M);
    return svd.singularValues();
}

}  // namespace hc
