// Tests for codegen/lib/linalg: ordered Schur, Lyapunov/Stein, Riccati. Independent truths:
// residuals, symmetry, definiteness, closed-loop eigenvalues, closed forms, exact messages.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "linalg.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;

namespace {
Mat rand_mat(int r, int c, unsigned seed) {
    std::mt19937 g(seed);
    std::normal_distribution<double> d(0.0, 1.0);
    Mat M(r, c);
    for (int i = 0; i < r; ++i)
        for (int j = 0; j < c; ++j) M(i, j) = d(g);
    return M;
}
Mat stable_mat(int n, unsigned seed) {
    Mat A = rand_mat(n, n, seed);
    Eigen::EigenSolver<Mat> es(A);
    const double shift = es.eigenvalues().real().maxCoeff() + 0.5;
    return A - shift * Mat::Identity(n, n);
}
double rel(const Mat& R, const Mat& X) { return R.norm() / std::max(1.0, X.norm()); }
}  // namespace

TEST(OrderedSchur, ReconstructsAndOrders) {
    const Mat A = rand_mat(9, 9, 1);
    OrderedSchur s = ordered_schur(A, [](cplx l) { return l.real() < 0.0; });
    const CMat R = s.U * s.T * s.U.adjoint() - A.cast<cplx>();
    EXPECT_LT(R.norm(), 1e-12 * A.norm()) << "A = U T U^H violated";
    EXPECT_LT((s.U.adjoint() * s.U - CMat::Identity(9, 9)).norm(), 1e-13);
    for (int j = 0; j < 9; ++j)
        for (int i = j + 1; i < 9; ++i) EXPECT_EQ(s.T(i, j), cplx(0.0)) << "T not triangular at " << i << "," << j;
    Eigen::EigenSolver<Mat> es(A);
    int nneg = 0;
    for (int i = 0; i < 9; ++i) nneg += es.eigenvalues()(i).real() < 0.0;
    EXPECT_EQ(s.nsel, nneg);
    for (int i = 0; i < 9; ++i) EXPECT_EQ(s.T(i, i).real() < 0.0, i < nneg) << "entry " << i << " out of order";
}

TEST(OrderedSchur, SwapOfKnownTriangle) {
    CMat T(2, 2), U = CMat::Identity(2, 2);
    T << 1.0, 3.0, 0.0, -2.0;
    const CMat T0 = T;
    schur_swap(T, U, 0);
    EXPECT_NEAR(std::abs(T(0, 0) - cplx(-2.0)), 0.0, 1e-15);
    EXPECT_NEAR(std::abs(T(1, 1) - cplx(1.0)), 0.0, 1e-15);
    EXPECT_LT((U * T * U.adjoint() - T0).norm(), 1e-14);
}

TEST(Lyapunov, ResidualSymmetryDefiniteness) {
    for (int n : {1, 3, 8, 20}) {
        const Mat A = stable_mat(n, 10 + n);
        const Mat B = rand_mat(n, 2, 20 + n);
        const Mat Q = B * B.transpose() + 1e-3 * Mat::Identity(n, n);
        const Mat X = lyap(A, Q);
        EXPECT_LT(rel(A * X + X * A.transpose() + Q, X), 1e-9) << "n = " << n;
        EXPECT_LT((X - X.transpose()).norm(), 1e-14 * X.norm());
        Eigen::SelfAdjointEigenSolver<Mat> es(X);
        EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << "Q > 0 and A stable must give X > 0";
    }
}

TEST(Lyapunov, ScalarClosedForm) {
    // a x + x a + q = 0 -> x = -q / (2 a)
    Mat A(1, 1), Q(1, 1);
    A << -3.0;
    Q << 4.0;
    EXPECT_NEAR(lyap(A, Q)(0, 0), 4.0 / 6.0, 1e-15);
    // a x a - x + q = 0 -> x = q / (1 - a^2)
    A << 0.5;
    EXPECT_NEAR(dlyap(A, Q)(0, 0), 4.0 / 0.75, 1e-14);
}

TEST(Lyapunov, SteinResidual) {
    for (int n : {2, 7, 15}) {
        Mat A = rand_mat(n, n, 40 + n);
        Eigen::EigenSolver<Mat> es(A);
        A /= 1.25 * es.eigenvalues().cwiseAbs().maxCoeff();
        const Mat B = rand_mat(n, 3, 50 + n);
        const Mat Q = B * B.transpose();
        const Mat X = dlyap(A, Q);
        EXPECT_LT(rel(A * X * A.transpose() - X + Q, X), 1e-9) << "n = " << n;
    }
}

