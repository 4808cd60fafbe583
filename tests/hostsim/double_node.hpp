// double_node.hpp: TEST DOUBLE controller node: the ImpedanceDouble (impedance_double.hpp)
// behind can/'s frames and link. Unpacks operator commands and sensor steps, answers each
// complete sensor step with a torque frame echoing its seq, and reports boot epoch 0 in a
// CMD_FV frame every 100 ms, signed with `key` (hostsim signs no command before it knows the
// epoch, and uses only reports that verify). Used by test_can_loop (fake CAN
// socket) and by build/tests/hostsim/ctl_double (a real vcan0), never by the real HIL, which
// runs build/bin/fw-linux.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <vector>

extern "C" {
#include "hc_can_link.h"
#include "hc_can_msgs.h"
#include "hc_can_secoc.h"
}

#include "impedance_double.hpp"

namespace hc::test {

using hc::sim::SensorSample;

// The double's side: unpack commands and sensor steps, answer each complete step with a torque
// frame echoing its seq. Records every frame it receives and sends.
struct DoubleNode {
    hc_can_link link{};
    // the command key hostsim is given (default: RFC 4493's example key, the tests' key)
    std::array<uint8_t, 16> key = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                   0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
    ImpedanceDouble ctl;
    std::atomic<bool> stop{false};
    std::vector<hc_can_frame> seen;
    bool record = true;
    std::atomic<long> steps{0};
    long commands = 0, bad = 0;
    void run() {
        hc_can_frame s1{};
        bool have1 = false;
        uint8_t tseq = 0;
        hc::sim::SetpointCmd cmd;
        int parts = 0;
        uint8_t fv_seq = 0;
        hc_cmac_key k;
        hc_cmac_init(&k, key.data());
        auto next_report = std::chrono::steady_clock::now();
        while (!stop) {
            if (std::chrono::steady_clock::now() >= next_report) {
                hc_msg_cmd_fv v{fv_seq, HC_CMD_FV_EPOCH, 0, 0, 0, 0};
                fv_seq = static_cast<uint8_t>((fv_seq + 1) & 15);
                hc_can_frame r;
                if (hc_can_pack_cmd_fv(&v, &r) > 0 && hc_can_secoc_sign_report(&k, &r) > 0)
                    hc_can_link_send(&link, &r);
                next_report += std::chrono::milliseconds(100);
            }
            hc_can_frame f;
            int64_t t;
            if (hc_can_link_recv(&link, &f, &t, 20) != 1) continue;
            if (record) seen.push_back(f);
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
                ++steps;
            }
        }
    }
};

}  // namespace hc::test
