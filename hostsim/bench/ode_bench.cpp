// ode_bench.cpp: hostsim-ode-bench [SUBSTEPS] -- physics steps per wall second of hostsim's ODE
// world alone (hostsim/sim/arm_world.hpp), no CAN, no controller process, no telemetry.
//
// The world of hostsim/scenarios/paper_contact.toml: the paper's arm, tool sphere r = 1 cm,
// surface at z = -0.01 m with k = 1e5 N/m (eq 24), ODE step h = 1e-4 s. The tip starts at rest
// at (2, 0.02) m and a joint-space PD with gravity feed-forward pulls it towards (2, -0.005) m,
// 5 mm into the surface, so most substeps are in contact (the expensive case: ODE's collision
// and contact joint every substep). The PD is a few multiply-adds per substep.
//
// Prints "ode_steps_per_s VALUE steps/s", the simulated seconds per wall second of the world
// alone, and the contact fraction; exit 1 if the run never touched the surface.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "arm_world.hpp"

extern "C" {
#include "hc_cli.h"
}

static const char usage_text[] = "usage: hostsim-ode-bench [SUBSTEPS] (1000..100000000, default 200000)\n";

int main(int argc, char **argv) {
    if (hc_cli_info(argc, argv, "hostsim-ode-bench", usage_text)) return 0;
    try {
        long substeps = 200000;
        if (argc > 1) {
            char *end = nullptr;
            substeps = std::strtol(argv[1], &end, 10);
            if (end == argv[1] || *end || substeps < 1000 || substeps > 100000000)
                return hc_cli_usage_error("hostsim-ode-bench", usage_text, "SUBSTEPS must be a whole number in 1000..100000000");
        }
        if (argc > 2) return hc_cli_usage_error("hostsim-ode-bench", usage_text, "one argument at most");
        const double h = 1e-4;
        hc::sim::ArmParams arm;
        hc::sim::SurfaceParams surface;
        surface.z_m = -0.01;
        surface.stiffness_n_per_m = 1e5;
        const double radius = 0.01;
        const hc::sim::Vec2 q0 = hc::sim::inverse_kinematics(arm, {2.0, 0.02});
        const hc::sim::Vec2 qt = hc::sim::inverse_kinematics(arm, {2.0, -0.005});
        hc::sim::ArmWorld world(arm, surface, radius, q0, h);
        const double kp = 400.0, kd = 40.0, g = arm.gravity_m_s2;
        long in_contact = 0;
        const auto t0 = std::chrono::steady_clock::now();
        for (long i = 0; i < substeps; ++i) {
            const hc::sim::ArmState &s = world.state();
            const double c1 = std::cos(s.q_rad[0]), c12 = std::cos(s.q_rad[0] + s.q_rad[1]);
            const double g2 = arm.m_kg[1] * arm.lc_m[1] * g * c12;
            const double g1 = (arm.m_kg[0] * arm.lc_m[0] + arm.m_kg[1] * arm.l_m[0]) * g * c1 + g2;
            const hc::sim::Vec2 tau = {g1 + kp * (qt[0] - s.q_rad[0]) - kd * s.qd_rad_s[0],
                                       g2 + kp * (qt[1] - s.q_rad[1]) - kd * s.qd_rad_s[1]};
            world.step(tau);
            in_contact += world.state().in_contact ? 1 : 0;
        }
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("# hostsim-ode-bench: %ld substeps of h = %g s, %.1f%% in contact, %.3f s wall, "
                    "final f_z = %.3f N\n",
                    substeps, h, 100.0 * static_cast<double>(in_contact) / static_cast<double>(substeps),
                    wall, world.state().f_n[1]);
        std::printf("ode_steps_per_s %.0f steps/s\n", static_cast<double>(substeps) / wall);
        std::printf("ode_sim_speed %.2f sim_s/wall_s\n", static_cast<double>(substeps) * h / wall);
        if (in_contact == 0) {
            std::fprintf(stderr, "%s:%d: the tool never touched the surface\n", __FILE__, __LINE__);
            return 1;
        }
        return 0;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hostsim-ode-bench: %s\n", e.what());
        return 1;
    }
}
