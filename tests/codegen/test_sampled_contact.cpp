// Tests of codegen/sampled/contact_plant: the sampled loop with the contact force acting on the
// arm between samples. Independent truths: with no surface it is the double-integrator plant of
// sampled_loop (the cancellation has nothing to cancel); at DC the held cancellation equals the
// contact force, so the DC gains equal those of analysis_plant on the same stiffness (eq 9);
// the force low-pass passes DC and blocks Nyquist (Butterworth, Tustin zero at z = -1); and the
// plant agrees with a fine-step RK4 simulation of the hybrid loop written from the physics.
#include <gtest/gtest.h>

#include <complex>
#include <cstdlib>

#include "codegen/sampled/contact_plant.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/sampled_loop.hpp"

namespace {
using hc::StateSpace;
namespace sd = hc::sd;

double max_diff(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST(ContactPlant, NoSurfaceEqualsTheDoubleIntegratorPlant) {
    sd::LoopSpec s = sd::paper_loop();
    s.stiffness.setZero();
    const StateSpace a = sd::analysis_plant(s), c = sd::contact_plant(s, Eigen::Matrix2d::Zero());
    for (double th : {0.01, 0.3, 1.0, 2.5, 3.1}) {
        const std::complex<double> z = std::polar(1.0, th);
        const double d = max_diff(hc::transfer_at(a, z), hc::transfer_at(c, z));
        EXPECT_LT(d, 1e-9 * (1.0 + hc::transfer_at(a, z).cwiseAbs().maxCoeff())) << "theta " << th << ": max |diff| " << d;
    }
}

TEST(ContactPlant, DcGainsEqualAnalysisPlantOnTheSameSurface) {
    // closed with a constant H so that the loop is stable and has a DC gain
    sd::LoopSpec s = sd::paper_loop();
    const StateSpace h = hc::gain(Eigen::Matrix2d::Identity() * 4e-3, s.ts_s);
    for (double k : {1e4, 1e5, 3e5}) {
        s.stiffness = Eigen::Matrix2d::Identity() * k;
        const StateSpace ca = hc::lft(sd::analysis_plant(s), h, 2, 2);
        const StateSpace cc = sd::closed_loop_contact(s, s.stiffness, h);
        ASSERT_LT(hc::spectral_radius(cc.A), 1.0) << "k " << k;
        const Eigen::MatrixXd ga = hc::dc_gain(ca), gc = hc::dc_gain(cc);
        EXPECT_LT((ga - gc).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + ga.cwiseAbs().maxCoeff())) << "k " << k;
        // eq 9 with a constant H: S_ff(1) = (I + E Kp^-1 H)^-1 per axis
        EXPECT_NEAR(gc(sd::out_fe(2) + 1, sd::in_fdo(2) + 1), 1.0 / (1.0 + k * 4e-3 / 400.0), 1e-6) << "k " << k;
    }
}

TEST(ContactPlant, ForceLowpassPassesDcBlocksNyquist) {
    const StateSpace f = sd::force_lowpass(sd::paper_loop(), 120.0, 1e-3);
    const Eigen::MatrixXcd dc = hc::transfer_at(f, {1.0, 0.0}), ny = hc::transfer_at(f, {-1.0, 0.0});
    EXPECT_NEAR(std::abs(dc(0, 0)), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(dc(1, 1)), 1.0, 1e-9);
    EXPECT_NEAR(std::abs(ny(0, 0)), 1.0, 1e-12);
    EXPECT_LT(std::abs(ny(1, 1)), 1e-9);
    EXPECT_LT(std::abs(dc(0, 1)) + std::abs(dc(1, 0)), 1e-12);
    // prewarped Butterworth: |LP| = 1/sqrt(2) at the corner
    const double th = 2 * M_PI * 120.0 * 1e-3;
    EXPECT_NEAR(std::abs(hc::transfer_at(f, std::polar(1.0, th))(1, 1)), 1.0 / std::sqrt(2.0), 1e-9);
}

TEST(ContactPlant, MatchesAFineStepSimulationOfTheHybridLoop) {
    // The hybrid system integrated by RK4 with 2000 substeps per control step, written out from
    // the physics (not from the plant's matrices): Lambda xdd = Lambda a_held + f_held - f(t),
    // f(t) = E (x(t) - x_o), x_e = x_d - x, a_k = Kp x_e + Kv xd_e - y_k, f_s,k = E (r - x_e,k),
    // both a and f_s acting one step late (delay_steps = 1). Inputs: random r, fdo, y.
    sd::LoopSpec s = sd::paper_loop();
    const Eigen::Matrix2d E = Eigen::Vector2d(3e4, 1e6).asDiagonal(), Li = s.lambda.inverse();
    const StateSpace p = sd::contact_plant(s, E);
    const int steps = 60, sub = 2000;
    std::srand(7);
    Eigen::MatrixXd u = Eigen::MatrixXd::Random(6, steps);
    u.topRows(2) *= 1e-4;  // r (m)
    u.middleRows(2, 2) *= 5.0;  // fdo (N)
    u.bottomRows(2) *= 2.0;  // y (m/s^2)
    const Eigen::MatrixXd yp = hc::simulate(p, u);
    Eigen::Vector2d xe = Eigen::Vector2d::Zero(), ve = Eigen::Vector2d::Zero();
    Eigen::Vector2d a_held = Eigen::Vector2d::Zero(), f_held = Eigen::Vector2d::Zero();
    const double T = s.ts_s, h = T / sub;
    const Eigen::Vector2d kp(s.kp[0], s.kp[1]), kv(s.kv[0], s.kv[1]);
    double worst = 0.0, scale = 0.0;
    for (int k = 0; k < steps; ++k) {
        const Eigen::Vector2d r = u.col(k).segment(0, 2), fdo = u.col(k).segment(2, 2), y = u.col(k).segment(4, 2);
        const Eigen::Vector2d fs = E * (r - xe);
        const Eigen::Vector2d e = fs - fdo;  // compensator input, the plant's kOutE rows
        worst = std::max(worst, (e - yp.col(k).segment(sd::out_e(2), 2)).cwiseAbs().maxCoeff());
        scale = std::max(scale, e.cwiseAbs().maxCoeff());
        const Eigen::Vector2d a_now = kp.cwiseProduct(xe) + kv.cwiseProduct(ve) - y;
        auto deriv = [&](const Eigen::Vector2d& x, const Eigen::Vector2d& v, Eigen::Vector2d& dx, Eigen::Vector2d& dv) {
            dx = v;
            dv = -a_held - Li * f_held + Li * (E * (r - x));  // xdd_e = -xdd
        };
        for (int i = 0; i < sub; ++i) {
            Eigen::Vector2d k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v;
            deriv(xe, ve, k1x, k1v);
            deriv(xe + 0.5 * h * k1x, ve + 0.5 * h * k1v, k2x, k2v);
            deriv(xe + 0.5 * h * k2x, ve + 0.5 * h * k2v, k3x, k3v);
            deriv(xe + h * k3x, ve + h * k3v, k4x, k4v);
            xe += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
            ve += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        }
        a_held = a_now;  // computed at k, acting over step k + 1
        f_held = fs;
    }
    EXPECT_LT(worst, 1e-6 * scale) << "max |e_plant - e_simulated| " << worst << " N of " << scale << " N";
}

TEST(ContactPlant, BadInputThrows) {
    sd::LoopSpec s = sd::paper_loop();
    Eigen::Matrix2d e = Eigen::Matrix2d::Identity();
    e(0, 1) = 1.0;
    EXPECT_THROW(sd::contact_plant(s, e), std::runtime_error);
    EXPECT_THROW(sd::force_lowpass(s, 600.0, 1e-3), std::runtime_error);
    EXPECT_THROW(sd::log_grid(0.0, 1.0, 3), std::runtime_error);
}
}  // namespace
