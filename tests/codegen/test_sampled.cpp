// test_sampled.cpp: codegen/lib on discrete systems (bilinear maps, unit-circle norm, Stein
// equation) and the sampled loop, checked against closed forms and dense grids.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/sampled_loop.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;
using namespace hc::sd;
using cd = std::complex<double>;

TEST(DiscreteLib, TustinMapsFrequencyByTangent) {
    const StateSpace c = tf2ss({3.0}, {1.0, 2.0});  // 3/(s+2)
    const double T = 0.01;
    const StateSpace d = bilinear_c2d(c, T);
    for (double w : {0.0, 1.0, 50.0, 300.0}) {
        const cd z = std::polar(1.0, w * T);
        const cd s(0.0, 2.0 / T * std::tan(w * T / 2));
        const cd expect = 3.0 / (s + 2.0);
        EXPECT_NEAR(std::abs(transfer_at(d, z)(0, 0) - expect), 0.0, 1e-12) << "w=" << w;
    }
}

TEST(DiscreteLib, PrewarpMatchesAtPrewarpFrequency) {
    const StateSpace c = tf2ss({1.0, 0.0}, {1.0, 0.5, 100.0});
    const double T = 0.01, w0 = 10.0;
    const StateSpace d = bilinear_c2d(c, T, w0);
    const cd expect = transfer_at(c, cd(0, w0))(0, 0);
    EXPECT_NEAR(std::abs(transfer_at(d, std::polar(1.0, w0 * T))(0, 0) - expect), 0.0, 1e-12);
}

TEST(DiscreteLib, WplaneRoundTripAndNormPreserved) {
    StateSpace d;
    d.ts = 0.001;
    d.A = (MatrixXd(2, 2) << 0.9, 0.2, -0.1, 0.5).finished();
    d.B = (MatrixXd(2, 1) << 1.0, 0.3).finished();
    d.C = (MatrixXd(1, 2) << 0.7, -1.0).finished();
    d.D = (MatrixXd(1, 1) << 0.2).finished();
    const StateSpace w = to_wplane(d);
    for (double nu : {0.0, 0.3, 2.0, 40.0}) {
        const cd z = (1.0 + cd(0, nu)) / (1.0 - cd(0, nu));
        EXPECT_NEAR(std::abs(transfer_at(w, cd(0, nu))(0, 0) - transfer_at(d, z)(0, 0)), 0.0, 1e-12);
    }
    const StateSpace back = from_wplane(w, d.ts);
    EXPECT_NEAR((back.A - d.A).norm(), 0.0, 1e-12);
    EXPECT_NEAR((back.B * back.C - d.B * d.C).norm(), 0.0, 1e-12);
    EXPECT_NEAR((back.D - d.D).norm(), 0.0, 1e-12);
}

TEST(DiscreteLib, HinfNormOfFirstOrderClosedForm) {
    // b/(z - a): peak at z = 1 if a > 0 (b/(1-a)), at z = -1 if a < 0 (b/(1+|a|))
    for (double a : {0.5, 0.99, -0.7}) {
        StateSpace g;
        g.ts = 1.0;
        g.A = MatrixXd::Constant(1, 1, a);
        g.B = MatrixXd::Constant(1, 1, 1.0);
        g.C = MatrixXd::Constant(1, 1, 2.0);
        g.D = MatrixXd::Zero(1, 1);
        const double expect = 2.0 / (1.0 - std::abs(a));
        EXPECT_NEAR(hinf_norm(g).value, expect, 1e-9 * expect) << "a=" << a;
    }
}

TEST(DiscreteLib, HinfNormOfResonance) {
    // r^2 pole pair at angle th0: |G| peaks near th0; compare with a brute-force dense grid
    const double r = 0.995, th0 = 0.3;
    StateSpace g;
    g.ts = 1.0;
    g.A = (MatrixXd(2, 2) << 2 * r * std::cos(th0), -r * r, 1.0, 0.0).finished();
    g.B = (MatrixXd(2, 1) << 1.0, 0.0).finished();
    g.C = (MatrixXd(1, 2) << 0.0, 1.0).finished();
    g.D = MatrixXd::Zero(1, 1);
    double best = 0;
    for (int i = 0; i <= 200000; ++i) best = std::max(best, std::abs(transfer_at(g, std::polar(1.0, M_PI * i / 200000))(0, 0)));
    EXPECT_NEAR(hinf_norm(g).value, best, 1e-6 * best);
}

