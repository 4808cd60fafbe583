// Tests for codegen/lib/ss_ops: interconnections checked pointwise against transfer-function
// algebra of the frequency responses, minimal realization against known orders.
#include <gtest/gtest.h>

#include <cmath>

#include "norms.hpp"
#include "ss_ops.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;

namespace {
StateSpace first_order(double k, double a) { return tf2ss({k}, {1.0, a}); }
cplx tf(const std::vector<double>& num, const std::vector<double>& den, cplx s) {
    cplx n = 0.0, d = 0.0;
    for (double c : num) n = n * s + c;
    for (double c : den) d = d * s + c;
    return n / d;
}
const cplx s1(0.3, 1.7);
}  // namespace

TEST(Tf2ss, MatchesPolynomialRatio) {
    const std::vector<double> num{2.0, -1.0, 5.0}, den{3.0, 1.0, 4.0, 2.0};
    StateSpace G = tf2ss(num, den);
    ASSERT_EQ(G.nx(), 3);
    EXPECT_NEAR(std::abs(FreqResp(G).at_s(s1)(0, 0) - tf(num, den, s1)), 0.0, 1e-13);
    StateSpace B = tf2ss({0.01, 1.0}, {0.1, 1.0});  // biproper, D = 0.1
    EXPECT_NEAR(B.D(0, 0), 0.1, 1e-15);
    EXPECT_NEAR(std::abs(FreqResp(B).at_s(s1)(0, 0) - tf({0.01, 1.0}, {0.1, 1.0}, s1)), 0.0, 1e-14);
    StateSpace Z = tf2ss({0.0}, {1.0});
    EXPECT_EQ(Z.nx(), 0);
    EXPECT_EQ(Z.D(0, 0), 0.0);
}

TEST(Tf2ss, ImproperThrows) {
    try {
        tf2ss({1.0, 0.0, 0.0}, {1.0, 1.0});
        FAIL();
    } catch (const NumericsError& e) {
        EXPECT_STREQ(e.what(), "tf2ss: improper transfer function (numerator degree > denominator degree)");
    }
}

TEST(Interconnect, SeriesParallelFeedback) {
    const StateSpace G1 = first_order(2.0, 1.0), G2 = first_order(3.0, 5.0);
    const cplx g1 = 2.0 / (s1 + 1.0), g2 = 3.0 / (s1 + 5.0);
    EXPECT_NEAR(std::abs(FreqResp(series(G1, G2)).at_s(s1)(0, 0) - g1 * g2), 0.0, 1e-14);
    EXPECT_NEAR(std::abs(FreqResp(parallel(G1, G2)).at_s(s1)(0, 0) - (g1 + g2)), 0.0, 1e-14);
    EXPECT_NEAR(std::abs(FreqResp(feedback(G1, G2, -1)).at_s(s1)(0, 0) - g1 / (1.0 + g1 * g2)), 0.0, 1e-14);
    EXPECT_NEAR(std::abs(FreqResp(feedback(G1, G2, +1)).at_s(s1)(0, 0) - g1 / (1.0 - g1 * g2)), 0.0, 1e-14);
    const CMat ap = FreqResp(append(G1, G2)).at_s(s1);
    EXPECT_NEAR(std::abs(ap(0, 0) - g1), 0.0, 1e-14);
    EXPECT_NEAR(std::abs(ap(1, 1) - g2), 0.0, 1e-14);
    EXPECT_EQ(ap(0, 1), cplx(0.0));
}

