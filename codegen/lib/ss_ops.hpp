// ss_ops.hpp: operations on hc::StateSpace (continuous and discrete alike; both operands must
// have the same ts). Every function checks sizes and throws hc::NumericsError naming itself and
// the mismatch.
//
//   series(G1, G2)        y = G2 (G1 u)                     (G1 acts first)
//   parallel(G1, G2)      y = G1 u + G2 u
//   append(G1, G2)        block diagonal [G1 0; 0 G2]
//   feedback(G, K, sign)  r -> y with u = r + sign K y, y = G u   (sign = -1: negative feedback)
//   lft(P, K, ny, nu)     lower LFT: P's last ny outputs feed K, K's outputs are P's last nu inputs
//   minreal(G, tol)       controllability then observability staircase (orthogonal, as SLICOT
//                         TB01PD): rank decisions by SVD with singular values <= tol * scale
//                         treated as zero, scale = max(1, ||[A B]||_F) (resp. ||[A; C]||_F);
//                         tol <= 0 selects the default n * 1e-12
//   tf2ss(num, den)       SISO transfer function, coefficients in descending powers, in
//                         observable companion form; num = [0] gives the zero system
//   gain(D)               static system
//   bilinear_c2d / d2c    Tustin maps s = (2/ts)(z-1)/(z+1); the H-infinity norm is invariant
#pragma once

#include <vector>

#include "linalg.hpp"
#include "state_space.hpp"

namespace hc {

StateSpace gain(const Mat& D, double ts = 0.0);
StateSpace series(const StateSpace& G1, const StateSpace& G2);
StateSpace parallel(const StateSpace& G1, const StateSpace& G2);
StateSpace append(const StateSpace& G1, const StateSpace& G2);
StateSpace feedback(const StateSpace& G, const StateSpace& K, int sign = -1);
StateSpace lft(const StateSpace& P, const StateSpace& K, Eigen::Index ny, Eigen::Index nu);
StateSpace minreal(const StateSpace& G, double tol = 0.0);
StateSpace tf2ss(const std::vector<double>& num, const std::vector<double>& den, double ts = 0.0);
StateSpace scale_io(const StateSpace& G, const Mat& left, const Mat& right);  // left * G * right
StateSpace bilinear_c2d(const StateSpace& G, double ts);
StateSpace bilinear_d2c(const StateSpace& G);

// Throws unless the system is well formed (consistent sizes, finite entries, ts >= 0).
void check_ss(const StateSpace& G, const char* who);

}  // namespace hc

namespace hc {
// Diagonal similarity scaling x = T x~ (T diagonal, powers of 2) that balances the row norms of
// [A B] against the column norms of [A; C] (Parlett-Reinsch on the system matrix, as SLICOT
// TB01ID). The transfer function is unchanged; conditioning of eigenvalue and Riccati problems
// built from (A, B, C) improves for badly scaled realizations. If t is given it receives diag(T).
StateSpace balance(const StateSpace& G, Vec* t = nullptr);
// The same diagonal similarity for a square matrix alone (D^-1 A D, powers of 2, as LAPACK
// DGEBAL's scaling step): eigenvalues are unchanged and computed accurately from the result.
// Eigen's EigenSolver does not balance; every eigenvalue check (poles, is_stable,
// sd::max_abs_pole) goes through this first, so a stability verdict does not depend on the
// realization's scaling.
Mat balance_matrix(const Mat& A);
}  // namespace hc