TEST(DiscreteLib, HinfNormOfDenseMimoAgreesWithDenseGrid) {
    // a dense 12-state, 3-input, 2-output system (six damped pole pairs behind a random
    // similarity, so the Hessenberg path reduces and pivots): its norm against the largest
    // singular value over a fine grid of dense-LU evaluations (eval), an independent route
    const int n = 12;
    MatrixXd blk = MatrixXd::Zero(n, n);
    const double rr[6] = {0.9, 0.95, 0.97, 0.8, 0.6, 0.3}, tt[6] = {0.05, 0.3, 0.9, 1.7, 2.5, 3.0};
    for (int k = 0; k < 6; ++k) {
        blk(2 * k, 2 * k) = blk(2 * k + 1, 2 * k + 1) = rr[k] * std::cos(tt[k]);
        blk(2 * k, 2 * k + 1) = rr[k] * std::sin(tt[k]);
        blk(2 * k + 1, 2 * k) = -rr[k] * std::sin(tt[k]);
    }
    std::srand(7);
    const MatrixXd t = MatrixXd::Identity(n, n) + 0.3 * MatrixXd::Random(n, n);
    StateSpace g;
    g.ts = 1.0;
    g.A = t * blk * t.inverse();
    g.B = MatrixXd::Random(n, 3);
    g.C = MatrixXd::Random(2, n);
    g.D = 0.1 * MatrixXd::Random(2, 3);
    double best = 0;
    for (int i = 0; i <= 100000; ++i) {
        Eigen::JacobiSVD<Eigen::MatrixXcd> svd(transfer_at(g, std::polar(1.0, M_PI * i / 100000)));
        best = std::max(best, svd.singularValues()(0));
    }
    const double got = hinf_norm(g).value;
    EXPECT_NEAR(got, best, 1e-6 * best) << "dense-grid maximum " << best << ", norm " << got;
}

TEST(DiscreteLib, HinfNormRefusesUnstable) {
    StateSpace g;
    g.ts = 1.0;
    g.A = MatrixXd::Constant(1, 1, 1.2);
    g.B = g.C = MatrixXd::Constant(1, 1, 1.0);
    g.D = MatrixXd::Zero(1, 1);
    try {
        hinf_norm(g).value;
        FAIL() << "expected a throw";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("not stable"), std::string::npos) << e.what();
    }
}

TEST(DiscreteLib, LyapunovResiduals) {
    const MatrixXd a = (MatrixXd(3, 3) << 0.5, 0.1, 0, -0.2, 0.8, 0.3, 0, 0.1, -0.6).finished();
    const MatrixXd q = (MatrixXd(3, 3) << 2, 0.5, 0, 0.5, 1, 0.1, 0, 0.1, 3).finished();
    const MatrixXd x = dlyap(a, q);
    EXPECT_LT((a * x * a.transpose() + q - x).norm(), 1e-12 * x.norm());
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(x);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    const MatrixXd ac = a - 2 * MatrixXd::Identity(3, 3);
    const MatrixXd xc = lyap(ac, q);
    EXPECT_LT((ac * xc + xc * ac.transpose() + q).norm(), 1e-12 * xc.norm());
}

static StateSpace const_h(double h, double ts) {
    return gain(MatrixXd::Identity(2, 2) * h, ts);
}

