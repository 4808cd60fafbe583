// ss_ops.cpp: see ss_ops.hpp.
#include "ss_ops.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>

namespace hc {

void check_ss(const StateSpace& G, const char* who) {
    const auto n = G.A.rows();
    if (G.A.cols() != n || G.B.rows() != n || G.C.cols() != n || G.D.rows() != G.C.rows() ||
        G.D.cols() != G.B.cols()) {
        std::ostringstream m;
        m << who << ": inconsistent state-space sizes (A " << G.A.rows() << "x" << G.A.cols() << ", B "
          << G.B.rows() << "x" << G.B.cols() << ", C " << G.C.rows() << "x" << G.C.cols() << ", D " << G.D.rows()
          << "x" << G.D.cols() << ")";
        throw NumericsError(m.str());
    }
    if (!(G.A.allFinite() && G.B.allFinite() && G.C.allFinite() && G.D.allFinite()))
        throw NumericsError(std::string(who) + ": non-finite entries");
    if (!(G.ts >= 0.0) || !std::isfinite(G.ts)) throw NumericsError(std::string(who) + ": ts must be >= 0");
}

double common_ts(const StateSpace& a, const StateSpace& b, const char* who) {
    if (a.ts == b.ts) return a.ts;
    if (a.nx() == 0 && b.nx() == 0) return std::max(a.ts, b.ts);
    if (a.nx() == 0) return b.ts;
    if (b.nx() == 0) return a.ts;
    if (a.ts > 0 && b.ts > 0 && std::abs(a.ts - b.ts) <= 1e-6 * std::max(a.ts, b.ts)) return a.ts;
    std::ostringstream m;
    m << who << ": systems have different sample times (" << a.ts << " s and " << b.ts << " s)";
    throw NumericsError(m.str());
}

StateSpace gain(const Mat& D, double ts) {
    StateSpace G;
    G.A = Mat(0, 0);
    G.B = Mat(0, D.cols());
    G.C = Mat(D.rows(), 0);
    G.D = D;
    G.ts = ts;
    return G;
}

StateSpace series(const StateSpace& G1, const StateSpace& G2) {
    check_ss(G1, "series");
    check_ss(G2, "series");
    const double ts = common_ts(G1, G2, "series");
    if (G1.ny() != G2.nu()) throw NumericsError("series: outputs of G1 do not match inputs of G2");
    const auto n1 = G1.nx(), n2 = G2.nx();
    StateSpace G;
    G.ts = ts;
    G.A = Mat::Zero(n1 + n2, n1 + n2);
    G.A.topLeftCorner(n1, n1) = G1.A;
    G.A.bottomLeftCorner(n2, n1) = G2.B * G1.C;
    G.A.bottomRightCorner(n2, n2) = G2.A;
    G.B.resize(n1 + n2, G1.nu());
    G.B << G1.B, G2.B * G1.D;
    G.C.resize(G2.ny(), n1 + n2);
    G.C << G2.D * G1.C, G2.C;
    G.D = G2.D * G1.D;
    return G;
}

StateSpace parallel(const StateSpace& G1, const StateSpace& G2) {
    check_ss(G1, "parallel");
    check_ss(G2, "parallel");
    const double ts = common_ts(G1, G2, "parallel");
    if (G1.nu() != G2.nu() || G1.ny() != G2.ny()) throw NumericsError("parallel: systems have different sizes");
    const auto n1 = G1.nx(), n2 = G2.nx();
    StateSpace G;
    G.ts = ts;
    G.A = Mat::Zero(n1 + n2, n1 + n2);
    G.A.topLeftCorner(n1, n1) = G1.A;
    G.A.bottomRightCorner(n2, n2) = G2.A;
    G.B.resize(n1 + n2, G1.nu());
    G.B << G1.B, G2.B;
    G.C.resize(G1.ny(), n1 + n2);
    G.C << G1.C, G2.C;
    G.D = G1.D + G2.D;
    return G;
}

StateSpace append(const StateSpace& G1, const StateSpace& G2) {
    check_ss(G1, "append");
    check_ss(G2, "append");
    const double ts = common_ts(G1, G2, "append");
    const auto n1 = G1.nx(), n2 = G2.nx();
    StateSpace G;
    G.ts = ts;
    G.A = Mat::Zero(n1 + n2, n1 + n2);
    G.A.topLeftCorner(n1, n1) = G1.A;
    G.A.bottomRightCorner(n2, n2) = G2.A;
    G.B = Mat::Zero(n1 + n2, G1.nu() + G2.nu());
    G.B.topLeftCorner(n1, G1.nu()) = G1.B;
    G.B.bottomRightCorner(n2, G2.nu()) = G2.B;
    G.C = Mat::Zero(G1.ny() + G2.ny(), n1 + n2);
    G.C.topLeftCorner(G1.ny(), n1) = G1.C;
    G.C.bottomRightCorner(G2.ny(), n2) = G2.C;
    G.D = Mat::Zero(G1.ny() + G2.ny(), G1.nu() + G2.nu());
    G.D.topLeftCorner(G1.ny(), G1.nu()) = G1.D;
    G.D.bottomRightCorner(G2.ny(), G2.nu()) = G2.D;
    return G;
}

StateSpace lft(const StateSpace& P, const StateSpace& K, Eigen::Index ny, Eigen::Index nu) {
    check_ss(P, "lft");
    check_ss(K, "lft");
    const double ts = common_ts(P, K, "lft");
    if (ny < 0 || nu < 0 || ny > P.ny() || nu > P.nu() || K.nu() != ny || K.ny() != nu)
        throw NumericsError("lft: controller size does not match the measured outputs / control inputs");
    const auto n = P.nx(), nk = K.nx(), m1 = P.nu() - nu, p1 = P.ny() - ny;
    const Mat B1 = P.B.leftCols(m1), B2 = P.B.rightCols(nu);
    const Mat C1 = P.C.topRows(p1), C2 = P.C.bottomRows(ny);
    const Mat D11 = P.D.topLeftCorner(p1, m1), D12 = P.D.topRightCorner(p1, nu);
    const Mat D21 = P.D.bottomLeftCorner(ny, m1), D22 = P.D.bottomRightCorner(ny, nu);
    const Mat Rt = Mat::Identity(nu, nu) - K.D * D22;
    Eigen::FullPivLU<Mat> lu;  // nu = 0: no control inputs, the loop is trivially well posed
    if (nu > 0) {
        lu.compute(Rt);
        if (!lu.isInvertible() || lu.rcond() < 1e-12) throw NumericsError("lft: loop is ill-posed (I - DK D22 singular)");
    }
    const Mat Mux = lu_solve(lu, nu, K.D * C2), Muk = lu_solve(lu, nu, K.C), Muw = lu_solve(lu, nu, K.D * D21);
    const Mat Myx = C2 + D22 * Mux, Myk = D22 * Muk, Myw = D21 + D22 * Muw;
    StateSpace G;
    G.ts = ts;
    G.A.resize(n + nk, n + nk);
    G.A << P.A + B2 * Mux, B2 * Muk, K.B * Myx, K.A + K.B * Myk;
    G.B.resize(n + nk, m1);
    G.B << B1 + B2 * Muw, K.B * Myw;
    G.C.resize(p1, n + nk);
    G.C << C1 + D12 * Mux, D12 * Muk;
    G.D = D11 + D12 * Muw;
    return G;
}

StateSpace feedback(const StateSpace& G, const StateSpace& K, int sign) {
    check_ss(G, "feedback");
    check_ss(K, "feedback");
    if (K.nu() != G.ny() || K.ny() != G.nu()) throw NumericsError("feedback: K does not fit G");
    if (sign != 1 && sign != -1) throw NumericsError("feedback: sign must be +1 or -1");
    // P: inputs [r; v], outputs [y; y], with u = r + sign v.
    const auto m = G.nu(), p = G.ny();
    StateSpace P;
    P.ts = G.ts;
    P.A = G.A;
    P.B.resize(G.nx(), 2 * m);
    P.B << G.B, sign * G.B;
    P.C.resize(2 * p, G.nx());
    P.C << G.C, G.C;
    P.D.resize(2 * p, 2 * m);
    P.D << G.D, sign * G.D, G.D, sign * G.D;
    return lft(P, K, p, m);
}

StateSpace scale_io(const StateSpace& G, const Mat& left, const Mat& right) {
    check_ss(G, "scale_io");
    if (left.cols() != G.ny() || right.rows() != G.nu()) throw NumericsError("scale_io: sizes do not match");
    StateSpace H = G;
    H.B = G.B * right;
    H.C = left * G.C;
    H.D = left * G.D * right;
    return H;
}

namespace {

// Controllability staircase: returns (Ac, Bc, Cc) of the controllable part in an orthogonal basis.
void cont_part(const Mat& A, const Mat& B, const Mat& C, double tol, Mat& Ar, Mat& Br, Mat& Cr) {
    const auto n = A.rows();
    Mat At = A, Bt = B, Ct = C;
    const double scale = std::max(1.0, std::sqrt(A.squaredNorm() + B.squaredNorm()));
    Eigen::Index done = 0;
    Mat blk = Bt;  // the block whose range extends the controllable subspace (rows done..n-1)
    while (done < n && blk.cols() > 0) {
        Eigen::JacobiSVD<Mat> svd(blk, Eigen::ComputeFullU);
        const Vec& sv = svd.singularValues();
        Eigen::Index r = 0;
        while (r < sv.size() && sv(r) > tol * scale) ++r;
        if (r == 0) break;
        Mat T = Mat::Identity(n, n);
        T.bottomRightCorner(n - done, n - done) = svd.matrixU();
        At = T.transpose() * At * T;
        Bt = T.transpose() * Bt;
        Ct = Ct * T;
        const Eigen::Index prev = done;
        done += r;
        if (done >= n) break;
        blk = At.block(done, prev, n - done, r);
    }
    Ar = At.topLeftCorner(done, done);
    Br = Bt.topRows(done);
    Cr = Ct.leftCols(done);
}

}  // namespace

StateSpace minreal(const StateSpace& G, double tol) {
    check_ss(G, "minreal");
    const auto n = G.nx();
    if (tol <= 0.0) tol = std::max<double>(1.0, static_cast<double>(n)) * 1e-12;
    Mat A1, B1, C1;
    cont_part(G.A, G.B, G.C, tol, A1, B1, C1);
    // Orthogonal transformations of a graded (balanced) realization cost digits of its DC gain (a
    // central H-infinity controller lost 2e-6 relative): if nothing is removed, keep G as it is.
    Mat Ao, Bo, Co;
    if (A1.rows() == n) {
        cont_part(G.A.transpose(), G.C.transpose(), G.B.transpose(), tol, Ao, Bo, Co);
        if (Ao.rows() == n) return G;
    }
    // Observability by duality.
    Mat A2, B2t, C2t;
    cont_part(A1.transpose(), C1.transpose(), B1.transpose(), tol, A2, B2t, C2t);
    StateSpace R;
    R.ts = G.ts;
    R.A = A2.transpose();
    R.B = C2t.transpose();
    R.C = B2t.transpose();
    R.D = G.D;
    return R;
}

StateSpace tf2ss(const std::vector<double>& num_in, const std::vector<double>& den_in, double ts) {
    auto strip = [](std::vector<double> v) {
        size_t i = 0;
        while (i + 1 < v.size() && v[i] == 0.0) ++i;
        return std::vector<double>(v.begin() + static_cast<long>(i), v.end());
    };
    for (double c : num_in)
        if (!std::isfinite(c)) throw NumericsError("tf2ss: non-finite numerator coefficient");
    for (double c : den_in)
        if (!std::isfinite(c)) throw NumericsError("tf2ss: non-finite denominator coefficient");
    if (den_in.empty()) throw NumericsError("tf2ss: empty denominator");
    const std::vector<double> den = strip(den_in);
    if (den[0] == 0.0) throw NumericsError("tf2ss: denominator is zero");
    bool zero_num = true;
    for (double c : num_in) zero_num = zero_num && c == 0.0;
    if (num_in.empty() || zero_num) return gain(Mat::Zero(1, 1), ts);
    const std::vector<double> num = strip(num_in);
    const size_t n = den.size() - 1;
    if (num.size() > den.size()) throw NumericsError("tf2ss: improper transfer function (numerator degree > denominator degree)");
    // Normalize: den = s^n + a1 s^{n-1} + ... + an; num padded to length n+1.
    std::vector<double> a(n + 1), b(n + 1, 0.0);
    for (size_t i = 0; i <= n; ++i) a[i] = den[i] / den[0];
    for (size_t i = 0; i < num.size(); ++i) b[n + 1 - num.size() + i] = num[i] / den[0];
    const double d = b[0];
    StateSpace G;
    G.ts = ts;
    G.A = Mat::Zero(n, n);
    G.B = Mat::Zero(n, 1);
    G.C = Mat::Zero(1, n);
    G.D = Mat::Constant(1, 1, d);
    // Observable companion form: A(i,0) = -a_{i+1}, A(i,i+1) = 1; B(i) = b_{i+1} - a_{i+1} d; C = e1.
    for (size_t i = 0; i < n; ++i) {
        G.A(static_cast<Eigen::Index>(i), 0) = -a[i + 1];
        if (i + 1 < n) G.A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i + 1)) = 1.0;
        G.B(static_cast<Eigen::Index>(i), 0) = b[i + 1] - a[i + 1] * d;
    }
    if (n > 0) G.C(0, 0) = 1.0;
    return G;
}