TEST(Interconnect, LftMatchesFormula) {
    // P = [P11 P12; P21 P22] of first-order blocks, K first-order with D != 0; compare with
    // Fl(P, K) = P11 + P12 K (1 - P22 K)^-1 P21.
    StateSpace P11 = first_order(1.0, 2.0), P12 = tf2ss({1.0, 3.0}, {1.0, 4.0}), P21 = first_order(2.0, 1.0),
               P22 = tf2ss({0.5, 1.0}, {1.0, 6.0});
    // Stack into one realization: states of all four blocks.
    StateSpace top = append(P11, P12), bot = append(P21, P22);
    StateSpace P = append(top, bot);
    // Inputs of P: [w, u]; the append gives 4 inputs [w, u, w, u] -> combine with a static map.
    Mat Min(4, 2);
    Min << 1, 0, 0, 1, 1, 0, 0, 1;
    Mat Mout(2, 4);
    Mout << 1, 1, 0, 0, 0, 0, 1, 1;
    P = scale_io(P, Mout, Min);
    StateSpace K = tf2ss({1.0, 1.0}, {1.0, 3.0});
    const cplx p11 = 1.0 / (s1 + 2.0), p12 = (s1 + 3.0) / (s1 + 4.0), p21 = 2.0 / (s1 + 1.0),
               p22 = (0.5 * s1 + 1.0) / (s1 + 6.0), k = (s1 + 1.0) / (s1 + 3.0);
    const cplx want = p11 + p12 * k / (1.0 - p22 * k) * p21;
    EXPECT_NEAR(std::abs(FreqResp(lft(P, K, 1, 1)).at_s(s1)(0, 0) - want), 0.0, 1e-13);
}

// Zero-size blocks (regression: the sanitized build stopped at UBSan's "reference binding to null
// pointer" in Eigen's FullPivLU solve of an empty right-hand side, lft on a static controller as
// hinf_synthesize's unscale builds it with feedback(K0, gain(D22))).
TEST(Interconnect, LftWithStaticControllerMatchesFormula) {
    // K = gain(d), nk = 0: Fl(P, K) = P11 + P12 d (1 - P22 d)^-1 P21 with P = [g g; g g] from
    // feedback's own construction, i.e. the closed loop g / (1 + g d) of negative feedback.
    const StateSpace G = first_order(2.0, 1.0);
    const double d = 0.7;
    const StateSpace T = feedback(G, gain(Mat::Constant(1, 1, d)), -1);
    ASSERT_EQ(T.nx(), 1);
    const cplx g = 2.0 / (s1 + 1.0);
    EXPECT_NEAR(std::abs(FreqResp(T).at_s(s1)(0, 0) - g / (1.0 + g * d)), 0.0, 1e-14);
    // Static plant and static controller: nothing but matrices of zero width anywhere.
    Mat Dp(2, 2);
    Dp << 1.0, 2.0, 3.0, 0.5;
    const StateSpace S = lft(gain(Dp), gain(Mat::Constant(1, 1, d)), 1, 1);
    EXPECT_EQ(S.nx(), 0);
    EXPECT_NEAR(S.D(0, 0), 1.0 + 2.0 * d / (1.0 - 0.5 * d) * 3.0, 1e-14);
}

TEST(Interconnect, LftWithEmptyChannelsIsP11) {
    // ny = nu = 0: K has no inputs and no outputs, Fl(P, K) = P11 = P itself.
    const StateSpace P = append(first_order(1.0, 2.0), first_order(3.0, 4.0));
    StateSpace K0 = gain(Mat(0, 0));
    const StateSpace F = lft(P, K0, 0, 0);
    ASSERT_EQ(F.nx(), 2);
    ASSERT_EQ(F.ny(), 2);
    ASSERT_EQ(F.nu(), 2);
    const CMat want = FreqResp(P).at_s(s1), got = FreqResp(F).at_s(s1);
    EXPECT_NEAR((want - got).norm(), 0.0, 1e-15) << "want\n" << want << "\ngot\n" << got;
    // A dynamic K with no channels: its states are appended, unobservable and uncontrollable.
    StateSpace K1;
    K1.A = Mat::Constant(1, 1, -5.0);
    K1.B = Mat(1, 0);
    K1.C = Mat(0, 1);
    K1.D = Mat(0, 0);
    const StateSpace F1 = lft(P, K1, 0, 0);
    ASSERT_EQ(F1.nx(), 3);
    EXPECT_EQ(F1.A(2, 2), -5.0);
    EXPECT_NEAR((FreqResp(F1).at_s(s1) - want).norm(), 0.0, 1e-15);
}