TEST(SampledLoop, ZeroCompensatorGivesIdentityForceSensitivity) {
    const LoopSpec s = paper_loop();
    const LoopFigures f = evaluate(s, const_h(0.0, s.ts_s), 0.5);
    ASSERT_TRUE(f.stable);
    // H = 0: f_e = f_d - f_o + E x_e - E r with x_e -> 0 (eq 9: S_ff = I, S_fx = -E... at DC)
    EXPECT_NEAR((f.sff - Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-9);
    EXPECT_NEAR((f.sfx + s.stiffness).norm(), 0.0, 1e-9 * 1e5);
    EXPECT_NEAR(f.sxx.norm(), 0.0, 1e-9);
}

TEST(SampledLoop, ConstantGainDcMatchesEq9) {
    const LoopSpec s = paper_loop();
    const double h = 2e-3;
    const LoopFigures f = evaluate(s, const_h(h, s.ts_s), 0.5);
    ASSERT_TRUE(f.stable);
    // eq 9 at s = 0 with G(0) = Kp, H = h I: S_ff = (I + E h / Kp)^-1, S_xx = G^-1 H S_ff E
    const double sff = 1.0 / (1.0 + 1e5 * h / 400.0);
    EXPECT_NEAR(f.sff(1, 1), sff, 1e-9);
    EXPECT_NEAR(f.sff(0, 0), sff, 1e-9);
    EXPECT_NEAR(f.sxx(0, 0), h / 400.0 * sff * 1e5, 1e-9);
    EXPECT_NEAR(f.sxf(1, 1), -h / 400.0 * sff, 1e-12);
}

TEST(SampledLoop, PolesMatchHandDerivedCharacteristicPolynomial) {
    // Kv = 0, delay 1, H = h: per axis (z-1)^2 z + ts^2/2 (z+1)(Kp + h E) = 0
    LoopSpec s = paper_loop(0.001, 1);
    s.kv = {0.0, 0.0};
    const double h = 1e-2, k = 400.0 + h * 1e5, T = s.ts_s;
    const StateSpace cl = closed_loop_analysis(s, const_h(h, T));
    Eigen::EigenSolver<MatrixXd> es(cl.A);
    // roots of z^3 - 2 z^2 + (1 + c) z + c with c = T^2 k / 2
    const double c = T * T * k / 2;
    for (int i = 0; i < es.eigenvalues().size(); ++i) {
        const cd z = es.eigenvalues()(i);
        const cd p = z * z * z - 2.0 * z * z + (1.0 + c) * z + c;
        EXPECT_LT(std::abs(p), 1e-9) << "eigenvalue " << z;
    }
}

TEST(SampledLoop, LargeGainIsUnstableWithDelay) {
    const LoopSpec s = paper_loop(0.001, 1);
    const LoopFigures f = evaluate(s, const_h(1.0, s.ts_s), 0.1);  // contact at ~316 rad/s... and more
    // (z-1)^2 z + T^2/2 (z+1) k with k = 1e5: c = 0.05 > stability bound of the cubic
    EXPECT_FALSE(f.stable);
    EXPECT_GT(f.max_abs_pole, 1.0);
}

TEST(SampledLoop, ForceRowAtNyquistIsFixedByWeight) {
    // the ZOH double integrator has a zero at z = -1, so f_e,z from d_z there is -1 for every H;
    // weighted by W1f,22(s = inf) = 0.1, the weighted norm is >= 0.1 for every compensator.
    const LoopSpec s = paper_loop();
    for (double h : {0.0, 1e-3, 4e-3}) {
        const StateSpace cl = closed_loop_weighted(s, const_h(h, s.ts_s));
        const MatrixXcd t = transfer_at(cl, cd(-1.0, 0.0));
        EXPECT_NEAR(std::abs(t(1, 1)), 0.1, 1e-9) << "h=" << h;
        EXPECT_GE(evaluate(s, const_h(h, s.ts_s), 0.2).gamma, 0.1 - 1e-12);
    }
}

TEST(SampledLoop, NyquistAmplitudeReadsAlternationNotSteps) {
    const int n = 400, m = 20;
    Eigen::VectorXd alt(n), step(n), cst = Eigen::VectorXd::Constant(n, 3.0);
    for (int k = 0; k < n; ++k) {
        alt(k) = 2.5 * ((k % 2) ? -1.0 : 1.0) + 1.0;  // offset does not count
        step(k) = k < 200 ? 0.0 : 24.0;
    }
    EXPECT_NEAR(sd::nyquist_amplitude(alt, m), 2.5, 1e-12);
    EXPECT_NEAR(sd::nyquist_amplitude(cst, m), 0.0, 1e-12);
    EXPECT_LT(sd::nyquist_amplitude(step, m), 24.0 / m * 1.1);
}

TEST(SampledLoop, DcGainOfSlowPoleIsNotMistakenForIntegrator) {
    StateSpace g;
    g.ts = 0.001;
    g.A = MatrixXd::Constant(1, 1, 1.0 - 1e-7);
    g.B = MatrixXd::Constant(1, 1, 1e5);
    g.C = MatrixXd::Constant(1, 1, 1.0);
    g.D = MatrixXd::Zero(1, 1);
    EXPECT_NEAR(dc_gain(g)(0, 0), 1e12, 1e12 * 1e-6);
}