namespace {

// (c I + s A)^-1 X for the bilinear maps, factored on the scaled matrix D^-1 (c I + s A) D =
// c I + s A~ (scale_matrix, D diagonal of powers of 2, exact): a realization with entries from
// 1e-4 to 1e11 (a central H-infinity controller in the loop) is regular but its unscaled LU
// looks rank-deficient to a relative pivot test. n = 0 is legal (see lu_solve).
class ShiftedSolve {
  public:
    ShiftedSolve(const Mat& A, double c, double sgn, const char* who, const char* where) : n_(A.rows()) {
        if (n_ == 0) return;
        const Mat As = scale_matrix(A, &d_);
        lu_.compute(c * Mat::Identity(n_, n_) + sgn * As);
        if (!lu_.isInvertible()) throw NumericsError(std::string(who) + ": A has an eigenvalue at " + where);
    }
    Mat solve(const Mat& X) const {
        if (n_ == 0 || X.cols() == 0) return Mat::Zero(n_, X.cols());
        return d_.asDiagonal() * lu_solve(lu_, n_, d_.cwiseInverse().asDiagonal() * X);
    }
    Mat inverse() const { return solve(Mat::Identity(n_, n_)); }

  private:
    Eigen::Index n_;
    Vec d_;
    Eigen::FullPivLU<Mat> lu_;
};

// s = k (z - 1)/(z + 1) from a continuous G to a discrete system with step ts:
// A_d = (kI - A)^-1 (kI + A), B_d = sqrt(2k) (kI - A)^-1 B, C_d = sqrt(2k) C (kI - A)^-1,
// D_d = D + C (kI - A)^-1 B (the sqrt(2k) split keeps gramians equal across the map).
StateSpace bilinear_forward(const StateSpace& G, double k, double ts, const char* who) {
    const auto n = G.nx();
    const Mat I = Mat::Identity(n, n);
    const ShiftedSolve m(G.A, k, -1.0, who, "the map's pole s = k");
    StateSpace D;
    D.ts = ts;
    D.A = m.solve(k * I + G.A);
    const Mat MB = m.solve(G.B);
    D.B = std::sqrt(2.0 * k) * MB;
    D.C = std::sqrt(2.0 * k) * G.C * m.inverse();
    D.D = G.D + G.C * MB;
    return D;
}

// The inverse, z = (k + s)/(k - s): A_c = k (I + A)^-1 (A - I), B_c = sqrt(2k) (I + A)^-1 B,
// C_c = sqrt(2k) C (I + A)^-1, D_c = D - C (I + A)^-1 B.
StateSpace bilinear_inverse(const StateSpace& G, double k, const char* who) {
    const auto n = G.nx();
    const Mat I = Mat::Identity(n, n);
    const ShiftedSolve m(G.A, 1.0, 1.0, who, "z = -1");
    StateSpace C;
    C.ts = 0.0;
    C.A = k * m.solve(G.A - I);
    const Mat MB = m.solve(G.B);
    C.B = std::sqrt(2.0 * k) * MB;
    C.C = std::sqrt(2.0 * k) * G.C * m.inverse();
    C.D = G.D - G.C * MB;
    return C;
}

}  // namespace