TEST(Bilinear, SystemWithoutInputs) {
    // nu = 0: B and D have no columns; the map of A is the Cayley transform on its own.
    StateSpace G;
    G.A = Mat::Constant(1, 1, -3.0);
    G.B = Mat(1, 0);
    G.C = Mat::Constant(1, 1, 1.0);
    G.D = Mat(1, 0);
    const double ts = 0.01, al = 2.0 / ts;
    const StateSpace Gd = bilinear_c2d(G, ts);
    ASSERT_EQ(Gd.B.cols(), 0);
    ASSERT_EQ(Gd.D.cols(), 0);
    EXPECT_NEAR(Gd.A(0, 0), (al - 3.0) / (al + 3.0), 1e-15);
    const StateSpace Gc = bilinear_d2c(Gd);
    EXPECT_NEAR(Gc.A(0, 0), -3.0, 1e-12);
    // n = 0 as well: a static system with no inputs maps to itself.
    const StateSpace E = bilinear_c2d(gain(Mat(2, 0)), ts);
    EXPECT_EQ(E.nx(), 0);
    EXPECT_EQ(E.D.rows(), 2);
    EXPECT_EQ(E.D.cols(), 0);
    Mat D2(1, 1);
    D2 << 4.0;
    EXPECT_EQ(bilinear_d2c(bilinear_c2d(gain(D2), ts)).D(0, 0), 4.0);
}

TEST(Interconnect, SizeMismatchThrows) {
    StateSpace G1 = first_order(1.0, 1.0);
    StateSpace G2 = append(G1, G1);
    try {
        series(G1, G2);
        FAIL();
    } catch (const NumericsError& e) {
        EXPECT_STREQ(e.what(), "series: outputs of G1 do not match inputs of G2");
    }
}

TEST(Minreal, RemovesCancellationsKeepsResponse) {
    // (s+1)/((s+1)(s+2)) realized in 2 states, plus a parallel copy: minimal order 1.
    StateSpace G = tf2ss({1.0, 1.0}, {1.0, 3.0, 2.0});
    StateSpace G2 = parallel(G, G);  // 4 states, minimal 1
    StateSpace M = minreal(G2);
    EXPECT_EQ(M.nx(), 1);
    EXPECT_NEAR(std::abs(FreqResp(M).at_s(s1)(0, 0) - 2.0 / (s1 + 2.0)), 0.0, 1e-12);
    StateSpace Gm = minreal(append(first_order(1, 1), first_order(2, 3)));
    EXPECT_EQ(Gm.nx(), 2) << "a minimal system must keep its order";
}

TEST(Bilinear, RoundTripAndFrequencyWarping) {
    StateSpace G = tf2ss({1.0, 2.0}, {1.0, 0.4, 9.0});
    const double ts = 0.01;
    StateSpace Gd = bilinear_c2d(G, ts);
    // G_d(e^{j w ts}) = G(j (2/ts) tan(w ts / 2))
    const double w = 50.0;
    const cplx gd = FreqResp(Gd).at_w(w)(0, 0), gc = FreqResp(G).at_w(2.0 / ts * std::tan(w * ts / 2.0))(0, 0);
    EXPECT_NEAR(std::abs(gd - gc), 0.0, 1e-12);
    StateSpace Gc = bilinear_d2c(Gd);
    EXPECT_NEAR(std::abs(FreqResp(Gc).at_s(s1)(0, 0) - FreqResp(G).at_s(s1)(0, 0)), 0.0, 1e-11);
}

// The sample-time rule of combinations: a static gain takes the other's ts, float32-rounded
// steps combine, different steps are an error naming the operation.
TEST(CommonTs, GainsTakeTheOtherStepAndDifferentStepsThrow) {
    StateSpace d = tf2ss({1.0}, {1.0, -0.5}, 0.001);
    const StateSpace k = gain(Mat::Identity(1, 1), 0.0);
    EXPECT_EQ(series(k, d).ts, 0.001);
    EXPECT_EQ(append(d, k).ts, 0.001);
    StateSpace d32 = d;
    d32.ts = static_cast<double>(0.001f);
    EXPECT_EQ(series(d, d32).ts, 0.001);
    StateSpace d2 = d;
    d2.ts = 0.002;
    try {
        series(d, d2);
        FAIL() << "expected a throw";
    } catch (const NumericsError& e) {
        EXPECT_NE(std::string(e.what()).find("series: systems have different sample times"), std::string::npos) << e.what();
    }
}