TEST(Lyapunov, SingularEquationThrows) {
    Mat A(2, 2), Q = Mat::Identity(2, 2);
    A << 1.0, 0.0, 0.0, -1.0;  // lambda_1 + lambda_2 = 0
    try {
        lyap(A, Q);
        FAIL() << "expected NumericsError";
    } catch (const NumericsError& e) {
        EXPECT_NE(std::string(e.what()).find("lyap: singular equation"), std::string::npos) << e.what();
    }
}

TEST(Care, ScalarClosedForm) {
    // 2 a x - x^2 b^2 / r + q = 0 -> x = r (a + sqrt(a^2 + b^2 q / r)) / b^2
    Mat A(1, 1), B(1, 1), Q(1, 1), R(1, 1);
    A << 1.0;
    B << 2.0;
    Q << 3.0;
    R << 0.5;
    const double x = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * 3.0 / 0.5)) / 4.0;
    EXPECT_NEAR(care(A, B, Q, R).X(0, 0), x, 1e-14);
}

TEST(Care, RandomResidualAndStability) {
    for (int n : {2, 6, 12}) {
        const Mat A = rand_mat(n, n, 60 + n);  // unstable in general
        const Mat B = rand_mat(n, 2, 70 + n);
        const Mat Cq = rand_mat(3, n, 80 + n);
        const Mat Q = Cq.transpose() * Cq;
        const Mat R = Mat::Identity(2, 2) * 0.7;
        const Mat S = 0.1 * rand_mat(n, 2, 90 + n);
        RiccatiSolution s = care(A, B, Q, R, S);
        const Mat& X = s.X;
        const Mat K = R.llt().solve(B.transpose() * X + S.transpose());
        const Mat Res = A.transpose() * X + X * A - (X * B + S) * K + Q;
        EXPECT_LT(rel(Res, X), 1e-9) << "n = " << n;
        EXPECT_LT((X - X.transpose()).norm(), 1e-13 * X.norm());
        Eigen::EigenSolver<Mat> es(A - B * K);
        EXPECT_LT(es.eigenvalues().real().maxCoeff(), 0.0) << "closed loop not stable, n = " << n;
        Eigen::SelfAdjointEigenSolver<Mat> ex(X);
        EXPECT_GT(ex.eigenvalues().minCoeff(), -1e-10 * X.norm()) << "X not positive semidefinite";
    }
}

TEST(Care, ImaginaryAxisThrows) {
    // Undamped oscillator, no control effect on it: Hamiltonian keeps +-j.
    Mat A(2, 2), B(2, 1), Q = Mat::Zero(2, 2), R = Mat::Identity(1, 1);
    A << 0.0, 1.0, -1.0, 0.0;
    B << 0.0, 0.0;
    try {
        care(A, B, Q, R);
        FAIL() << "expected RiccatiError";
    } catch (const RiccatiError& e) {
        EXPECT_EQ(e.kind(), RiccatiError::kImaginaryAxis);
        EXPECT_NE(std::string(e.what()).find("eigenvalue on the imaginary axis"), std::string::npos) << e.what();
    }
}

TEST(Care, NotStabilizableThrows) {
    // Unstable mode 1 not reachable from B, not weighted: eigenvalues +-1 off the axis but the
    // stable subspace is not a graph (U11 singular).
    Mat A(2, 2), B(2, 1), Q = Mat::Zero(2, 2), R = Mat::Identity(1, 1);
    A << 1.0, 0.0, 0.0, -2.0;
    B << 0.0, 1.0;
    try {
        care(A, B, Q, R);
        FAIL() << "expected RiccatiError";
    } catch (const RiccatiError& e) {
        EXPECT_EQ(e.kind(), RiccatiError::kNotStabilizing) << e.what();
        EXPECT_NE(std::string(e.what()).find("U11 is singular"), std::string::npos) << e.what();
    }
}

TEST(Care, BadRThrows) {
    Mat A = Mat::Identity(1, 1), B = Mat::Identity(1, 1), Q = Mat::Identity(1, 1), R = -Mat::Identity(1, 1);
    try {
        care(A, B, Q, R);
        FAIL();
    } catch (const RiccatiError& e) {
        EXPECT_STREQ(e.what(), "care: R is not symmetric positive definite");
    }
}

