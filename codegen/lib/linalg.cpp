// linalg.cpp: see linalg.hpp for the equations, methods and error contract.
#include "linalg.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <sstream>

namespace hc {

void schur_swap(CMat& T, CMat& U, Eigen::Index k) {
    const cplx t11 = T(k, k), t22 = T(k + 1, k + 1), t12 = T(k, k + 1);
    // Eigenvector of the 2x2 block [t11 t12; 0 t22] for eigenvalue t22: v = [t12; t22 - t11].
    Eigen::Vector2cd v(t12, t22 - t11);
    const double nv = v.norm();
    if (nv == 0.0) return;  // equal eigenvalues, already "ordered"
    v /= nv;
    Eigen::Matrix2cd G;
    G << v(0), -std::conj(v(1)), v(1), std::conj(v(0));
    // T <- G^H T G on rows/columns k, k+1; U <- U G.
    T.middleRows(k, 2) = (G.adjoint() * T.middleRows(k, 2)).eval();
    T.middleCols(k, 2) = (T.middleCols(k, 2) * G).eval();
    U.middleCols(k, 2) = (U.middleCols(k, 2) * G).eval();
    T(k + 1, k) = 0.0;
    T(k, k) = t22;
    T(k + 1, k + 1) = t11;
}

OrderedSchur ordered_schur(const Mat& A, const std::function<bool(cplx)>& select) {
    if (A.rows() != A.cols()) throw NumericsError("ordered_schur: matrix is not square");
    if (!A.allFinite()) throw NumericsError("ordered_schur: matrix has non-finite entries");
    OrderedSchur s;
    const Eigen::Index n = A.rows();
    if (n == 0) return s;
    Eigen::ComplexSchur<CMat> cs(A.cast<cplx>());
    if (cs.info() != Eigen::Success) throw NumericsError("ordered_schur: QR iteration did not converge");
    s.T = cs.matrixT();
    s.U = cs.matrixU();
    // Zero the strictly lower part (ComplexSchur leaves it exactly zero, but be explicit).
    for (Eigen::Index j = 0; j < n; ++j)
        for (Eigen::Index i = j + 1; i < n; ++i) s.T(i, j) = 0.0;
    Eigen::Index k = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
        if (!select(s.T(j, j))) continue;
        for (Eigen::Index i = j; i > k; --i) schur_swap(s.T, s.U, i - 1);
        ++k;
    }
    s.nsel = k;
    return s;
}

namespace {

// Upper-triangular solve (T + shift I) x = b, complex.
void tri_solve_shift(const CMat& T, cplx shift, CVec& x, const char* who) {
    const Eigen::Index n = T.rows();
    for (Eigen::Index i = n - 1; i >= 0; --i) {
        cplx s = x(i);
        for (Eigen::Index j = i + 1; j < n; ++j) s -= T(i, j) * x(j);
        const cplx d = T(i, i) + shift;
        if (std::abs(d) <= 1e-14 * (1.0 + std::abs(T(i, i))))
            throw NumericsError(std::string(who) + ": singular equation (eigenvalues of A sum to zero: "
                                "lambda_i + lambda_j = 0 for continuous, lambda_i lambda_j = 1 for discrete)");
        x(i) = s / d;
    }
}

void check_square_sym(const Mat& A, const Mat& Q, const char* who) {
    if (A.rows() != A.cols()) throw NumericsError(std::string(who) + ": A is not square");
    if (Q.rows() != A.rows() || Q.cols() != A.rows())
        throw NumericsError(std::string(who) + ": Q has the wrong size");
    if (!A.allFinite() || !Q.allFinite()) throw NumericsError(std::string(who) + ": non-finite input");
}

}  // namespace

