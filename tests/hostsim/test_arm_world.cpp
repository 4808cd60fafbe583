// Tests of the ODE plant against independent truth: the soft-contact mapping, static deflection
// F/k, the restitution of a linear spring-damper, the arm's kinematics and its rigid-body
// dynamics (gravity torques and M(q) written out by hand below), and the force sign convention.
#include <gtest/gtest.h>

#include <cmath>

#include "arm_world.hpp"

using hc::sim::ArmParams;
using hc::sim::ArmWorld;
using hc::sim::BallWorld;
using hc::sim::SurfaceParams;
using hc::sim::Vec2;

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kG = 9.81;

// Gravity torques of the paper's arm, by hand: g1 = (m1 lc1 + m2 l1) g c1 + m2 lc2 g c12,
// g2 = m2 lc2 g c12.
Vec2 gravity_torque(const Vec2 &q) {
    const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
    return {(1.0 * 1.0 + 1.0 * 2.0) * kG * c1 + 1.0 * 1.0 * kG * c12, 1.0 * 1.0 * kG * c12};
}
}  // namespace

TEST(SoftContact, MapsSpringAndDamperExactly) {
    const auto s = hc::sim::soft_contact(1e5, 30.0, 1e-4);
    // h k = 10, h k + c = 40
    EXPECT_DOUBLE_EQ(s.erp, 10.0 / 40.0);
    EXPECT_DOUBLE_EQ(s.cfm, 1.0 / 40.0);
    const auto r = hc::sim::soft_contact(1e6, 0.0, 1e-5);
    EXPECT_DOUBLE_EQ(r.erp, 1.0);
    EXPECT_DOUBLE_EQ(r.cfm, 0.1);
}

TEST(SoftContact, RejectsNonPhysicalParameters) {
    EXPECT_THROW(hc::sim::soft_contact(0.0, 1.0, 1e-4), std::invalid_argument);
    EXPECT_THROW(hc::sim::soft_contact(1e5, -1.0, 1e-4), std::invalid_argument);
    EXPECT_THROW(hc::sim::soft_contact(1e5, 1.0, 0.0), std::invalid_argument);
    EXPECT_THROW(hc::sim::soft_contact(NAN, 1.0, 1e-4), std::invalid_argument);
}

// A resting body deflects the surface by F/k (F = m g), for three stiffnesses and a damper.
TEST(StaticDeflection, RestingBallDeflectsByWeightOverStiffness) {
    for (double k : {1e4, 1e5, 1e6}) {
        SurfaceParams s;
        s.z_m = 0.0;
        s.stiffness_n_per_m = k;
        s.damping_n_s_per_m = 2.0 * 0.7 * std::sqrt(k * 2.0);  // zeta 0.7 for m = 2 kg
        const double m = 2.0, r = 0.05;
        BallWorld b(m, r, s, r, 0.0, kG, 1e-4);
        for (int i = 0; i < 20000; ++i) b.step();  // 2 s
        const double want = m * kG / k;
        const double got = r - b.z_m();
        EXPECT_NEAR(got, want, 1e-3 * want) << "k = " << k;
        EXPECT_NEAR(b.contact_force_z_n(), m * kG, 1e-3 * m * kG) << "k = " << k;
    }
}

// A linear spring-damper contact (no gravity) returns a body with restitution
// e = exp(-zeta pi / sqrt(1 - zeta^2)), zeta = c / (2 sqrt(k m)); ODE's implicit step matches it
// at a fine physics step.
TEST(Restitution, MatchesLinearSpringDamperAtFineStep) {
    SurfaceParams s;
    s.stiffness_n_per_m = 1e5;
    const double m = 1.0, zeta = 0.08;
    s.damping_n_s_per_m = 2.0 * zeta * std::sqrt(s.stiffness_n_per_m * m);
    const double want = std::exp(-zeta * M_PI / std::sqrt(1.0 - zeta * zeta));
    BallWorld b(m, 0.01, s, 0.0105, -0.1, 0.0, 1e-5);
    bool touched = false;
    int steps = 0;
    while (steps++ < 200000 && !(touched && !b.in_contact() && b.z_m() > 0.0101)) {
        b.step();
        touched = touched || b.in_contact();
    }
    ASSERT_TRUE(touched);
    const double got = b.vz_m_s() / 0.1;
    EXPECT_NEAR(got, want, 0.02) << "restitution expected " << want << " got " << got;
}

TEST(Kinematics, PaperConfigurationAndInverse) {
    ArmParams p;
    const Vec2 t = hc::sim::forward_kinematics(p, {60 * kDeg, -120 * kDeg});
    EXPECT_NEAR(t[0], 2.0, 1e-12);
    EXPECT_NEAR(t[1], 0.0, 1e-12);
    const Vec2 q = hc::sim::inverse_kinematics(p, {2.1, 0.05});
    const Vec2 back = hc::sim::forward_kinematics(p, q);
    EXPECT_NEAR(back[0], 2.1, 1e-12);
    EXPECT_NEAR(back[1], 0.05, 1e-12);
    EXPECT_LT(q[1], 0.0);
    const Vec2 paper = hc::sim::inverse_kinematics(p, {2.0, 0.0});
    EXPECT_NEAR(paper[0], 60 * kDeg, 1e-9);
    EXPECT_NEAR(paper[1], -120 * kDeg, 1e-9);
    EXPECT_THROW(hc::sim::inverse_kinematics(p, {4.5, 0.0}), std::invalid_argument);
}