StateSpace bilinear_c2d(const StateSpace& G, double ts, double prewarp_rad_s) {
    check_ss(G, "bilinear_c2d");
    if (G.is_discrete()) throw NumericsError("bilinear_c2d: system is already discrete");
    if (!(ts > 0.0) || !std::isfinite(ts)) throw NumericsError("bilinear_c2d: ts must be > 0");
    if (!(prewarp_rad_s >= 0.0) || !std::isfinite(prewarp_rad_s))
        throw NumericsError("bilinear_c2d: prewarp frequency must be >= 0");
    if (prewarp_rad_s * ts / 2.0 >= M_PI / 2.0) throw NumericsError("bilinear_c2d: prewarp frequency at or above Nyquist");
    const double k = prewarp_rad_s > 0.0 ? prewarp_rad_s / std::tan(prewarp_rad_s * ts / 2.0) : 2.0 / ts;
    return bilinear_forward(G, k, ts, "bilinear_c2d");
}

StateSpace bilinear_d2c(const StateSpace& G) {
    check_ss(G, "bilinear_d2c");
    if (!G.is_discrete()) throw NumericsError("bilinear_d2c: system is not discrete");
    return bilinear_inverse(G, 2.0 / G.ts, "bilinear_d2c");
}

StateSpace to_wplane(const StateSpace& G) {
    check_ss(G, "to_wplane");
    if (!G.is_discrete()) throw NumericsError("to_wplane: system is not discrete");
    return bilinear_inverse(G, 1.0, "to_wplane");
}

