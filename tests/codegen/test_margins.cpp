// Tests for codegen/lib/margins and codegen/sampled/loop_margins: margins of loops with closed
// forms, the loop-at-a-time identity det(I - M) = (1 - M_jj)(1 + L_i), and the sampled loop's
// margins checked by another method: with the axis' gain scaled by the gain margin (or rotated
// by the phase margin) the closed loop has an eigenvalue on the unit circle at the crossover.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>

#include <Eigen/Eigenvalues>

#include "codegen/lib/margins.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/loop_margins.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;
using cd = std::complex<double>;

namespace {
constexpr double kDeg = 180.0 / M_PI;
const cd j(0.0, 1.0);
}  // namespace

TEST(LoopMargins, IntegratorLagHasClosedFormPhaseMarginAndNoGainMargin) {
    // L = k / (s (s + a)): |L| = 1 at wc^2 = (sqrt(a^4 + 4 k^2) - a^2) / 2, PM = atan(a / wc);
    // the phase tends to -180 deg and never reaches it: GM infinite.
    for (const auto& ka : {std::pair{1.0, 1.0}, std::pair{100.0, 2.0}, std::pair{4e4, 300.0}}) {
        const double k = ka.first, a = ka.second;  // not a structured binding: C++17 lambdas cannot capture one
        const Margins m = loop_margins([&](double w) { return k / (j * w * (j * w + a)); }, 1e-3, 1e6);
        const double wc = std::sqrt((std::sqrt(a * a * a * a + 4 * k * k) - a * a) / 2);
        EXPECT_NEAR(m.gain_crossover_rad_s, wc, 1e-9 * wc) << "k " << k << " a " << a;
        EXPECT_NEAR(m.phase_margin_deg, std::atan(a / wc) * kDeg, 1e-8);
        EXPECT_EQ(m.gain_margin_db, std::numeric_limits<double>::infinity());
        EXPECT_TRUE(std::isnan(m.phase_crossover_rad_s));
        EXPECT_TRUE(m.phase_crossovers_rad_s.empty());
        EXPECT_EQ(m.gain_crossovers_rad_s.size(), 1u);
    }
}

TEST(LoopMargins, TripleLagHasClosedFormMargins) {
    // L = k / (s + 1)^3: phase -180 deg at w = sqrt(3), |L| = k / 8 there; |L| = 1 at
    // wc = sqrt(k^(2/3) - 1), PM = 180 - 3 atan(wc) deg. k = 8 is the stability boundary.
    for (double k : {2.0, 4.0, 7.5, 12.0}) {
        const Margins m = loop_margins([&](double w) { return k / std::pow(j * w + 1.0, 3); }, 1e-3, 1e4);
        EXPECT_NEAR(m.phase_crossover_rad_s, std::sqrt(3.0), 1e-9);
        EXPECT_NEAR(m.gain_margin_db, 20 * std::log10(8.0 / k), 1e-8) << "k " << k;
        const double wc = std::sqrt(std::pow(k, 2.0 / 3.0) - 1);
        EXPECT_NEAR(m.gain_crossover_rad_s, wc, 1e-9 * wc);
        EXPECT_NEAR(m.phase_margin_deg, 180.0 - 3 * std::atan(wc) * kDeg, 1e-8);
    }
    // k = 12 is unstable: both margins negative
    const Margins u = loop_margins([](double w) { return 12.0 / std::pow(j * w + 1.0, 3); }, 1e-3, 1e4);
    EXPECT_LT(u.gain_margin_db, 0.0);
    EXPECT_LT(u.phase_margin_deg, 0.0);
}

