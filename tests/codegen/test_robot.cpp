// Tests for codegen/robot: the paper's arm read from codegen/robots/lee_yae_2link.urdf against
// the closed forms of a planar 2-link arm (l = 2 m, m = 1 kg, lc = 1 m, I = 1/12 kg m^2) at
// several configurations: x = l c1 + l c12, z = l s1 + l s12, and
//   M11 = m lc^2 + I + m (l^2 + lc^2 + 2 l lc c2) + I,  M12 = m (lc^2 + l lc c2) + I,  M22 = m lc^2 + I,
// Lambda = (J M^-1 J^T)^-1 symmetric positive definite; a redundant arm and a singular
// configuration are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "codegen/robot/robot.hpp"
#include "spec.hpp"

using namespace hc;

namespace {
const robot::Robot& paper_arm() {
    static const robot::Robot r = robot::load_robot("codegen/robots/lee_yae_2link.urdf", "tool");
    return r;
}
}  // namespace

TEST(Robot, PaperArmDescription) {
    const robot::Robot& r = paper_arm();
    EXPECT_EQ(r.name, "lee_yae_2link");
    EXPECT_EQ(r.base_link, "base");
    ASSERT_EQ(r.joints.size(), 2u);
    EXPECT_EQ(r.joints[0].name, "q1");
    EXPECT_EQ(r.joints[1].type, "revolute");
    EXPECT_EQ(r.joints[1].effort, 150.0);
    EXPECT_EQ(r.sha256.size(), 64u);
}

TEST(Robot, JacobianAndInertiaMatchTheClosedForms) {
    const double l = 2.0, lc = 1.0, m = 1.0, I = 1.0 / 12.0;
    for (double q1 : {-1.0, 0.2, 1.0471975511965976, 2.5})
        for (double q2 : {-2.0943951023931953, -0.7, 0.9, 2.8}) {
            SCOPED_TRACE("q = " + std::to_string(q1) + ", " + std::to_string(q2));
            const robot::Pose p = robot::at_pose(paper_arm(), {q1, q2}, {"x", "z"}, 1e6);
            const double s1 = std::sin(q1), c1 = std::cos(q1), s12 = std::sin(q1 + q2), c12 = std::cos(q1 + q2), c2 = std::cos(q2);
            Mat J(2, 2), M(2, 2);
            J << -l * s1 - l * s12, -l * s12, l * c1 + l * c12, l * c12;
            M << m * lc * lc + I + m * (l * l + lc * lc + 2 * l * lc * c2) + I, m * (lc * lc + l * lc * c2) + I,
                m * (lc * lc + l * lc * c2) + I, m * lc * lc + I;
            EXPECT_LT((p.jacobian - J).norm(), 1e-12) << p.jacobian;
            EXPECT_LT((p.mass - M).norm(), 1e-12) << p.mass;
            const Mat lam = (J * M.inverse() * J.transpose()).inverse();
            EXPECT_LT((p.lambda - lam).norm(), 1e-10 * lam.norm());
            EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat>(p.lambda).eigenvalues().minCoeff(), 0.0);
        }
}

TEST(Robot, Eq29AtTheDesignConfiguration) {
    const robot::Pose p = robot::at_pose(paper_arm(), {M_PI / 3, -2 * M_PI / 3}, {"x", "z"}, 100.0);
    Mat J(2, 2), L(2, 2);
    J << 0.0, std::sqrt(3.0), 2.0, 1.0;
    L << 49.0 / 72.0, -1.0 / std::sqrt(3.0), -1.0 / std::sqrt(3.0), 25.0 / 24.0;  // eq 29: 0.6805, -0.5773, 1.0417
    EXPECT_LT((p.jacobian - J).norm(), 1e-12);
    EXPECT_LT((p.lambda - L).norm(), 1e-12);
    EXPECT_NEAR(p.jacobian_condition, std::sqrt(3.0), 1e-12);  // singular values sqrt 6, sqrt 2
}

TEST(Robot, SingularConfigurationRefused) {
    try {
        robot::at_pose(paper_arm(), {0.3, 0.0}, {"x", "z"}, 100.0);
        FAIL() << "the stretched-out arm (q2 = 0) was accepted";
    } catch (const SpecError& e) {
        EXPECT_EQ(e.kind, "singular_jacobian") << e.what();
    }
}

TEST(Robot, RedundantArmRefused) {
    const robot::Robot r = robot::load_robot("tests/codegen/bad_specs/robots/planar_3r.urdf", "tool");
    ASSERT_EQ(r.joints.size(), 3u);
    try {
        robot::at_pose(r, {1.0, -2.0, 0.5}, {"x", "z"}, 100.0);
        FAIL() << "three joints for two task axes accepted";
    } catch (const SpecError& e) {
        EXPECT_EQ(e.kind, "wrong_dimension") << e.what();
    }
}

TEST(Robot, SpatialArmThreeAxes) {
    // q1 yaws link1 (2 m, horizontal) about z; q2 and q3 pitch link2 and link3 (2 m each) about
    // -y: r = 2 + 2 c2 + 2 c23 from the z axis, z = 2 s2 + 2 s23. J against central differences.
    const robot::Robot r = robot::load_robot("tests/codegen/bad_specs/robots/spatial_3r.urdf", "tool");
    const double q1 = 0.3, q2 = 1.0, q3 = -2.0;
    const robot::Pose p = robot::at_pose(r, {q1, q2, q3}, {"x", "y", "z"}, 1e6);
    auto pos = [](double a, double b, double c) {
        const double rr = 2 + 2 * std::cos(b) + 2 * std::cos(b + c), zz = 2 * std::sin(b) + 2 * std::sin(b + c);
        return Eigen::Vector3d(rr * std::cos(a), rr * std::sin(a), zz);
    };
    const double h = 1e-6;
    const double q[3] = {q1, q2, q3};
    for (int j = 0; j < 3; ++j) {
        double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]};
        qp[j] += h;
        qm[j] -= h;
        const Eigen::Vector3d d = (pos(qp[0], qp[1], qp[2]) - pos(qm[0], qm[1], qm[2])) / (2 * h);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.jacobian(i, j), d(i), 1e-6) << i << j;
    }
}
