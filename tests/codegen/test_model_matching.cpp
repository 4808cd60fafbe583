// Tests for codegen/synth/model_matching on the paper's example (eqs 19-29): the generalized
// plant against eqs 22-23 evaluated by hand at a test frequency, and the design's properties
// (gamma_opt >= 0.1, |W1f,22 S_ff,22| <= gamma_achieved on a dense grid, Q, H and the loop stable,
// eq 12 and eq 9 routes agree).
#include <gtest/gtest.h>

#include <cmath>

#include "model_matching.hpp"
#include "norms.hpp"
#include "ss_ops.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;

namespace {
const Spec& paper() {
    static const Spec s = parse_spec("codegen/specs/lee_yae_example.toml");
    return s;
}
const ContinuousDesign& design() {
    static const ContinuousDesign d = design_continuous(paper());
    return d;
}
}  // namespace

TEST(ModelMatching, PlantMatchesEqs22And23) {
    const Spec& s = paper();
    ModelMatching mm = build_model_matching(s);
    ASSERT_EQ(mm.P.nu(), 6);
    ASSERT_EQ(mm.P.ny(), 8);
    const double w = 3.7;
    const cplx jw(0.0, w);
    const CMat P = FreqResp(mm.P).at_w(w);
    // By hand: G = s^2 + 40 s + 400, E = 1e5, W1x11 = (s+1)/(10s+1), W1f22 = (0.01s+1)/(0.1s+1).
    const cplx G = jw * jw + 40.0 * jw + 400.0, gi = 1.0 / G, egi = 1e5 / G, s2gi = jw * jw / G;
    const cplx w1x = (jw + 1.0) / (10.0 * jw + 1.0), w1f = (0.01 * jw + 1.0) / (0.1 * jw + 1.0);
    CMat T1 = CMat::Zero(6, 4), mT2 = CMat::Zero(6, 2);
    T1(3, 1) = w1f;  // W1f E W2x = W1f
    const CMat rJt = (s.rho * s.jacobian.transpose()).cast<cplx>();
    T1.block(4, 0, 2, 2) = rJt;
    T1.block(4, 2, 2, 2) = rJt;
    mT2(0, 0) = w1x * gi;    // -(-W1x G^-1)
    mT2(3, 1) = -w1f * egi;  // -(W1f E G^-1)
    const CMat Lam = s.lambda.cast<cplx>(), I = CMat::Identity(2, 2);
    mT2.block(4, 0, 2, 2) = -rJt * (Lam * (2.0 * I - s2gi * I) + egi * I);
    EXPECT_LT((P.topLeftCorner(6, 4) - T1).norm(), 1e-12) << "P11 differs from T1 (eq 22)";
    EXPECT_LT((P.topRightCorner(6, 2) - mT2).norm(), 1e-12) << "P12 differs from -T2(:,1) (eq 23)";
    CMat T3 = CMat::Zero(2, 4);
    T3.block(0, 0, 2, 2) = I;
    EXPECT_LT((P.bottomLeftCorner(2, 4) - T3).norm(), 1e-15) << "P21 differs from T3 = [I 0] (eq 19)";
    EXPECT_LT(P.bottomRightCorner(2, 2).norm(), 1e-15);
    // D12 = -rho J^T Lambda: singular values ~ 1e-6.
    Eigen::JacobiSVD<Mat> svd(mm.P.D.block(4, 4, 2, 2));
    EXPECT_LT(svd.singularValues()(0), 1e-5);
    EXPECT_GT(svd.singularValues()(1), 1e-8);
}

TEST(PaperDesign, GammaAboveTheExactLowerBound) {
    const ContinuousDesign& d = design();
    EXPECT_GE(d.hinf.gamma_lower_bound, 0.1 * (1 - 1e-12));
    EXPECT_GE(d.hinf.gamma_opt, 0.1);
    EXPECT_LT(d.hinf.gamma_opt, 0.101) << "the optimum is only slightly above 0.1";
    EXPECT_GE(d.hinf.gamma_achieved, 0.1 * (1 - 1e-9)) << "no proper Q can beat |W1f,22(inf)| = 0.1";
    EXPECT_LE(d.hinf.gamma_achieved, d.hinf.gamma * (1 + 1e-6));
}

