// test_reduce_zero_size.cpp: reduction to order 0 (regression: the sanitized build stopped at
// UBSan's "reference binding to null pointer" in Eigen's FullPivLU solve of A21, which has no
// columns at order 0, while hinfgen reduced a design's compensator). Singular perturbation to
// order 0 keeps the DC gain exactly: the result is the static gain G(1) (discrete) or G(0)
// (continuous), computed here by hand.
#include <gtest/gtest.h>

#include "codegen/reduce/reduce.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;
using hc::red::MatrixXd;

TEST(ReduceZeroSize, SpaToOrderZeroIsTheDcGainDiscrete) {
    // G(z) = 0.5 + 0.3 / (z - 0.8) -> G(1) = 0.5 + 0.3 / 0.2 = 2.0
    StateSpace g;
    g.ts = 1e-3;
    g.A = MatrixXd::Constant(1, 1, 0.8);
    g.B = MatrixXd::Constant(1, 1, 1.0);
    g.C = MatrixXd::Constant(1, 1, 0.3);
    g.D = MatrixXd::Constant(1, 1, 0.5);
    const StateSpace r = red::balanced_spa(g, 0);
    EXPECT_EQ(r.nx(), 0);
    ASSERT_EQ(r.D.rows(), 1);
    ASSERT_EQ(r.D.cols(), 1);
    EXPECT_NEAR(r.D(0, 0), 2.0, 1e-12);
    EXPECT_EQ(r.ts, g.ts);
}

TEST(ReduceZeroSize, SpaToOrderZeroIsTheDcGainContinuousMimo) {
    // Two decoupled first-order lags and a coupling in D: G(0) = D - C A^-1 B by hand.
    StateSpace g;
    g.ts = 0.0;
    g.A = (MatrixXd(2, 2) << -1.0, 0.0, 0.0, -4.0).finished();
    g.B = (MatrixXd(2, 2) << 1.0, 0.0, 0.0, 2.0).finished();
    g.C = (MatrixXd(2, 2) << 3.0, 0.0, 0.0, 1.0).finished();
    g.D = (MatrixXd(2, 2) << 0.0, 0.1, 0.0, 0.0).finished();
    const MatrixXd want = (MatrixXd(2, 2) << 3.0, 0.1, 0.0, 0.5).finished();
    const StateSpace r = red::balanced_spa(g, 0);
    EXPECT_EQ(r.nx(), 0);
    EXPECT_NEAR((r.D - want).norm(), 0.0, 1e-12) << "want\n" << want << "\ngot\n" << r.D;
}
