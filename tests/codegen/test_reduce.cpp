// test_reduce.cpp: order reduction checked against closed forms and the known error bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "codegen/reduce/reduce.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;
using hc::red::MatrixXd;
using hc::red::VectorXd;
using cd = std::complex<double>;

// A stable discrete 2x2 system of order 6 with well-spread poles (fixed, not random).
static StateSpace test_system() {
    StateSpace g;
    g.ts = 0.001;
    g.A = MatrixXd::Zero(6, 6);
    const double poles[6] = {0.95, 0.6, -0.3, 0.1, 0.99, -0.8};
    for (int i = 0; i < 6; ++i) g.A(i, i) = poles[i];
    g.A(0, 1) = 0.3;
    g.A(2, 3) = -0.2;
    g.A(4, 5) = 0.1;
    g.B = (MatrixXd(6, 2) << 1, 0, 0.5, 1, 0.2, -0.3, 1, 0.1, 0.05, 0.4, -0.6, 0.2).finished();
    g.C = (MatrixXd(2, 6) << 1, 0.2, -0.5, 0.3, 0.1, 0.4, 0, 1, 0.3, -0.2, 0.02, 0.5).finished();
    g.D = (MatrixXd(2, 2) << 0.1, 0, 0, -0.2).finished();
    return g;
}

static StateSpace diff(const StateSpace& a, const StateSpace& b) {
    StateSpace nb = b;
    nb.C = -nb.C;
    nb.D = -nb.D;
    return red::add(a, nb);
}

TEST(Reduce, HankelSingularValueOfFirstOrder) {
    StateSpace d;
    d.ts = 1.0;
    d.A = MatrixXd::Constant(1, 1, 0.6);
    d.B = MatrixXd::Constant(1, 1, 2.0);
    d.C = MatrixXd::Constant(1, 1, 1.5);
    d.D = MatrixXd::Zero(1, 1);
    EXPECT_NEAR(red::hankel_sv(d)(0), 3.0 / (1 - 0.36), 1e-12);
    StateSpace c = d;
    c.ts = 0.0;
    c.A(0, 0) = -4.0;
    EXPECT_NEAR(red::hankel_sv(c)(0), 3.0 / 8.0, 1e-12);
}

TEST(Reduce, BalancedRealizationHasEqualDiagonalGramians) {
    const StateSpace b = red::balanced_realization(test_system());
    const MatrixXd p = hc::dlyap(b.A, b.B * b.B.transpose());
    const MatrixXd q = hc::dlyap(b.A.transpose(), b.C.transpose() * b.C);
    const VectorXd s = red::hankel_sv(test_system());
    EXPECT_LT((p - MatrixXd(s.asDiagonal())).norm(), 1e-9 * s(0));
    EXPECT_LT((q - MatrixXd(s.asDiagonal())).norm(), 1e-9 * s(0));
}

TEST(Reduce, TruncationAndSpaObeyTheTwiceTailBound) {
    const StateSpace g = test_system();
    const VectorXd s = red::hankel_sv(g);
    for (int r = 1; r < 6; ++r) {
        const double tail = 2.0 * s.tail(6 - r).sum();
        const double ebt = hc::hinf_norm(diff(g, red::balanced_truncation(g, r))).value;
        const double espa = hc::hinf_norm(diff(g, red::balanced_spa(g, r))).value;
        EXPECT_LE(ebt, tail * (1 + 1e-9)) << "order " << r;
        EXPECT_LE(espa, tail * (1 + 1e-9)) << "order " << r;
        EXPECT_GE(ebt, s(r) * (1 - 1e-9)) << "order " << r;  // Hankel lower bound
    }
}

TEST(Reduce, SpaMatchesDcGainExactly) {
    const StateSpace g = test_system();
    for (int r = 1; r < 6; ++r)
        EXPECT_LT((hc::dc_gain(red::balanced_spa(g, r)) - hc::dc_gain(g)).norm(), 1e-10) << r;
}

