// test_realize.cpp: the pipeline's realization stage (codegen/emit/pipeline/realize.hpp) on
// hand-made one-state compensators in the paper's 1 ms loop: H = D + C (z - a)^-1 B with a weak
// state (|B| = |C| = 1e-6) and D the impedance gain of codegen/specs/impedance_baseline.toml
// (4.1633e-3 m/s^2/N: damping ratio 0.7, a stable loop there) or 1 m/s^2/N (240 times more: the
// loop that test_emit_pipeline's RefusesUnstableUnlessForced shows unstable).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "codegen/emit/pipeline/realize.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/sampled_loop.hpp"
#include "spec.hpp"

using namespace hc;

namespace {

impl::Candidate one_state(const std::string& path, double d, double ts) {
    impl::Candidate c;
    c.path = path;
    c.method = "full";
    c.full = true;
    c.order = 1;
    c.h.A = Eigen::MatrixXd::Constant(1, 1, 0.5);
    c.h.B = Eigen::MatrixXd::Zero(1, 2);
    c.h.B(0, 1) = 1e-6;
    c.h.C = Eigen::MatrixXd::Zero(2, 1);
    c.h.C(1, 0) = 1e-6;
    c.h.D = Eigen::Matrix2d::Identity() * d;
    c.h.ts = ts;
    return c;
}

}  // namespace

TEST(Realize, TheFirstRankedWithAPassingRealizationIsTakenAndTheOthersSayWhy) {
    const impl::Inputs in(hc::parse_spec("tests/codegen/emit_specs/paper_1ms.toml"));
    const std::vector<impl::Candidate> cs = {one_state("stiff", 1.0, in.loop.ts_s), one_state("soft", 4.1633e-3, in.loop.ts_s)};
    // independent truth first: the double-precision loops of the two designs
    ASSERT_GT(hc::spectral_radius(sd::closed_loop_analysis(in.loop, cs[0].h).A), 1.0);
    ASSERT_LT(hc::spectral_radius(sd::closed_loop_analysis(in.loop, cs[1].h).A), 1.0);
    const impl::Realization r = impl::realize(cs, {{0, impl::kAdmissible}, {1, impl::kAdmissible}}, in);
    EXPECT_TRUE(r.passed);
    EXPECT_EQ(r.pick, 1);
    EXPECT_EQ(r.kind, "modal");  // one real mode: modal and balanced have the same error
    EXPECT_TRUE(r.modal.ok) << r.modal.note;
    EXPECT_LE(r.modal.err, impl::kMaxFloat32RelErr);
    ASSERT_EQ(r.rejected.size(), 1u);
    EXPECT_EQ(r.rejected[0].first, 0);
    EXPECT_NE(r.rejected[0].second.find("no float32-rounded realization passes the loop checks (modal: sampled loop unstable"),
              std::string::npos)
        << r.rejected[0].second;
    // the numbers are the soft design's, rounded to float32
    EXPECT_EQ(r.coeffs.h.D(1, 1), static_cast<double>(static_cast<float>(4.1633e-3)));
}

TEST(Realize, WhenNoneIsRealizableTheFirstRankedKeepsItsOwnNumbers) {
    const impl::Inputs in(hc::parse_spec("tests/codegen/emit_specs/paper_1ms.toml"));
    const std::vector<impl::Candidate> cs = {one_state("stiff", 1.0, in.loop.ts_s), one_state("stiffer", 2.0, in.loop.ts_s)};
    const impl::Realization r = impl::realize(cs, {{0, impl::kAdmissible}, {1, 0}}, in);
    EXPECT_FALSE(r.passed);
    EXPECT_EQ(r.pick, 0);
    EXPECT_EQ(r.ranked.index, 0);
    EXPECT_EQ(r.rejected.size(), 2u);
    // the first ranked candidate's own numbers (D = 1), not the last tried one's (D = 2)
    EXPECT_EQ(r.coeffs.h.D(0, 0), 1.0);
    EXPECT_EQ(r.coeffs.h.D(1, 1), 1.0);
}