// Holding torques equal to the hand-written gravity torques keep the arm still: checks the
// angle and torque sign conventions against eq 1 with qdot = 0.
TEST(ArmDynamics, GravityTorquesHoldTheArm) {
    SurfaceParams s;
    s.z_m = -10.0;  // far away
    const Vec2 q0{60 * kDeg, -120 * kDeg};
    ArmWorld w(ArmParams{}, s, 0.01, q0, 1e-4);
    const Vec2 tau = gravity_torque(q0);
    for (int i = 0; i < 2000; ++i) w.step(tau);  // 0.2 s
    EXPECT_NEAR(w.state().q_rad[0], q0[0], 1e-6);
    EXPECT_NEAR(w.state().q_rad[1], q0[1], 1e-6);
    EXPECT_NEAR(w.state().tip_m[0], 2.0, 1e-6);
    EXPECT_NEAR(w.state().tip_m[1], 0.0, 1e-6);
}

// From rest at q = (0, 0) with zero torque: qdd = -M^-1 g, with M by hand:
// M11 = I1 + I2 + m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2) = 1/6 + 1 + 9, M12 = I2 + m2 (lc2^2 +
// l1 lc2) = 1/12 + 3, M22 = I2 + m2 lc2^2 = 1/12 + 1; g = (4 g, g).
TEST(ArmDynamics, FreeFallAccelerationMatchesMassMatrix) {
    SurfaceParams s;
    s.z_m = -10.0;
    ArmWorld w(ArmParams{}, s, 0.01, {0.0, 0.0}, 1e-5);
    const double m11 = 1.0 / 6.0 + 10.0, m12 = 1.0 / 12.0 + 3.0, m22 = 1.0 / 12.0 + 1.0;
    const double g1 = 4.0 * kG, g2 = kG;
    const double det = m11 * m22 - m12 * m12;
    const double qdd1 = -(m22 * g1 - m12 * g2) / det, qdd2 = -(-m12 * g1 + m11 * g2) / det;
    const int n = 100;  // 1 ms
    for (int i = 0; i < n; ++i) w.step({0.0, 0.0});
    const double t = n * 1e-5;
    EXPECT_NEAR(w.state().qd_rad_s[0] / t, qdd1, 1e-3 * std::fabs(qdd1));
    EXPECT_NEAR(w.state().qd_rad_s[1] / t, qdd2, 1e-3 * std::fabs(qdd2));
}

// The arm pressing down with tau = g(q) + J^T f (f = (0, -10) N applied by the tool to the
// surface) settles at f_z = -10 N as sensed, with a deflection of 10 N / k.
TEST(ArmContact, PressingArmSensesForceAndDeflectsByForceOverStiffness) {
    SurfaceParams s;
    s.stiffness_n_per_m = 1e5;
    s.damping_n_s_per_m = 600.0;
    const double r = 0.01;
    s.z_m = -r;  // contact when the tip reaches z = 0, at the paper's (60, -120) deg
    const Vec2 q0{60 * kDeg, -120 * kDeg};
    ArmWorld w(ArmParams{}, s, r, q0, 1e-4);
    EXPECT_NEAR(w.contact_tip_z_m(), 0.0, 1e-15);
    for (int i = 0; i < 5000; ++i) {
        const Vec2 q = w.state().q_rad;
        // J = [-l1 s1 - l2 s12, -l2 s12; l1 c1 + l2 c12, l2 c12]; J^T f with f = (0, fz)
        const double fz = -10.0;
        const Vec2 g = gravity_torque(q);
        const double j21 = 2.0 * std::cos(q[0]) + 2.0 * std::cos(q[0] + q[1]);
        const double j22 = 2.0 * std::cos(q[0] + q[1]);
        w.step({g[0] + j21 * fz, g[1] + j22 * fz});
    }
    EXPECT_TRUE(w.state().in_contact);
    EXPECT_NEAR(w.state().f_n[1], -10.0, 0.01);
    EXPECT_NEAR(w.state().f_n[0], 0.0, 0.01);
    EXPECT_NEAR(w.state().penetration_m, 10.0 / 1e5, 1e-6);
}

TEST(ArmWorldInput, RejectsBadConstruction) {
    SurfaceParams s;
    s.stiffness_n_per_m = -1.0;
    EXPECT_THROW(ArmWorld(ArmParams{}, s, 0.01, {0.0, 0.0}, 1e-4), std::invalid_argument);
    SurfaceParams ok;
    EXPECT_THROW(ArmWorld(ArmParams{}, ok, 0.0, {0.0, 0.0}, 1e-4), std::invalid_argument);
    EXPECT_THROW(ArmWorld(ArmParams{}, ok, 0.01, {NAN, 0.0}, 1e-4), std::invalid_argument);
}