TEST(PaperDesign, StableQHAndLoop) {
    const ContinuousDesign& d = design();
    EXPECT_TRUE(is_stable(d.Q)) << "Q must be in RH_inf (eq 10)";
    EXPECT_TRUE(is_stable(d.H)) << "H = Q (I - E G^-1 Q)^-1 must be stable";
    const StateSpace CL = lft(d.mm.P, d.Q, 2, 2);
    EXPECT_TRUE(is_stable(CL));
}

TEST(PaperDesign, WeightedForceBelowGammaOnDenseGrid) {
    const ContinuousDesign& d = design();
    const Spec& s = paper();
    for (double e = -4.0; e <= 7.0; e += 0.005) {
        const double w = std::pow(10.0, e);
        const Sensitivities sq = sensitivities_from_q(s, d.mm, d.Q, w);
        const double v = std::abs(eval_tf(s.w1f(1, 1), w) * sq.Sff(1, 1));
        ASSERT_LE(v, d.hinf.gamma_achieved * (1 + 1e-5)) << "at w = " << w;  // evaluation accuracy ~2e-6 (README)
        // eq 12 (from Q) and eq 9 (from H) must agree.
        const Sensitivities sh = sensitivities_from_h(s, d.mm, d.H, w);
        ASSERT_NEAR(std::abs(sq.Sff(1, 1) - sh.Sff(1, 1)), 0.0, 1e-5 * std::abs(sq.Sff(1, 1)) + 1e-12) << "at w = " << w;
    }
}

TEST(PaperDesign, SynthesisUnderOneSecond) {
    EXPECT_LT(design().synthesis_s, 1.0);
}

// A stiff surface with the paper's rho (E = 1e7 N/m, rho = 1e-6): Q's DC gain sits 1e5 below its
// feedthrough, so a minimal realization that drops a weakly coupled state loses it. The DC value
// of S_ff,zz = 1 - (E/kp) Q_zz(0) (closed form of E G^-1 at s = 0, W1f,zz(0) = 1) must stay below
// gamma, and the loop from the returned Q must keep the norm the synthesis measured.
TEST(StiffSurface, MinimalQKeepsTheLoop) {
    std::string text = read_spec_file("codegen/specs/lee_yae_example.toml");
    auto replace = [&](const std::string& from, const std::string& to) {
        const size_t at = text.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        text.replace(at, from.size(), to);
    };
    replace("stiffness_n_per_m = [1.0e5, 1.0e5]", "stiffness_n_per_m = [1.0e7, 1.0e7]");
    replace("ts_s = 0.001", "ts_s = 0.0001");  // the contact mode (6250 rad/s) below Nyquist
    replace("stiffness_range_n_per_m = [1.0e4, 1.0e6]", "");
    replace("stiffness_grid_points = 9", "");
    replace("force_lowpass_hz = [120.0]", "");
    const Spec s = parse_spec_text(text, "codegen/specs/stiff.toml");
    const ContinuousDesign d = design_continuous(s);
    EXPECT_TRUE(is_stable(d.Q));
    EXPECT_TRUE(is_stable(d.H));
    const StateSpace cl = lft(d.mm.P, d.Q, 2, 2);
    ASSERT_TRUE(is_stable(cl));
    EXPECT_NEAR(hinf_norm(cl).value, d.hinf.gamma_achieved, 1e-6 * d.hinf.gamma_achieved);
    const double q_zz = FreqResp(d.Q).at_w(0.0)(1, 1).real();
    const double s_ff_dc = std::abs(1.0 - 1.0e7 / 400.0 * q_zz);
    EXPECT_LE(s_ff_dc, d.hinf.gamma_achieved * (1 + 1e-3)) << "Q_zz(0) = " << q_zz;
    EXPECT_GE(s_ff_dc, 0.05) << "the force weight's DC gain 1 and gamma ~0.1: S_ff(0) near gamma, not 0";
}
