// The firmware's arm model (firmware/core/hc_arm.c, float32) and the host simulation's arm
// parameters (hostsim/sim/arm_world.hpp) against the shipped robot description
// (codegen/robots/lee_yae_2link.urdf, KDL through codegen/robot): J, M and the gravity torques
// agree at every configuration of a grid. Until both read the description, this is what keeps
// their copies of the arm equal to it.
#include <gtest/gtest.h>

#include <cmath>

#include "codegen/robot/robot.hpp"
#include "hostsim/sim/arm_world.hpp"
extern "C" {
#include "hc_arm.h"
}

using namespace hc;

namespace {
const robot::Robot& arm() {
    static const robot::Robot r = robot::load_robot("codegen/robots/lee_yae_2link.urdf", "tool");
    return r;
}
}  // namespace

TEST(RobotCopies, FirmwareArmModelIsTheDescription) {
    hc_arm_params p;
    hc_arm_params_default(&p);
    for (double q1 = -2.9; q1 <= 2.9; q1 += 0.7)
        for (double q2 = -2.8; q2 <= 2.8; q2 += 0.8) {
            SCOPED_TRACE("q = " + std::to_string(q1) + ", " + std::to_string(q2));
            const robot::Pose k = robot::at_pose(arm(), {q1, q2}, {"x", "z"}, 1e9);
            const float q[2] = {static_cast<float>(q1), static_cast<float>(q2)}, qd[2] = {0.0f, 0.0f};
            hc_arm_eval e;
            hc_arm_evaluate(&p, q, qd, &e);
            for (int i = 0; i < 2; ++i) {
                for (int j = 0; j < 2; ++j) {
                    EXPECT_NEAR(e.j[i][j], k.jacobian(i, j), 2e-6 * 4.0) << i << j;  // float32 of |J| <= 4 m
                    EXPECT_NEAR(e.m[i][j], k.mass(i, j), 2e-6 * 6.0) << i << j;
                }
                EXPECT_NEAR(e.g_nm[i], k.gravity_n_m(i), 2e-6 * 60.0) << i;  // |g| <= 3 g m l
            }
        }
}

TEST(RobotCopies, HostSimulationArmIsTheDescription) {
    const sim::ArmParams a;
    for (double q1 : {-1.0, 0.3, 1.0471975511965976})
        for (double q2 : {-2.0943951023931953, -0.5, 1.2}) {
            const robot::Pose k = robot::at_pose(arm(), {q1, q2}, {"x", "z"}, 1e9);
            const double s1 = std::sin(q1), c1 = std::cos(q1), s12 = std::sin(q1 + q2), c12 = std::cos(q1 + q2), c2 = std::cos(q2);
            Mat J(2, 2), M(2, 2);
            J << -a.l_m[0] * s1 - a.l_m[1] * s12, -a.l_m[1] * s12, a.l_m[0] * c1 + a.l_m[1] * c12, a.l_m[1] * c12;
            const double m12 = a.m_kg[1] * (a.lc_m[1] * a.lc_m[1] + a.l_m[0] * a.lc_m[1] * c2) + a.i_kgm2[1];
            M << a.m_kg[0] * a.lc_m[0] * a.lc_m[0] + a.i_kgm2[0] +
                     a.m_kg[1] * (a.l_m[0] * a.l_m[0] + a.lc_m[1] * a.lc_m[1] + 2 * a.l_m[0] * a.lc_m[1] * c2) + a.i_kgm2[1],
                m12, m12, a.m_kg[1] * a.lc_m[1] * a.lc_m[1] + a.i_kgm2[1];
            EXPECT_LT((J - k.jacobian).norm(), 1e-12);
            EXPECT_LT((M - k.mass).norm(), 1e-12);
            EXPECT_EQ(a.gravity_m_s2, 9.81);
        }
}