// hc::lu_solve: zero sizes without calling Eigen (see linalg.hpp), the normal case as Eigen's.
TEST(LuSolve, ZeroSizesAndTheNormalCase) {
    Eigen::FullPivLU<Mat> none;
    EXPECT_EQ(lu_solve(none, 0, Mat(0, 3)).cols(), 3);
    EXPECT_EQ(lu_solve(none, 0, Mat(0, 3)).rows(), 0);
    Mat M(2, 2);
    M << 2.0, 1.0, 0.0, 4.0;
    Eigen::FullPivLU<Mat> lu(M);
    const Mat e = lu_solve(lu, 2, Mat(2, 0));
    EXPECT_EQ(e.rows(), 2);
    EXPECT_EQ(e.cols(), 0);
    Mat b(2, 1);
    b << 4.0, 8.0;
    const Mat x = lu_solve(lu, 2, b);   // 2 x0 + x1 = 4, 4 x1 = 8
    EXPECT_NEAR(x(0, 0), 1.0, 1e-15);
    EXPECT_NEAR(x(1, 0), 2.0, 1e-15);
    try {
        lu_solve(lu, 2, Mat(3, 1));
        FAIL();
    } catch (const NumericsError& ex) {
        EXPECT_STREQ(ex.what(), "lu_solve: right-hand side has the wrong number of rows");
    }
}

// A similarity by a badly graded diagonal (1e-6 .. 1e6) keeps the eigenvalues; the verdict of
// spectral_radius / spectral_abscissa must not move with it. Truth: the eigenvalues of the
// block-diagonal original, known in closed form (0.999 +- 0.03 j, 0.5, -0.2, 0.9999).
TEST(Eigenvalues, VerdictIndependentOfStateScaling) {
    Mat A = Mat::Zero(5, 5);
    A(0, 0) = A(1, 1) = 0.999;
    A(0, 1) = 0.03;
    A(1, 0) = -0.03;
    A(2, 2) = 0.5;
    A(3, 3) = -0.2;
    A(4, 4) = 0.9999;
    std::srand(3);
    const Mat V = Mat::Identity(5, 5) + 0.4 * Mat::Random(5, 5);
    const Mat A0 = V * A * V.inverse();
    Vec d(5);
    d << 1e-6, 1e3, 1.0, 1e6, 1e-4;
    const Mat A1 = d.cwiseInverse().asDiagonal() * A0 * d.asDiagonal();
    const double rho = 0.9999;  // |0.999 +- 0.03 j| = 0.99945 is the next
    for (const Mat* m : {&A0, &A1}) {
        EXPECT_NEAR(spectral_radius(*m), rho, 1e-9);
        EXPECT_NEAR(spectral_abscissa(*m - Mat::Identity(5, 5)), 0.9999 - 1.0, 1e-9);
    }
    Vec ds;
    const Mat S = scale_matrix(A1, &ds);
    EXPECT_EQ((ds.asDiagonal().inverse() * A1 * ds.asDiagonal() - S).norm(), 0.0);  // exact: powers of 2
    for (Eigen::Index i = 0; i < 5; ++i) EXPECT_EQ(std::exp2(std::round(std::log2(ds(i)))), ds(i));
    EXPECT_EQ(spectral_radius(Mat(0, 0)), 0.0);
}

// The Stein and Lyapunov equations of a badly graded stable matrix: the residual, relative to the
// data, stays at rounding level, and the solution is the similarity transform of the graded one's.
TEST(Lyapunov, ResidualsOfBadlyScaledSystem) {
    Mat A(4, 4);
    A << 0.9999, 0.01, 0, 0, -0.01, 0.9999, 0, 0, 0, 0, 0.5, 0.1, 0, 0, -0.1, 0.3;
    std::srand(11);
    const Mat V = Mat::Identity(4, 4) + 0.3 * Mat::Random(4, 4);
    Vec d(4);
    d << 1e5, 1e-3, 1.0, 1e-5;
    const Mat T = d.asDiagonal() * V;
    const Mat Ad = T * A * T.inverse();
    const Mat B = T * Mat::Random(4, 2);
    const Mat Q = B * B.transpose();
    const Mat X = dlyap(Ad, Q);
    const Mat Ti = T.inverse();
    // in the well-scaled coordinates (an independent solve there): X = T X0 T'
    const Mat X0 = dlyap(A, Ti * Q * Ti.transpose());
    const Mat Xt = Ti * X * Ti.transpose();
    EXPECT_LT((Xt - X0).norm(), 1e-8 * X0.norm());
    const Mat Ac = Ad - Mat::Identity(4, 4);
    const Mat Xc = lyap(Ac, Q);
    const Mat Rc = Ti * (Ac * Xc + Xc * Ac.transpose() + Q) * Ti.transpose();
    EXPECT_LT(Rc.norm(), 1e-10 * (Ti * Q * Ti.transpose()).norm());
}
