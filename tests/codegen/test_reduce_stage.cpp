// test_reduce_stage.cpp: the pipeline's reduce stage (codegen/emit/pipeline/reduce.hpp) keeps
// every failure as a candidate: a failed design, and a closed-loop Hankel computation that
// throws because the full-order compensator destabilizes the loop (codegen/reduce's
// closed_loop_gramians refuses an unstable loop). The compensator: one weak state at z = 0.5 on a
// 1 m/s^2/N gain, 240x the impedance gain of impedance_baseline.toml, unstable in the paper's
// 1 ms loop (checked first).
#include <gtest/gtest.h>

#include <string>

#include "codegen/emit/pipeline/reduce.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/sampled_loop.hpp"
#include "spec.hpp"

using namespace hc;

namespace {

StateSpace stiff_gain_with_a_weak_state(double ts) {
    StateSpace h;
    h.A = Eigen::MatrixXd::Constant(1, 1, 0.5);
    h.B = Eigen::MatrixXd::Zero(1, 2);
    h.C = Eigen::MatrixXd::Zero(2, 1);
    h.B(0, 1) = h.C(1, 0) = 1e-6;
    h.D = Eigen::Matrix2d::Identity();
    h.ts = ts;
    return h;
}

}  // namespace

TEST(ReduceStage, AFailedClosedLoopReductionIsACandidateWithItsReason) {
    const impl::Inputs in(hc::parse_spec("tests/codegen/emit_specs/paper_1ms.toml"));
    const StateSpace h = stiff_gain_with_a_weak_state(in.loop.ts_s);
    ASSERT_GT(hc::spectral_radius(sd::closed_loop_analysis(in.loop, h).A), 1.0);
    const impl::Reduced r = impl::reduce({"p", h, impl::Reductions::all, ""}, in);
    // full (order 1), the failed clbt (order -1), then order 0 by bt and bsp of the stable part
    ASSERT_EQ(r.candidates.size(), 4u);
    EXPECT_EQ(r.candidates[0].method, "full");
    EXPECT_TRUE(r.candidates[0].full);
    EXPECT_EQ(r.candidates[0].order, 1);
    EXPECT_TRUE(r.candidates[0].failure.empty());
    const impl::Candidate& cl = r.candidates[1];
    EXPECT_EQ(cl.method, "clbt");
    EXPECT_EQ(cl.order, -1);
    EXPECT_NE(cl.failure.find("failed: closed-loop Hankel values: "), std::string::npos) << cl.failure;
    EXPECT_NE(cl.failure.find("the loop with K is unstable"), std::string::npos) << cl.failure;
    EXPECT_FALSE(cl.fig.stable);
    EXPECT_EQ(r.candidates[2].method, "bt");
    EXPECT_EQ(r.candidates[3].method, "bsp");
    EXPECT_EQ(r.candidates[2].order, 0);
    EXPECT_EQ(r.hsv.clhsv.size(), 0);
    EXPECT_EQ(r.hsv.hsv.size(), 1);
}

TEST(ReduceStage, AFailedDesignIsOneCandidateAndAGainIsNotReduced) {
    const impl::Inputs in(hc::parse_spec("tests/codegen/emit_specs/paper_1ms.toml"));
    const impl::Reduced f = impl::reduce({"q", StateSpace{}, impl::Reductions::all, "failed: design: test"}, in);
    ASSERT_EQ(f.candidates.size(), 1u);
    EXPECT_EQ(f.candidates[0].path, "q");
    EXPECT_EQ(f.candidates[0].method, "full");
    EXPECT_EQ(f.candidates[0].failure, "failed: design: test");
    EXPECT_FALSE(f.candidates[0].fig.stable);
    const impl::Reduced g = impl::reduce({"constant", hc::gain(Eigen::Matrix2d::Identity() * 4.1633e-3, in.loop.ts_s),
                                          impl::Reductions::none, ""}, in);
    ASSERT_EQ(g.candidates.size(), 1u);
    EXPECT_EQ(g.candidates[0].method, "gain");
    EXPECT_TRUE(g.candidates[0].full);
    EXPECT_EQ(g.candidates[0].order, 0);
}
