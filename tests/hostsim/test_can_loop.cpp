// The whole plant side over frames: hostsim's CanPort and plant loop against a TEST DOUBLE
// controller (impedance_double.hpp) that speaks the same CAN frames through can/'s link, both
// ends on an AF_UNIX SOCK_SEQPACKET pair (can/linux's fake CAN socket; no vcan needed). Checks
// the frames' round trip (every step answered, nothing lost, no CRC error), that the operator
// commands reach the controller, the closed-form DC force, and that two runs give the same
// frames byte for byte.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>

#include "can_port.hpp"
#include "figures.hpp"
#include "double_node.hpp"

using namespace hc::sim;

namespace {

struct FrameRun {
    std::vector<StepRecord> rec;
    LoopResult res;
    hc::io::PortStats st;
    uint64_t lost = 0, crc = 0;
    long commands = 0, bad = 0;
    std::vector<hc_can_frame> to_ctl;
};

FrameRun run_over_frames(const Scenario &sc) {
    int sv[2];
    EXPECT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
    hc_can_link plant{};
    EXPECT_EQ(hc_can_link_adopt_fd(&plant, sv[0], "fake0"), 0);
    hc::test::DoubleNode node;
    EXPECT_EQ(hc_can_link_adopt_fd(&node.link, sv[1], "fake1"), 0);
    std::thread th([&] { node.run(); });
    // RFC 4493's example key: the test double does not check MACs (fw-linux's glue does).
    const std::array<uint8_t, 16> key = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                         0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
    hc::io::CanPort port(&plant, key);
    FrameRun r;
    LoopOptions opt;
    opt.lockstep_timeout_s = 2.0;
    r.res = run_plant(sc, port, opt, [&](const StepRecord &s) { r.rec.push_back(s); });
    node.stop = true;
    th.join();
    r.st = port.stats();
    for (size_t i = 0; i < HC_CAN_N_MESSAGES; ++i) {
        r.lost += port.e2e().msg[i].lost;
        r.crc += port.e2e().msg[i].crc_errors;
    }
    r.commands = node.commands;
    r.bad = node.bad;
    r.to_ctl = node.seen;
    hc_can_link_close(&plant);
    hc_can_link_close(&node.link);
    return r;
}

}  // namespace

TEST(CanLoop, DoubleOverFramesRegulatesToTheClosedForm) {
    const Scenario sc = load_scenario("hostsim/scenarios/paper_contact.toml");
    const FrameRun r = run_over_frames(sc);
    const long n = std::lround(sc.duration_s / sc.control_step_s);
    EXPECT_EQ(r.res.deadline_misses, 0);
    EXPECT_EQ(r.st.torque_ok, static_cast<uint64_t>(n));
    EXPECT_EQ(r.st.frames_sent, static_cast<uint64_t>(2 * n + 4 * sc.setpoints.size()));
    EXPECT_EQ(r.lost, 0u);
    EXPECT_EQ(r.crc, 0u);
    EXPECT_EQ(r.bad, 0);
    EXPECT_EQ(r.commands, static_cast<long>(sc.setpoints.size()));
    const Figures f = compute_figures(sc, r.rec);
    hc::test::ImpedanceDouble d;
    const double E = sc.surface.stiffness_n_per_m, sff = 1.0 / (1.0 + E * d.h / d.kp);
    // The controller sees the tip through angles rounded to 1e-5 rad on the wire, so the surface
    // sits at x_o + offset in its coordinates (a few um: ~E S_ff offset of force).
    EXPECT_LT(std::fabs(f.seen_offset_z_m), 2e-5);
    const double xo_seen = sc.surface.z_m + sc.tool_radius_m + f.seen_offset_z_m;
    const double want = sff * (-10.0 - E * (-0.0002 - xo_seen));
    // The wire's angle resolution (1e-5 rad) makes the frictionless x axis hunt by +-20 um and
    // the force wander by about +-0.05 N (measured with the same double in process and the
    // angles rounded to 1e-5 rad: ss error 0.943 to 1.028 N against 1.000 N): 2% + 0.06 N.
    EXPECT_NEAR(f.force_ss_error_n, want, 0.02 * std::fabs(want) + 0.06)
        << "closed form " << want << " N (surface offset seen " << f.seen_offset_z_m << " m)";
    EXPECT_EQ(f.bounces_after_first_contact, 0);
}

TEST(CanLoop, TwoRunsSendTheSameFramesByteForByte) {
    Scenario sc = load_scenario("hostsim/scenarios/paper_contact.toml");
    sc.duration_s = 0.8;  // through first contact
    const FrameRun a = run_over_frames(sc);
    const FrameRun b = run_over_frames(sc);
    ASSERT_EQ(a.to_ctl.size(), b.to_ctl.size());
    size_t diff = 0;
    for (size_t i = 0; i < a.to_ctl.size(); ++i)
        if (a.to_ctl[i].id != b.to_ctl[i].id || a.to_ctl[i].len != b.to_ctl[i].len ||
            std::memcmp(a.to_ctl[i].data, b.to_ctl[i].data, 8) != 0)
            ++diff;
    EXPECT_EQ(diff, 0u) << "frames differ between two identical runs";
}