TEST(LoopMargins, DelayedIntegratorHasEveryPhaseCrossover) {
    // L = k exp(-s tau) / s: wc = k, PM = 90 - k tau deg; phase crossovers where
    // w tau = pi/2 + 2 pi n, the first (largest |L|) gives GM = 20 log10(w_pc / k).
    const double k = 10.0, tau = 0.02;
    const Margins m = loop_margins([&](double w) { return k * std::exp(-j * w * tau) / (j * w); }, 1e-2, 2e3, 20000);
    EXPECT_NEAR(m.gain_crossover_rad_s, k, 1e-9 * k);
    EXPECT_NEAR(m.phase_margin_deg, 90.0 - k * tau * kDeg, 1e-7);
    const double wpc = M_PI / 2 / tau;
    EXPECT_NEAR(m.phase_crossover_rad_s, wpc, 1e-8 * wpc);
    EXPECT_NEAR(m.gain_margin_db, 20 * std::log10(wpc / k), 1e-8);
    // 2e3 rad/s * tau = 40 rad: crossovers at (pi/2 + 2 pi n) / tau for n = 0 ... 6
    ASSERT_EQ(m.phase_crossovers_rad_s.size(), 7u);
    for (size_t n = 0; n < 7; ++n)
        EXPECT_NEAR(m.phase_crossovers_rad_s[n], (M_PI / 2 + 2 * M_PI * n) / tau, 1e-7 * wpc) << n;
}

TEST(LoopMargins, BadGridThrows) {
    auto l = [](double) { return cd(1.0); };
    EXPECT_THROW(loop_margins(l, 0.0, 1.0), std::invalid_argument);
    EXPECT_THROW(loop_margins(l, 2.0, 1.0), std::invalid_argument);
    EXPECT_THROW(loop_margins(l, 1.0, 2.0, 1), std::invalid_argument);
}

TEST(LoopAtATime, BreaksTheCharacteristicPolynomial) {
    // det(I - M) = det(I - M_rr) (1 + L_i) (Schur complement), on random complex M of size 1..4
    std::srand(7);
    for (int n = 1; n <= 4; ++n)
        for (int i = 0; i < n; ++i) {
            const Eigen::MatrixXcd m = Eigen::MatrixXcd::Random(n, n);
            Eigen::MatrixXcd mrr(n - 1, n - 1);
            for (int a = 0, ra = 0; a < n; ++a) {
                if (a == i) continue;
                for (int b = 0, rb = 0; b < n; ++b) {
                    if (b == i) continue;
                    mrr(ra, rb++) = m(a, b);
                }
                ++ra;
            }
            const cd lhs = (Eigen::MatrixXcd::Identity(n, n) - m).determinant();
            const cd rest = n > 1 ? (Eigen::MatrixXcd::Identity(n - 1, n - 1) - mrr).determinant() : cd(1.0);
            EXPECT_NEAR(std::abs(lhs - rest * (1.0 + loop_at_a_time(m, i))), 0.0, 1e-12) << "n " << n << " i " << i;
        }
    EXPECT_THROW(loop_at_a_time(Eigen::MatrixXcd::Zero(2, 3), 0), std::invalid_argument);
    EXPECT_THROW(loop_at_a_time(Eigen::MatrixXcd::Zero(2, 2), 2), std::invalid_argument);
}