StateSpace from_wplane(const StateSpace& G, double ts) {
    check_ss(G, "from_wplane");
    if (G.is_discrete()) throw NumericsError("from_wplane: system is not continuous");
    if (!(ts > 0.0) || !std::isfinite(ts)) throw NumericsError("from_wplane: ts must be > 0");
    return bilinear_forward(G, 1.0, ts, "from_wplane");
}

Mat simulate(const StateSpace& G, const Mat& u) {
    check_ss(G, "simulate");
    if (!G.is_discrete()) throw NumericsError("simulate: system is not discrete");
    if (u.rows() != G.nu()) throw NumericsError("simulate: u must have one row per input");
    const auto steps = u.cols();
    Mat y(G.ny(), steps);
    Vec x = Vec::Zero(G.nx()), xn(G.nx()), yk(G.ny());
    for (Eigen::Index k = 0; k < steps; ++k) {  // no temporaries per step; the same sums in the same order
        yk.noalias() = G.C * x;
        yk.noalias() += G.D * u.col(k);
        y.col(k) = yk;
        xn.noalias() = G.A * x;
        xn.noalias() += G.B * u.col(k);
        x.swap(xn);
    }
    return y;
}

}  // namespace hc

namespace hc {

StateSpace scale_states(const StateSpace& G, Vec* tout) {
    check_ss(G, "scale_states");
    StateSpace B = G;
    const auto n = G.nx();
    Vec t = Vec::Ones(n);
    for (int it = 0; it < 200; ++it) {
        bool changed = false;
        for (Eigen::Index i = 0; i < n; ++i) {
            const double c = std::sqrt(B.A.col(i).squaredNorm() - B.A(i, i) * B.A(i, i) + B.C.col(i).squaredNorm());
            const double r = std::sqrt(B.A.row(i).squaredNorm() - B.A(i, i) * B.A(i, i) + B.B.row(i).squaredNorm());
            if (c == 0.0 || r == 0.0) continue;
            const double f = std::exp2(std::round(0.5 * std::log2(r / c)));
            if (f == 1.0) continue;
            // D^-1 A D with D_i = f: column i times f, row i divided by f.
            B.A.col(i) *= f;
            B.C.col(i) *= f;
            B.A.row(i) /= f;
            B.B.row(i) /= f;
            t(i) *= f;
            changed = true;
        }
        if (!changed) break;
    }
    if (tout) *tout = t;
    return B;
}

}  // namespace hc