TEST(Reduce, SplitStableSumsBackAndSeparates) {
    StateSpace g = test_system();
    g.A(1, 1) = 1.3;   // unstable real pole
    g.A(5, 5) = -1.1;  // unstable negative pole
    const red::Split sp = red::split_stable(g);
    EXPECT_EQ(sp.stable.nx(), 4);
    EXPECT_EQ(sp.unstable.nx(), 2);
    EXPECT_LT(hc::spectral_radius(sp.stable.A), 1.0);
    for (double th : {0.1, 1.0, 2.5}) {
        const cd z = std::polar(1.0, th);
        EXPECT_LT((hc::transfer_at(g, z) - hc::transfer_at(red::add(sp.stable, sp.unstable), z)).norm(), 1e-10);
    }
}

TEST(Reduce, ModalFormIsBlockDiagonalAndEquivalent) {
    StateSpace g = test_system();
    g.A(0, 1) = 0.3;
    g.A(1, 0) = -0.4;  // complex pair
    const StateSpace m = red::modal_form(g);
    for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c)
            if (std::abs(r - c) > 1) { EXPECT_EQ(m.A(r, c), 0.0); }
    const cd z = std::polar(1.0, 0.7);
    EXPECT_LT((hc::transfer_at(g, z) - hc::transfer_at(m, z)).norm(), 1e-10);
}

TEST(Reduce, ClosedLoopGramiansWithoutLoopAreOpenLoopOnes) {
    const StateSpace k = test_system();
    StateSpace g22 = hc::gain(MatrixXd::Zero(2, 2), k.ts);
    const VectorXd a = red::closed_loop_hsv(k, g22), b = red::hankel_sv(k);
    EXPECT_LT((a - b).norm(), 1e-9 * b(0));
}

TEST(Reduce, ClosedLoopReductionAtFullOrderIsExact) {
    const StateSpace k = test_system();
    StateSpace g22;
    g22.ts = k.ts;
    g22.A = MatrixXd::Constant(1, 1, 0.5);
    g22.B = (MatrixXd(1, 2) << 0.1, -0.05).finished();
    g22.C = (MatrixXd(2, 1) << 0.03, 0.02).finished();  // small loop gain: the loop is stable
    g22.D = MatrixXd::Zero(2, 2);
    const StateSpace kr = red::closed_loop_reduction(k, g22, 6);
    const cd z = std::polar(1.0, 0.4);
    EXPECT_LT((hc::transfer_at(k, z) - hc::transfer_at(kr, z)).norm(), 1e-9);
}

TEST(Reduce, OpenLoopMethodsRefuseUnstable) {
    StateSpace g = test_system();
    g.A(0, 0) = 1.5;
    try {
        red::balanced_truncation(g, 2);
        FAIL() << "expected a throw";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("unstable"), std::string::npos) << e.what();
    }
}

// The every-order classes compute the gramians once; each order must be what the per-order
// functions (which compute them again) give, bit for bit, and so must the failures.
static bool same(const StateSpace& a, const StateSpace& b) {
    return a.ts == b.ts && a.A == b.A && a.B == b.B && a.C == b.C && a.D == b.D;
}

TEST(Reduce, EveryOrderClassesEqualThePerOrderFunctions) {
    const StateSpace g = test_system();
    const red::BalancedOrders bo(g);
    EXPECT_EQ(bo.hsv(), red::hankel_sv(g));
    for (int r = 0; r <= 6; ++r) {
        EXPECT_TRUE(same(bo.truncation(r), red::balanced_truncation(g, r))) << "bt order " << r;
        EXPECT_TRUE(same(bo.spa(r), red::balanced_spa(g, r))) << "spa order " << r;
    }
    StateSpace g22;
    g22.ts = g.ts;
    g22.A = MatrixXd::Constant(1, 1, 0.5);
    g22.B = (MatrixXd(1, 2) << 0.1, -0.05).finished();
    g22.C = (MatrixXd(2, 1) << 0.03, 0.02).finished();
    g22.D = MatrixXd::Zero(2, 2);
    const red::ClosedLoopOrders co(g, g22);
    EXPECT_EQ(co.hsv(), red::closed_loop_hsv(g, g22));
    for (int r = 0; r <= 6; ++r) EXPECT_TRUE(same(co.reduction(r), red::closed_loop_reduction(g, g22, r))) << "clbt order " << r;
    StateSpace u = g;
    u.A(0, 0) = 1.5;
    EXPECT_THROW(red::BalancedOrders{u}, std::runtime_error);
    EXPECT_THROW(bo.spa(7), std::runtime_error);
}