namespace {

// Closed-loop A of the sampled loop with the plant input y_axis multiplied by gain (complex):
// e = G22 (S y), y = H e, S = diag(1, ..., gain at axis). Built from the state spaces, no
// frequency response.
Eigen::MatrixXcd scaled_closed_loop(const StateSpace& g, const StateSpace& h, int axis, cd gain) {
    const Eigen::Index ng = g.A.rows(), nh = h.A.rows();
    Eigen::MatrixXcd s = Eigen::MatrixXcd::Identity(2, 2);
    s(axis, axis) = gain;
    const Eigen::MatrixXcd dg = g.D.cast<cd>() * s;
    // y = W (Dh Cg xg + Ch xh), W = (I - Dh Dg S)^-1
    const Eigen::MatrixXcd w = (Eigen::MatrixXcd::Identity(2, 2) - h.D.cast<cd>() * dg).inverse();
    Eigen::MatrixXcd ky(2, ng + nh);
    ky << h.D.cast<cd>() * g.C.cast<cd>(), h.C.cast<cd>();
    ky = w * ky;
    Eigen::MatrixXcd ke(2, ng + nh);  // e = Cg xg + Dg S y
    ke << g.C.cast<cd>(), Eigen::MatrixXcd::Zero(2, nh);
    ke += dg * ky;
    Eigen::MatrixXcd a = Eigen::MatrixXcd::Zero(ng + nh, ng + nh);
    a.topLeftCorner(ng, ng) = g.A.cast<cd>();
    a.topRows(ng) += g.B.cast<cd>() * s * ky;
    a.bottomRightCorner(nh, nh) = h.A.cast<cd>();
    a.bottomRows(nh) += h.B.cast<cd>() * ke;
    return a;
}

double distance_to_nearest_eigenvalue(const Eigen::MatrixXcd& a, cd z) {
    const Eigen::VectorXcd ev = Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(a).eigenvalues();
    return (ev.array() - z).abs().minCoeff();
}

}  // namespace

TEST(SampledLoopMargins, ScaledClosedLoopHasAPoleOnTheUnitCircleAtTheCrossover) {
    // the paper's loop (E = 1e5 N/m, Kp 400, Kv 40, ts 1 ms, one step of delay) with a coupled
    // first-order lag compensator: DC gains 0.04 / 0.03 m/s^2 per N (|L(1)| = 10 / 7.5) and a
    // direct cross term
    const sd::LoopSpec s = sd::paper_loop(0.001, 1);
    StateSpace h;
    h.ts = s.ts_s;
    h.A = Eigen::Vector2d(0.9, 0.95).asDiagonal();
    h.B = Eigen::Matrix2d::Identity();
    h.C = Eigen::Vector2d(0.004, 0.0015).asDiagonal();
    h.D = (Eigen::Matrix2d() << 0.0, 0.002, 0.001, 0.0).finished();
    const StateSpace g = sd::loop_plant(s);
    ASSERT_LT(Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(scaled_closed_loop(g, h, 0, 1.0)).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
    const std::vector<Margins> m = sd::sampled_loop_margins(s, h);
    for (int axis = 0; axis < 2; ++axis) {
        const Margins& a = m[static_cast<size_t>(axis)];
        SCOPED_TRACE("axis " + std::to_string(axis));
        ASSERT_TRUE(std::isfinite(a.gain_margin_db));
        ASSERT_TRUE(std::isfinite(a.phase_margin_deg));
        EXPECT_GT(a.gain_margin_db, 0.0);
        EXPECT_GT(a.phase_margin_deg, 0.0);
        const cd zpc = std::polar(1.0, a.phase_crossover_rad_s * s.ts_s), zgc = std::polar(1.0, a.gain_crossover_rad_s * s.ts_s);
        // loop gain times 10^(GM/20): a closed-loop pole at exp(j w_pc ts)
        EXPECT_LT(distance_to_nearest_eigenvalue(scaled_closed_loop(g, h, axis, std::pow(10.0, a.gain_margin_db / 20)), zpc), 1e-7);
        // loop times exp(-j PM): a closed-loop pole at exp(j w_gc ts)
        EXPECT_LT(distance_to_nearest_eigenvalue(scaled_closed_loop(g, h, axis, std::polar(1.0, -a.phase_margin_deg / kDeg)), zgc), 1e-7);
        // and 10 % less gain margin is still stable, 10 % more is not
        const double gm = std::pow(10.0, a.gain_margin_db / 20);
        auto rho = [&](double k) {
            return Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(scaled_closed_loop(g, h, axis, k)).eigenvalues().cwiseAbs().maxCoeff();
        };
        EXPECT_LT(rho(0.9 * gm), 1.0);
        EXPECT_GT(rho(1.1 * gm), 1.0);
    }
}
