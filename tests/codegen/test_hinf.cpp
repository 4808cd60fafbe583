// Tests for codegen/synth/hinf: gamma iteration on problems whose optimum is derived by hand.
//
// Model matching z = T1 w - T2 u, y = w, u = Q y:  gamma_opt = inf_Q ||T1 - T2 Q||_inf.
// Hand-derived optimum (one interpolation constraint): with T1 = W = (s + 10)/(s + 1) and
// T2 = W (s - 1)/(s + 1), f = W (1 - ((s-1)/(s+1)) Q) is stable with f(1) = W(1) for every stable Q,
// so ||f||_inf >= |W(1)| = 5.5 (maximum modulus), and Q = (1 - 5.5 / W) (s+1)/(s-1) (stable: the
// zero of 1 - 5.5/W at s = 1 cancels) attains f = 5.5. Hence gamma_opt = 5.5 exactly.
// With a second disturbance entering z through a constant c: ||[f, c]|| = sqrt(|f|^2 + c^2), so
// gamma_opt = sqrt(5.5^2 + c^2), and the D11 bound is |c|.
#include <gtest/gtest.h>

#include <cmath>

#include "hinf.hpp"
#include "norms.hpp"
#include "ss_ops.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;

namespace {
// P = [T1 -T2; 1 0] (SISO blocks), optional extra disturbance with gain c into z.
StateSpace model_matching(const StateSpace& T1, const StateSpace& T2, double c = 0.0, bool extra = false) {
    const auto n1 = T1.nx(), n2 = T2.nx();
    const int mw = extra ? 2 : 1;
    StateSpace P;
    P.A = Mat::Zero(n1 + n2, n1 + n2);
    P.A.topLeftCorner(n1, n1) = T1.A;
    P.A.bottomRightCorner(n2, n2) = T2.A;
    P.B = Mat::Zero(n1 + n2, mw + 1);
    P.B.block(0, 0, n1, 1) = T1.B;
    P.B.block(n1, mw, n2, 1) = T2.B;
    P.C = Mat::Zero(2, n1 + n2);
    P.C.block(0, 0, 1, n1) = T1.C;
    P.C.block(0, n1, 1, n2) = -T2.C;
    P.D = Mat::Zero(2, mw + 1);
    P.D(0, 0) = T1.D(0, 0);
    if (extra) P.D(0, 1) = c;
    P.D(0, mw) = -T2.D(0, 0);
    P.D(1, 0) = 1.0;
    return P;
}
StateSpace W() { return tf2ss({1.0, 10.0}, {1.0, 1.0}); }
StateSpace T2(double scale = 1.0) { return series(tf2ss({scale, -scale}, {1.0, 1.0}), W()); }

void expect_verified(const HinfResult& r, double want, double tol) {
    EXPECT_NEAR(r.gamma_opt, want, tol * want) << "gamma_opt: expected " << want << " got " << r.gamma_opt;
    EXPECT_GE(r.gamma_opt, want * (1.0 - 1e-9)) << "gamma_opt below the proven optimum";
    EXPECT_TRUE(r.closed_loop_stable);
    EXPECT_TRUE(is_stable(r.closed_loop));
    EXPECT_LE(r.gamma_achieved, r.gamma * (1.0 + 1e-6));
    EXPECT_GE(r.gamma_achieved, want * (1.0 - 1e-9)) << "achieved below the optimum: the norm check is wrong";
}
}  // namespace

TEST(Hinf, ScalarModelMatchingKnownOptimum) {
    HinfOptions o;
    o.gamma_rel_tol = 1e-7;
    o.backoff = 1e-3;
    HinfResult r = hinf_synthesize(model_matching(W(), T2()), 1, 1, o);
    expect_verified(r, 5.5, 1e-5);
    EXPECT_NEAR(r.gamma, 1.001 * r.gamma_opt, 1e-12);
    // Independent check of the closed loop on a grid: |W (1 - T2' Q)| <= gamma_achieved.
    FreqResp f(r.closed_loop);
    for (double w = 1e-3; w < 1e4; w *= 1.3) EXPECT_LE(std::abs(f.at_w(w)(0, 0)), r.gamma_achieved * (1 + 1e-9));
}

TEST(Hinf, BadlyScaledD12SameOptimum) {
    // u enters through 1e-6 T2: the optimum is unchanged (Q scales by 1e6).
    HinfResult r = hinf_synthesize(model_matching(W(), T2(1e-6)), 1, 1);
    expect_verified(r, 5.5, 1e-5);
}

TEST(Hinf, D11NonzeroExtraDisturbance) {
    const double c = 3.0;
    HinfResult r = hinf_synthesize(model_matching(W(), T2(), c, true), 1, 1);
    EXPECT_NEAR(r.gamma_lower_bound, c, 1e-12);
    expect_verified(r, std::sqrt(5.5 * 5.5 + c * c), 1e-5);
}

