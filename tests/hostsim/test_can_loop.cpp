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
#include "impedance_double.hpp"

using namespace hc::sim;

namespace {

// The double's side: unpack commands and sensor steps, answer each complete step with a torque
// frame echoing its seq. Records every frame it receives and sends.
struct DoubleNode {
    hc_can_link link{};
    hc::test::ImpedanceDouble ctl;
    std::atomic<bool> stop{false};
    std::vector<hc_can_frame> seen;
    long commands = 0, bad = 0;
    void run() {
        hc_can_frame s1{};
        bool have1 = false;
        uint8_t tseq = 0;
        hc::sim::SetpointCmd cmd;
        int parts = 0;
        while (!stop) {
            hc_can_frame f;
            int64_t t;
            if (hc_can_link_recv(&link, &f, &t, 20) != 1) continue;
            seen.push_back(f);
            uint32_t id;
            if (f.id == HC_CAN_ID_CMD_X_D || f.id == HC_CAN_ID_CMD_Z_D) {
                hc_msg_cmd_pos m;
                if (hc_can_unpack_cmd_pos(&f, &id, &m) != 0) { ++bad; continue; }
                (id == HC_CAN_ID_CMD_X_D ? cmd.x_m : cmd.z_m) = m.pos_m;
                cmd.ramp_s = m.ramp_s;
                ++parts;
            } else if (f.id == HC_CAN_ID_CMD_FX_D || f.id == HC_CAN_ID_CMD_FZ_D) {
                hc_msg_cmd_force m;
                if (hc_can_unpack_cmd_force(&f, &id, &m) != 0) { ++bad; continue; }
                (id == HC_CAN_ID_CMD_FX_D ? cmd.fx_n : cmd.fz_n) = m.f_n;
                ++parts;
            } else if (f.id == HC_CAN_ID_SENSOR_1) {
                s1 = f;
                have1 = true;
            } else if (f.id == HC_CAN_ID_SENSOR_2 && have1) {
                hc_msg_sensor_a a;
                hc_msg_sensor_b b;
                have1 = false;
                if (hc_can_unpack_sensor(&s1, &f, &a, &b) != 0) { ++bad; continue; }
                SensorSample s;
                for (int i = 0; i < 2; ++i) {
                    s.q_rad[i] = a.q_rad[i];
                    s.f_n[i] = a.f_n[i];
                    s.qd_rad_s[i] = b.qd_rad_s[i];
                }
                if (parts == 4) {
                    const Vec2 x{2 * std::cos(s.q_rad[0]) + 2 * std::cos(s.q_rad[0] + s.q_rad[1]),
                                 2 * std::sin(s.q_rad[0]) + 2 * std::sin(s.q_rad[0] + s.q_rad[1])};
                    ctl.command(cmd, x);
                    ++commands;
                    parts = 0;
                }
                const Vec2 tau = ctl.step(s);
                hc_msg_torque m{};
                m.seq = tseq;
                tseq = static_cast<uint8_t>((tseq + 1) & 15);
                m.echo_seq = a.seq;
                m.mode = HC_MODE_RUNNING;
                m.tau_nm[0] = static_cast<float>(tau[0]);
                m.tau_nm[1] = static_cast<float>(tau[1]);
                hc_can_frame out;
                if (hc_can_pack_torque(&m, &out) > 0) hc_can_link_send(&link, &out);
            }
        }
    }
};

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
    DoubleNode node;
    EXPECT_EQ(hc_can_link_adopt_fd(&node.link, sv[1], "fake1"), 0);
    std::thread th([&] { node.run(); });
    hc::io::CanPort port(&plant);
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
    const double want = sff * (-10.0 - E * (-0.0002 - (sc.surface.z_m + sc.tool_radius_m)));
    // float32 signals on the wire (1e-5 rad, 0.01 N): within 2% + 0.02 N of the closed form.
    EXPECT_NEAR(f.force_ss_error_n, want, 0.02 * std::fabs(want) + 0.02);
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