namespace {

// T Y + Y T^H = -C on a complex Schur form T (Bartels-Stewart, one triangular solve per column).
CMat lyap_schur(const CMat& T, const CMat& C) {
    const Eigen::Index n = T.rows();
    CMat Y(n, n);
    // column j of Y T^H is sum_{k>=j} conj(T(j,k)) Y(:,k)
    for (Eigen::Index j = n - 1; j >= 0; --j) {
        CVec rhs = -C.col(j);
        for (Eigen::Index k = j + 1; k < n; ++k) rhs -= std::conj(T(j, k)) * Y.col(k);
        tri_solve_shift(T, std::conj(T(j, j)), rhs, "lyap");
        Y.col(j) = rhs;
    }
    return Y;
}

// T Y T^H - Y = -C on a complex Schur form T:
// (conj(T(j,j)) T - I) y_j = -c_j - T sum_{k>j} conj(T(j,k)) y_k.
CMat dlyap_schur(const CMat& T, const CMat& C) {
    const Eigen::Index n = T.rows();
    CMat Y(n, n);
    for (Eigen::Index j = n - 1; j >= 0; --j) {
        CVec acc = CVec::Zero(n);
        for (Eigen::Index k = j + 1; k < n; ++k) acc += std::conj(T(j, k)) * Y.col(k);
        CVec rhs = -C.col(j) - T * acc;
        const cplx a = std::conj(T(j, j));
        if (std::abs(a) == 0.0) {
            Y.col(j) = -rhs;  // (0*T - I) y = rhs
            continue;
        }
        // (a T - I) y = rhs  <=>  (T - I/a) y = rhs / a
        CVec y = rhs / a;
        tri_solve_shift(T, -1.0 / a, y, "dlyap");
        Y.col(j) = y;
    }
    return Y;
}

// Both equations on the scaled matrix A~ = D^-1 A D (scale_matrix, D a diagonal of powers of 2,
// so the scaling is exact): with X = D X~ D and Q~ = D^-1 Q D^-1 the equation keeps its form.
// The Schur form of a badly scaled A (closed loops with entries from 1e-4 to 1e11) loses digits
// that the scaled one keeps: unscaled, the Stein residual ||A X A' - X + Q|| / ||Q|| of the
// 16-state reduction loop of lee_yae_example was 1e-7 (the Kronecker form's 4e-14); scaled, the
// 10- and 14-state reduction loops of the paper's spec at delay 0 and 1 give 2e-9 and 2e-10
// (Kronecker 2e-11 and 7e-11), at O(n^3) instead of O(n^6).
Mat solve_scaled(const Mat& A, const Mat& Q, bool discrete) {
    Vec d;
    const Mat As = scale_matrix(A, &d);
    const Vec di = d.cwiseInverse();
    const Mat Qs = di.asDiagonal() * Q * di.asDiagonal();
    Eigen::ComplexSchur<CMat> cs(As.cast<cplx>());
    if (cs.info() != Eigen::Success)
        throw NumericsError(std::string(discrete ? "dlyap" : "lyap") + ": Schur iteration did not converge");
    const CMat& T = cs.matrixT();
    const CMat& U = cs.matrixU();
    const CMat C = U.adjoint() * Qs.cast<cplx>() * U;
    const CMat Y = discrete ? dlyap_schur(T, C) : lyap_schur(T, C);
    const Mat Xs = (U * Y * U.adjoint()).real();
    const Mat X = d.asDiagonal() * Xs * d.asDiagonal();
    return 0.5 * (X + X.transpose());
}

}  // namespace

Mat lyap(const Mat& A, const Mat& Q) {
    check_square_sym(A, Q, "lyap");
    if (A.rows() == 0) return Mat(0, 0);
    return solve_scaled(A, Q, false);
}

Mat dlyap(const Mat& A, const Mat& Q) {
    check_square_sym(A, Q, "dlyap");
    if (A.rows() == 0) return Mat(0, 0);
    return solve_scaled(A, Q, true);
}

Mat scale_matrix(const Mat& A, Vec* dout) {
    if (A.rows() != A.cols()) throw NumericsError("scale_matrix: A is not square");
    Mat M = A;
    const auto n = M.rows();
    Vec d = Vec::Ones(n);
    for (int it = 0; it < 200; ++it) {
        bool changed = false;
        for (Eigen::Index i = 0; i < n; ++i) {
            const double c = std::sqrt(M.col(i).squaredNorm() - M(i, i) * M(i, i));
            const double r = std::sqrt(M.row(i).squaredNorm() - M(i, i) * M(i, i));
            if (!(c > 0.0) || !(r > 0.0) || !std::isfinite(c) || !std::isfinite(r)) continue;
            const double f = std::exp2(std::round(0.5 * std::log2(r / c)));
            if (f == 1.0) continue;
            M.col(i) *= f;
            M.row(i) /= f;
            d(i) *= f;
            changed = true;
        }
        if (!changed) break;
    }
    if (dout) *dout = d;
    return M;
}

CVec eigenvalues(const Mat& A) {
    if (A.rows() != A.cols()) throw NumericsError("eigenvalues: A is not square");
    if (!A.allFinite()) throw NumericsError("eigenvalues: non-finite entries");
    if (A.rows() == 0) return CVec(0);
    Eigen::EigenSolver<Mat> es(scale_matrix(A), false);
    if (es.info() != Eigen::Success) throw NumericsError("eigenvalues: QR iteration did not converge");
    return es.eigenvalues();
}