TEST(Hinf, D22NonzeroLoopShift) {
    // y = w + 0.5 u: the controller sees its own output; the optimum does not change.
    StateSpace P = model_matching(W(), T2());
    P.D(1, 1) = 0.5;
    HinfResult r = hinf_synthesize(P, 1, 1);
    expect_verified(r, 5.5, 1e-5);
}

TEST(Hinf, StaticFeedthroughOnly) {
    // T1 = 2, T2 = (s+2)/(s+1) minimum phase and biproper: Q = T1/T2 gives 0, so gamma_opt -> 0;
    // the iteration must stop at a small gamma and still verify.
    HinfResult r = hinf_synthesize(model_matching(tf2ss({2.0}, {1.0}), tf2ss({1.0, 2.0}, {1.0, 1.0})), 1, 1);
    EXPECT_LT(r.gamma_opt, 1e-5);
    EXPECT_TRUE(r.closed_loop_stable);
    EXPECT_LE(r.gamma_achieved, r.gamma * (1 + 1e-6));
}

namespace {
void expect_assumption(const StateSpace& P, const std::string& text) {
    try {
        hinf_synthesize(P, 1, 1);
        FAIL() << "expected HinfAssumptionError containing: " << text;
    } catch (const HinfAssumptionError& e) {
        EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << "expected: " << text << "\n got: " << e.what();
    }
}
}  // namespace

TEST(HinfAssumptions, D12RankDeficient) {
    StateSpace P = model_matching(W(), series(tf2ss({1.0}, {1.0, 1.0}), W()));  // T2 strictly proper
    expect_assumption(P, "D12 does not have full column rank");
}

TEST(HinfAssumptions, D21RankDeficient) {
    StateSpace P = model_matching(W(), T2());
    P.D(1, 0) = 0.0;
    P.C(1, 0) = 1.0;  // y = x1: strictly proper measurement
    expect_assumption(P, "D21 does not have full row rank");
}

TEST(HinfAssumptions, ImaginaryAxisZero) {
    StateSpace P = model_matching(W(), tf2ss({1.0, 0.0, 1.0}, {1.0, 1.0, 1.0}));  // T2 zeros at +-j
    expect_assumption(P, "[A - jwI, B2; C1, D12] loses column rank on the imaginary axis");
}

TEST(HinfAssumptions, UnstableWeightNotStabilizable) {
    StateSpace P = model_matching(tf2ss({1.0}, {1.0, -1.0}), T2());  // T1 unstable: u cannot reach it
    expect_assumption(P, "(A, B2) is not stabilizable");
}

// The gamma bisection is bounded below one ulp of tolerance (1e-17 looped forever): it ends, and
// the gamma it finds agrees with the one at 1e-9.
TEST(HinfBisection, ToleranceBelowOneUlpEnds) {
    StateSpace P;
    P.A = Mat::Constant(1, 1, -1.0);
    P.B = (Mat(1, 2) << 1.0, 1.0).finished();
    P.C = (Mat(2, 1) << 1.0, 1.0).finished();
    P.D = (Mat(2, 2) << 0.0, 1.0, 1.0, 0.0).finished();
    HinfOptions o;
    o.gamma_rel_tol = 1e-17;
    const HinfResult a = hinf_synthesize(P, 1, 1, o);
    o.gamma_rel_tol = 1e-9;
    const HinfResult b = hinf_synthesize(P, 1, 1, o);
    EXPECT_NEAR(a.gamma_opt, b.gamma_opt, 2e-9 * b.gamma_opt);
    EXPECT_LT(a.iterations, 300);
}

// A known gamma_opt skips the bisection; the bisection is deterministic, so the controller at
// another backoff is bit for bit the one a full run forms (what the w-plane solver's memo uses).
TEST(HinfBisection, KnownOptimumGivesTheSameController) {
    const StateSpace P = model_matching(W(), T2());
    HinfOptions o;
    o.backoff = 1e-2;
    const HinfResult full = hinf_synthesize(P, 1, 1, o);
    EXPECT_EQ(hinf_gamma_opt(P, 1, 1, o), full.gamma_opt);
    o.gamma_opt = full.gamma_opt;
    const HinfResult known = hinf_synthesize(P, 1, 1, o);
    EXPECT_EQ(known.gamma_opt, full.gamma_opt);
    EXPECT_EQ(known.iterations, 0);
    EXPECT_TRUE(known.K.A == full.K.A && known.K.B == full.K.B && known.K.C == full.K.C && known.K.D == full.K.D);
    EXPECT_EQ(known.gamma_achieved, full.gamma_achieved);
}
