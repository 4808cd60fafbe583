// ss_ops.hpp: operations on hc::StateSpace (continuous and discrete alike). Every function
// checks sizes and throws hc::NumericsError naming itself and the mismatch.
//
// Sample times of two operands (common_ts): equal; or one of them static (no states: a gain
// carries no sampling, it takes the other's ts); or both sampled and equal within 1e-6 relative
// (a compensator re-read from float32 numbers has ts = 0.001f), the first operand's ts is kept.
// Anything else is an error.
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
//   bilinear_c2d / d2c    Tustin maps s = k (z-1)/(z+1), k = 2/ts, or k = w0 / tan(w0 ts / 2)
//                         prewarped at w0 > 0 rad/s (G_d(exp(j w0 ts)) = G_c(j w0))
//   to_wplane / from_wplane  the same map with k = 1, w = (z-1)/(z+1): the unit circle onto the
//                         imaginary axis, so H-infinity problems and norms carry over
//                         Every bilinear map splits sqrt(2k) between B and C, so the gramians of
//                         the image equal those of the original (balanced stays balanced) and
//                         the H-infinity norm is invariant (derivation in codegen/sampled/README.md).
//   simulate(G, u)        discrete response from zero state, one column of u per step
//   tf_matrix_ss(p, q, num, den)  a p x q matrix of SISO transfer functions (row-major, entry
//                         (i, j) from input j to output i; an all-zero num is a zero entry): each
//                         nonzero entry's tf2ss fed by its input and summed into its output,
//                         then minreal (the entries of a row or column may share poles)
//   invariant_zeros(G)    square G: the finite generalized eigenvalues of the Rosenbrock pencil
//                         ([A B; C D], [I 0; 0 0]) (QZ), |s| < 1e12; they contain the
//                         transmission zeros. Throws if G is not square or if the pencil is
//                         singular (det G(s) identically zero)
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
StateSpace bilinear_c2d(const StateSpace& G, double ts, double prewarp_rad_s = 0.0);
StateSpace bilinear_d2c(const StateSpace& G);
StateSpace to_wplane(const StateSpace& G);              // discrete G -> continuous in w
StateSpace from_wplane(const StateSpace& G, double ts); // continuous in w -> discrete, step ts
Mat simulate(const StateSpace& G, const Mat& u);
StateSpace tf_matrix_ss(int p, int q, const std::vector<std::vector<double>>& num,
                        const std::vector<std::vector<double>>& den);
CVec invariant_zeros(const StateSpace& G);
// The sample time of a combination of a and b (rule above); throws naming who otherwise.
double common_ts(const StateSpace& a, const StateSpace& b, const char* who);

// Throws unless the system is well formed (consistent sizes, finite entries, ts >= 0).
void check_ss(const StateSpace& G, const char* who);

}  // namespace hc

namespace hc {
// Diagonal state scaling x = T x~ (T diagonal, powers of 2) that equalizes the row norms of
// [A B] with the column norms of [A; C] (Parlett-Reinsch on the system matrix, as SLICOT
// TB01ID). The transfer function is unchanged; eigenvalue, Riccati and frequency-response
// problems built from (A, B, C) are better conditioned for badly scaled realizations. If t is
// given it receives diag(T). A diagonal scaling, not a balanced realization (equal diagonal
// gramians: codegen/reduce balanced_realization).
StateSpace scale_states(const StateSpace& G, Vec* t = nullptr);
}  // namespace hc