double spectral_radius(const Mat& A) {
    const CVec ev = eigenvalues(A);
    return ev.size() ? ev.cwiseAbs().maxCoeff() : 0.0;
}

double spectral_abscissa(const Mat& A) {
    const CVec ev = eigenvalues(A);
    return ev.size() ? ev.real().maxCoeff() : -std::numeric_limits<double>::infinity();
}

RiccatiSolution ham_ric(const Mat& H, double axis_tol) {
    if (H.rows() != H.cols() || H.rows() % 2 != 0)
        throw RiccatiError(RiccatiError::kBadInput, "ham_ric: Hamiltonian must be 2n x 2n");
    if (!H.allFinite()) throw RiccatiError(RiccatiError::kBadInput, "ham_ric: Hamiltonian has non-finite entries");
    const Eigen::Index n = H.rows() / 2;
    RiccatiSolution r;
    if (n == 0) {
        r.X = Mat(0, 0);
        r.rcond_u11 = 1.0;
        return r;
    }
    // Balance-free: callers scale their problems. Classify eigenvalues first.
    auto on_axis = [axis_tol](cplx l) { return std::abs(l.real()) <= axis_tol * (1.0 + std::abs(l)); };
    OrderedSchur s = ordered_schur(H, [](cplx l) { return l.real() < 0.0; });
    for (Eigen::Index i = 0; i < 2 * n; ++i) {
        if (on_axis(s.T(i, i))) {
            std::ostringstream m;
            m << "ham_ric: Hamiltonian has an eigenvalue on the imaginary axis (" << s.T(i, i).real() << " + "
              << s.T(i, i).imag() << "i): no stabilizing solution";
            throw RiccatiError(RiccatiError::kImaginaryAxis, m.str());
        }
    }
    if (s.nsel != n) {
        std::ostringstream m;
        m << "ham_ric: Hamiltonian has " << s.nsel << " stable eigenvalues, expected " << n;
        throw RiccatiError(RiccatiError::kImaginaryAxis, m.str());
    }
    const CMat U11 = s.U.topLeftCorner(n, n);
    const CMat U21 = s.U.bottomLeftCorner(n, n);
    Eigen::PartialPivLU<CMat> lu(U11.transpose());
    r.rcond_u11 = lu.rcond();
    if (!(r.rcond_u11 > 1e-14)) {
        std::ostringstream m;
        m << "ham_ric: U11 is singular (rcond " << r.rcond_u11 << "): no stabilizing solution";
        throw RiccatiError(RiccatiError::kNotStabilizing, m.str());
    }
    // X U11 = U21  <=>  U11^T X^T = U21^T
    const CMat Xc = lu.solve(U21.transpose()).transpose();
    Mat X = Xc.real();
    r.X = 0.5 * (X + X.transpose());
    r.closed_loop = s.T.diagonal().head(n);
    if (!r.X.allFinite()) throw RiccatiError(RiccatiError::kNotStabilizing, "ham_ric: solution is not finite");
    return r;
}

RiccatiSolution care(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& S) {
    const Eigen::Index n = A.rows(), m = B.cols();
    if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != m || R.cols() != m ||
        (S.size() != 0 && (S.rows() != n || S.cols() != m)))
        throw RiccatiError(RiccatiError::kBadInput, "care: inconsistent matrix sizes");
    Eigen::LLT<Mat> llt(R);
    if (llt.info() != Eigen::Success || !R.isApprox(R.transpose()))
        throw RiccatiError(RiccatiError::kBadInput, "care: R is not symmetric positive definite");
    const Mat Sm = S.size() ? S : Mat::Zero(n, m);
    const Mat F = A - B * llt.solve(Sm.transpose());
    const Mat G = B * llt.solve(B.transpose());
    const Mat Qs = Q - Sm * llt.solve(Sm.transpose());
    Mat H(2 * n, 2 * n);
    H << F, -G, -Qs, -F.transpose();
    return ham_ric(H);
}

Mat lu_solve(const Eigen::FullPivLU<Mat>& lu, Eigen::Index n, const Mat& b) {
    if (b.rows() != n) throw NumericsError("lu_solve: right-hand side has the wrong number of rows");
    if (n == 0 || b.cols() == 0) return Mat::Zero(n, b.cols());
    if (lu.rows() != n) throw NumericsError("lu_solve: the factorization is not of an n x n matrix");
    return lu.solve(b);
}

}  // namespace hc