namespace hc {

StateSpace tf_matrix_ss(int p, int q, const std::vector<std::vector<double>>& num,
                        const std::vector<std::vector<double>>& den) {
    if (p < 0 || q < 0 || num.size() != static_cast<size_t>(p * q) || den.size() != num.size())
        throw NumericsError("tf_matrix_ss: expected p * q numerators and denominators");
    StateSpace G = gain(Mat::Zero(p, q));
    for (int i = 0; i < p; ++i)
        for (int j = 0; j < q; ++j) {
            const size_t k = static_cast<size_t>(i * q + j);
            const StateSpace e = tf2ss(num[k], den[k]);
            if (e.nx() == 0 && e.D(0, 0) == 0.0) continue;
            Mat in = Mat::Zero(1, q), out = Mat::Zero(p, 1);
            in(0, j) = 1.0;
            out(i, 0) = 1.0;
            G = parallel(G, series(series(gain(in), e), gain(out)));
        }
    return G.nx() > 0 ? minreal(G) : G;
}

CVec invariant_zeros(const StateSpace& G) {
    check_ss(G, "invariant_zeros");
    if (G.ny() != G.nu()) throw NumericsError("invariant_zeros: G must be square");
    const Eigen::Index n = G.nx(), m = G.nu();
    if (n == 0) {
        if (Eigen::FullPivLU<Mat>(G.D).rank() < m) throw NumericsError("invariant_zeros: singular pencil (D singular, no states)");
        return CVec(0);
    }
    Mat M(n + m, n + m), N = Mat::Zero(n + m, n + m);
    M << G.A, G.B, G.C, G.D;
    N.topLeftCorner(n, n).setIdentity();
    Eigen::GeneralizedEigenSolver<Mat> qz(M, N, false);
    if (qz.info() != Eigen::Success) throw NumericsError("invariant_zeros: QZ did not converge");
    const double scale = std::max(1.0, M.norm());
    std::vector<cplx> z;
    for (Eigen::Index k = 0; k < n + m; ++k) {
        const cplx a = qz.alphas()(k);
        const double b = qz.betas()(k);
        if (std::abs(a) <= 1e-13 * scale && std::abs(b) <= 1e-13)
            throw NumericsError("invariant_zeros: singular pencil (det G(s) is identically zero)");
        if (std::abs(b) > 0.0 && std::abs(a / b) < 1e12) z.push_back(a / b);
    }
    CVec r(static_cast<Eigen::Index>(z.size()));
    for (size_t k = 0; k < z.size(); ++k) r(static_cast<Eigen::Index>(k)) = z[k];
    return r;
}

}  // namespace hc
