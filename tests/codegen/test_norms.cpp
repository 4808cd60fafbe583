// Tests for codegen/lib/norms: closed forms of the H-infinity and H2 norms, frequency response.
#include <gtest/gtest.h>

#include <cmath>

#include "norms.hpp"
#include "ss_ops.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;

TEST(FreqResp, BadlyScaledMatchesClosedForm) {
    // 1/((s + 1e-3)(s + 1e6)) evaluated at w = 1 and w = 1e6.
    StateSpace G = tf2ss({1.0}, {1.0, 1e6 + 1e-3, 1e3});
    FreqResp f(G);
    for (double w : {1e-4, 1.0, 1e6}) {
        const cplx s(0.0, w);
        const cplx want = 1.0 / ((s + 1e-3) * (s + 1e6));
        EXPECT_NEAR(std::abs(f.at_w(w)(0, 0) - want) / std::abs(want), 0.0, 1e-12) << "w = " << w;
    }
}

TEST(HinfNorm, FirstOrderIsKOverA) {
    for (double a : {0.01, 1.0, 250.0}) {
        const double k = 3.0;
        NormResult r = hinf_norm(tf2ss({k}, {1.0, a}));
        EXPECT_NEAR(r.value, k / a, 1e-8 * k / a) << "a = " << a;
        EXPECT_NEAR(r.peak_w, 0.0, 1e-12);
    }
}

TEST(HinfNorm, LightlyDampedSecondOrder) {
    // w0^2 / (s^2 + 2 zeta w0 s + w0^2): peak 1 / (2 zeta sqrt(1 - zeta^2)) at w0 sqrt(1 - 2 zeta^2).
    for (double zeta : {0.001, 0.01, 0.2}) {
        const double w0 = 7.0;
        NormResult r = hinf_norm(tf2ss({w0 * w0}, {1.0, 2.0 * zeta * w0, w0 * w0}));
        const double want = 1.0 / (2.0 * zeta * std::sqrt(1.0 - zeta * zeta));
        EXPECT_NEAR(r.value, want, 1e-8 * want) << "zeta = " << zeta;
        EXPECT_NEAR(r.peak_w, w0 * std::sqrt(1.0 - 2.0 * zeta * zeta), 1e-3 * w0) << "zeta = " << zeta;
    }
}

TEST(HinfNorm, MimoKnownPeak) {
    // G = U diag(g1, g2) V^T with constant orthogonal U, V: singular values |g1|, |g2|.
    // g1 = 2/(s+1) (peak 2 at 0), g2 = resonance zeta = 0.05, w0 = 3, gain 0.5 (peak 0.5/(2 z sqrt(1-z^2))).
    StateSpace D = append(tf2ss({2.0}, {1.0, 1.0}), tf2ss({0.5 * 9.0}, {1.0, 0.3, 9.0}));
    const double c = std::cos(0.7), s = std::sin(0.7);
    Mat U(2, 2), V(2, 2);
    U << c, -s, s, c;
    V << 0.6, 0.8, -0.8, 0.6;
    StateSpace G = scale_io(D, U, V.transpose());
    const double want = 0.5 / (2.0 * 0.05 * std::sqrt(1.0 - 0.05 * 0.05));
    NormResult r = hinf_norm(G);
    EXPECT_NEAR(r.value, want, 1e-8 * want);
}

TEST(HinfNorm, FeedthroughAtInfinity) {
    // (2 s + 1)/(s + 1): norm 2, reached as w -> inf.
    NormResult r = hinf_norm(tf2ss({2.0, 1.0}, {1.0, 1.0}));
    EXPECT_NEAR(r.value, 2.0, 1e-9);
    EXPECT_TRUE(std::isinf(r.peak_w));
}

TEST(HinfNorm, DiscreteFirstOrder) {
    // b/(z - a): peak b/(1 - a) at w = 0.
    StateSpace G = tf2ss({0.3}, {1.0, -0.8}, 0.01);
    NormResult r = hinf_norm(G);
    EXPECT_NEAR(r.value, 0.3 / 0.2, 1e-8);
}

TEST(HinfNorm, UnstableThrows) {
    try {
        hinf_norm(tf2ss({1.0}, {1.0, -1.0}));
        FAIL();
    } catch (const NumericsError& e) {
        EXPECT_STREQ(e.what(), "hinf_norm: system is not stable (the H-infinity norm is infinite)");
    }
}

TEST(H2Norm, ClosedForms) {
    // k/(s+a): ||G||_2^2 = k^2 / (2a).
    EXPECT_NEAR(h2_norm(tf2ss({3.0}, {1.0, 2.0})), std::sqrt(9.0 / 4.0), 1e-13);
    // w0^2/(s^2 + 2 z w0 s + w0^2): ||G||_2^2 = w0 / (4 z).
    const double w0 = 5.0, z = 0.1;
    EXPECT_NEAR(h2_norm(tf2ss({w0 * w0}, {1.0, 2.0 * z * w0, w0 * w0})), std::sqrt(w0 / (4.0 * z)), 1e-12);
    // discrete b/(z - a): sum b^2 a^(2k) = b^2 / (1 - a^2)
    EXPECT_NEAR(h2_norm(tf2ss({0.3}, {1.0, -0.8}, 0.1)), std::sqrt(0.09 / 0.36), 1e-13);
    EXPECT_THROW(h2_norm(tf2ss({1.0, 0.0}, {1.0, 1.0})), NumericsError);
}

TEST(HankelSV, FirstOrderClosedForm) {
    // k/(s+a): single Hankel singular value k/(2a).
    Vec h = hankel_sv(tf2ss({3.0}, {1.0, 2.0}));
    ASSERT_EQ(h.size(), 1);
    EXPECT_NEAR(h(0), 0.75, 1e-14);
}

TEST(Stability, PolesAndMargins) {
    EXPECT_TRUE(is_stable(tf2ss({1.0}, {1.0, 1.0})));
    EXPECT_FALSE(is_stable(tf2ss({1.0}, {1.0, 0.0, 1.0})));  // poles at +-j
    EXPECT_FALSE(is_stable(tf2ss({1.0}, {1.0, -1.1}, 0.1)));
}
