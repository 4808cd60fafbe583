// linalg.hpp: dense linear-algebra kernels the synthesis needs and Eigen lacks.
//
//   ordered_schur  A = U T U^H (complex Schur) reordered so that the selected eigenvalues come
//                  first, by Givens swaps of adjacent diagonal entries (as LAPACK ZTREXC).
//   lyap           A X + X A^T + Q = 0          (Bartels-Stewart on the complex Schur form of
//                                               the diagonally scaled A, see below)
//   dlyap          A X A^T - X + Q = 0          (the same, Stein / discrete form)
//   scale_matrix   D^-1 A D with D diagonal, powers of 2 (LAPACK DGEBAL's scaling step)
//   eigenvalues, spectral_radius (max |l|), spectral_abscissa (max Re l): of the scaled matrix
//   ham_ric        stabilizing solution of the Riccati equation whose Hamiltonian is H
//   care           A^T X + X A - (X B + S) R^-1 (B^T X + S^T) + Q = 0
//   lu_solve       X = M^-1 B from M's FullPivLU, with zero sizes allowed (see below)
//
// Why the complex Schur form with Givens swaps (and not a matrix-sign iteration): Eigen 3.4 has
// no Schur reordering; in the complex form every diagonal block is 1x1, so one swap is one 2x2
// unitary rotation whose first column is the eigenvector of the 2x2 block for the eigenvalue that
// moves up. It is backward stable, needs no scaling heuristics, and keeps working when the
// Hamiltonian is badly scaled (the paper's problem has entries near 1e12 after D12 scaling),
// where the sign iteration converges slowly near the imaginary axis.
//
// Errors: every function throws hc::NumericsError whose what() names the routine and the
// failed condition. ham_ric/care throw RiccatiError with kind() telling apart "eigenvalues on the
// imaginary axis" from "no stabilizing solution (U11 singular)".
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <stdexcept>
#include <string>

namespace hc {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;
using CMat = Eigen::MatrixXcd;
using CVec = Eigen::VectorXcd;
using cplx = std::complex<double>;

struct NumericsError : std::runtime_error {
    explicit NumericsError(const std::string& m) : std::runtime_error(m) {}
};

struct RiccatiError : NumericsError {
    enum Kind { kImaginaryAxis, kNotStabilizing, kBadInput };
    RiccatiError(Kind k, const std::string& m) : NumericsError(m), kind_(k) {}
    Kind kind() const { return kind_; }

  private:
    Kind kind_;
};

struct OrderedSchur {
    CMat U;          // unitary
    CMat T;          // upper triangular, A = U T U^H
    Eigen::Index nsel = 0;  // the first nsel diagonal entries of T are the selected eigenvalues
};

// Complex Schur form of A with the eigenvalues for which select() is true moved to the top left.
OrderedSchur ordered_schur(const Mat& A, const std::function<bool(cplx)>& select);

// Reorders an existing complex Schur form in place (used by ordered_schur, tested on its own).
void schur_swap(CMat& T, CMat& U, Eigen::Index k);  // swaps T(k,k) and T(k+1,k+1)

// Lyapunov and Stein equations, O(n^3): A = D A~ D^-1 (scale_matrix), A~ = U T U^H (complex
// Schur), then one triangular solve per column of U^H D^-1 Q D^-1 U; X = D U Y U^H D, symmetrized.
// Unique solutions need lambda_i + conj(lambda_j) != 0 (lyap) or lambda_i conj(lambda_j) != 1
// (dlyap): a stable A (Hurwitz, resp. inside the unit circle) always has one. Throws
// NumericsError naming the routine on non-square or non-finite input and on a singular equation.
Mat lyap(const Mat& A, const Mat& Q);
Mat dlyap(const Mat& A, const Mat& Q);
// Diagonal similarity scaling D^-1 A D (D diagonal, powers of 2, so exact; Parlett-Reinsch as
// LAPACK DGEBAL's scaling step without the permutation): the off-diagonal row and column norms of
// every index are made equal within a factor of 2. Eigenvalues are unchanged and computed
// accurately from the result; d (if given) receives diag(D). Not to be confused with balanced
// realizations (codegen/reduce: gramians equal and diagonal).
Mat scale_matrix(const Mat& A, Vec* d = nullptr);
// Eigenvalues of A computed from scale_matrix(A), so that a verdict on them does not depend on
// the scaling of the realization (Eigen's EigenSolver does not scale). Every stability check of
// the codegen stages goes through these.
CVec eigenvalues(const Mat& A);
double spectral_radius(const Mat& A);    // max |lambda|; 0 for a 0x0 A
double spectral_abscissa(const Mat& A);  // max Re lambda; -inf for a 0x0 A

struct RiccatiSolution {
    Mat X;                // symmetric
    CVec closed_loop;     // the n stable eigenvalues of H (eigenvalues of A - R X for care)
    double rcond_u11 = 0; // reciprocal condition estimate of U11 (small: ill-conditioned X)
};

// H is 2n x 2n Hamiltonian [F, -G; -Q, -F^T] (G, Q symmetric). Returns X = U21 U11^-1 from the
// stable invariant subspace, i.e. F^T X + X F - X G X + Q = 0 with F - G X stable.
// An eigenvalue counts as on the imaginary axis when |Re l| <= axis_tol * (1 + |l|).
RiccatiSolution ham_ric(const Mat& H, double axis_tol = 1e-10);

// Continuous algebraic Riccati equation; S may be empty (0). R must be symmetric positive
// definite. Returns the stabilizing solution (A - B R^-1 (B^T X + S^T) stable).
RiccatiSolution care(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& S = Mat());

// X = M^-1 b for a square n x n M whose LU is lu, for any sizes: when n = 0 or b has no columns
// the answer is the (n x b.cols()) empty or zero matrix and Eigen is not called. Two Eigen 3.4
// behaviours make this necessary: FullPivLU::solve of a right-hand side without columns binds a
// reference to a null data pointer (UBSan: "reference binding to null pointer", found by the
// sanitized build in hc::lft on a static controller and in the reduction's residualization to
// order 0), and factoring a 0x0 matrix asserts ("you are using an empty matrix"), so callers
// compute lu only for n > 0. Invertibility is the caller's check.
Mat lu_solve(const Eigen::FullPivLU<Mat>& lu, Eigen::Index n, const Mat& b);

}  // namespace hc
