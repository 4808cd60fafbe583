// hostsim's CanPort as an operator: every command it sends is signed (can/proto/hc_can_secoc.h)
// and verifies with the receiver's check; the fault injector's command attacks, sent on the
// port's own path, are refused as the firmware must refuse them (forged: -EACCES; replayed,
// stale: -ESTALE) and do not move its freshness values; CMD_FV reports resynchronise it, and
// its epoch report gives the boot epoch every MAC covers (no command before it; a new epoch
// restarts the FVs at 1). Both ends on an AF_UNIX
// SOCK_SEQPACKET pair (can/linux's fake CAN socket). Key: RFC 4493's example key.
#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <sys/socket.h>

#include "can_port.hpp"

namespace {

const std::array<uint8_t, 16> kKey = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                                      0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};

struct Pair {
    hc_can_link port_end{}, ctl_end{};
    hc_cmac_key key;
    hc_can_secoc_rx rx;
    uint8_t report_seq = 0;
    Pair() {
        int sv[2];
        EXPECT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
        EXPECT_EQ(hc_can_link_adopt_fd(&port_end, sv[0], "fake0"), 0);
        EXPECT_EQ(hc_can_link_adopt_fd(&ctl_end, sv[1], "fake1"), 0);
        hc_cmac_init(&key, kKey.data());
        hc_can_secoc_rx_init(&rx, 0);
    }
    ~Pair() {
        hc_can_link_close(&port_end);
        hc_can_link_close(&ctl_end);
    }
    // The next frame the port sent, verified as the firmware does; fv_out gets the FV.
    int verify_next(uint32_t *fv_out = nullptr, uint32_t *id_out = nullptr) {
        hc_can_frame f;
        int64_t t;
        EXPECT_EQ(hc_can_link_recv(&ctl_end, &f, &t, 1000), 1);
        EXPECT_EQ(hc_can_frame_crc(&f), f.data[0]);
        if (id_out) *id_out = f.id;
        return hc_can_secoc_verify(&key, &rx, &f, fv_out);
    }
    // The controller's epoch report, then the port reads it (the first command waits for it).
    void start(hc::io::CanPort &port, uint32_t epoch) {
        hc_can_secoc_rx_init(&rx, epoch);
        report(HC_CMD_FV_EPOCH, epoch);
        EXPECT_TRUE(port.wait_controller(1.0));
    }
    // A CMD_FV report as the controller sends it (signed), or forged (a MAC made without key).
    void report(uint8_t index, uint32_t last_fv, bool forged = false) {
        hc_msg_cmd_fv v{report_seq, index, last_fv, 0, 0, 0};
        report_seq = static_cast<uint8_t>((report_seq + 1) & 15);
        hc_can_frame f;
        ASSERT_EQ(hc_can_pack_cmd_fv(&v, &f), 8);
        ASSERT_EQ(hc_can_secoc_sign_report(&key, &f), 8);
        if (forged) {
            f.data[6] ^= 0x5A;
            f.data[0] = hc_can_frame_crc(&f);
        }
        ASSERT_EQ(hc_can_link_send(&ctl_end, &f), 0);
    }
};

TEST(CanPortSecoc, CommandsAreSignedWithFreshFvsFromOne) {
    Pair p;
    hc::io::CanPort port(&p.port_end, kKey);
    p.start(port, 0);
    uint32_t fv = 0, id = 0;
    port.send_mode(HC_CMD_ARM);
    EXPECT_EQ(p.verify_next(&fv, &id), 0);
    EXPECT_EQ(fv, 1u);
    EXPECT_EQ(id, HC_CAN_ID_CMD_MODE);
    hc::sim::SetpointCmd c;
    c.x_m = 1.0;
    c.z_m = -0.5;
    c.fz_n = -10.0;
    c.ramp_s = 0.5;
    for (int k = 0; k < 2; ++k) {
        port.send_command(c);
        for (uint32_t want : {HC_CAN_ID_CMD_X_D, HC_CAN_ID_CMD_Z_D, HC_CAN_ID_CMD_FX_D, HC_CAN_ID_CMD_FZ_D}) {
            EXPECT_EQ(p.verify_next(&fv, &id), 0);
            EXPECT_EQ(id, want);
            EXPECT_EQ(fv, static_cast<uint32_t>(k + 1));
        }
    }
}

// The command attacks of fault injection come from the injector (hostsim/io/fault_injector),
// built from the genuine frames this port signs (note_command): on the port's real send path
// (begin_step, send_sensors) they reach the bus and the firmware's check refuses them, stale and
// replayed as -ESTALE, forged as -EACCES; the port's own FVs go on unchanged.
TEST(CanPortSecoc, InjectedCommandAttacksAreRefusedAndMoveNothing) {
    Pair p;
    hc::io::CanPort port(&p.port_end, kKey);
    auto at = [](const char *kind, double t_s) {
        hc::sim::FaultSpec s;
        s.kind = kind;
        s.t_s = t_s;
        return s;
    };
    hc::io::FaultInjector inj({at("stale_cmd", 0.002), at("replayed_cmd", 0.003), at("forged_cmd", 0.004)}, 1e-3);
    port.set_injector(&inj, 0, 0.25);
    p.start(port, 3);
    uint32_t fv = 0;
    port.send_mode(HC_CMD_ARM);   // FV 1: the first mode command (stale_cmd re-sends it)
    EXPECT_EQ(p.verify_next(&fv), 0);
    port.send_mode(HC_CMD_RUN);   // FV 2: the latest (replayed_cmd re-sends it)
    EXPECT_EQ(p.verify_next(&fv), 0);
    EXPECT_EQ(fv, 2u);
    hc::sim::SensorSample s;
    s.q_rad = {0.5, 1.0};
    s.f_n = {0.0, -10.0};
    const int want[5] = {1, 1, -ESTALE, -ESTALE, -EACCES};  // 1: no command frame that step
    for (long k = 0; k < 5; ++k) {
        port.begin_step(k);
        port.send_sensors(static_cast<uint8_t>(k & 15), s);
        int got = 1, commands = 0, sensors = 0;
        hc_can_frame f;
        int64_t t;
        while (hc_can_link_recv(&p.ctl_end, &f, &t, 0) == 1) {
            if (f.id == HC_CAN_ID_CMD_MODE) {
                ++commands;
                got = hc_can_secoc_verify(&p.key, &p.rx, &f, nullptr);
            } else {
                ++sensors;
            }
        }
        EXPECT_EQ(sensors, 2) << "step " << k;
        EXPECT_EQ(commands, want[k] == 1 ? 0 : 1) << "step " << k;
        EXPECT_EQ(got, want[k]) << "step " << k;
    }
    port.send_mode(HC_CMD_DISARM);   // the genuine sequence goes on at FV 3
    EXPECT_EQ(p.verify_next(&fv), 0);
    EXPECT_EQ(fv, 3u);
    EXPECT_EQ(p.rx.mac_failures, 1u);
    EXPECT_EQ(p.rx.replays, 2u);
    EXPECT_EQ(inj.total_injected(), 3);
}

// Lets the port read what the controller end sent (wait_torque handles every frame).
void drain(hc::io::CanPort &port) {
    hc::sim::TorqueAnswer ans;
    EXPECT_EQ(port.wait_torque(0, true, 0.1, 0, &ans), hc::sim::TorqueWait::kMissed);
}

TEST(CanPortSecoc, CmdFvReportsResynchronise) {
    Pair p;
    hc::io::CanPort port(&p.port_end, kKey);
    p.start(port, 0);
    uint32_t fv = 0;
    // the controller accepted 40 mode commands from someone else: continue at 41
    p.report(0, 40);
    drain(port);
    EXPECT_EQ(port.stats().fv_resyncs, 1u);
    EXPECT_EQ(port.telemetry().cmd_fv_frames, 2u);   // the epoch report and this one
    p.rx.last_fv[0] = 40;
    port.send_mode(HC_CMD_ARM);
    EXPECT_EQ(p.verify_next(&fv), 0);
    EXPECT_EQ(fv, 41u);
    // a report within the window behind us changes nothing
    p.report(0, 30);
    drain(port);
    EXPECT_EQ(port.stats().fv_resyncs, 1u);
    // the controller restarted (last 0, we are 42): more than 16 ahead, back to 1
    p.report(0, 0);
    drain(port);
    EXPECT_EQ(port.stats().fv_resyncs, 2u);
    hc_can_secoc_rx_init(&p.rx, 0);
    port.send_mode(HC_CMD_DISARM);
    EXPECT_EQ(p.verify_next(&fv), 0);
    EXPECT_EQ(fv, 1u);
}

// The boot epoch: commands are signed for the reported epoch; a report of a new epoch (the
// controller restarted) moves every FV back to 1; a frame signed before it is refused after.
TEST(CanPortSecoc, EpochReportsSetTheEpochAndRestartTheFvs) {
    Pair p;
    hc::io::CanPort port(&p.port_end, kKey);
    p.start(port, 7);
    EXPECT_EQ(port.telemetry().boot_epoch, 7u);
    uint32_t fv = 0;
    hc_can_frame old;
    int64_t t;
    port.send_mode(HC_CMD_ARM);
    port.send_mode(HC_CMD_RUN);
    EXPECT_EQ(hc_can_link_recv(&p.ctl_end, &old, &t, 1000), 1);   // the ARM of epoch 7
    EXPECT_EQ(hc_can_secoc_verify(&p.key, &p.rx, &old, &fv), 0);
    EXPECT_EQ(p.verify_next(&fv), 0);
    EXPECT_EQ(fv, 2u);
    p.report(HC_CMD_FV_EPOCH, 7);   // the same epoch again: nothing changes
    drain(port);
    EXPECT_EQ(port.stats().epoch_changes, 0u);
    p.start(port, 8);               // the restart
    EXPECT_EQ(port.stats().epoch_changes, 1u);
    EXPECT_EQ(hc_can_secoc_verify(&p.key, &p.rx, &old, nullptr), -EACCES);
    port.send_mode(HC_CMD_ARM);
    EXPECT_EQ(p.verify_next(&fv), 0);
    EXPECT_EQ(fv, 1u);
}

// A forged CMD_FV report (right CRC, wrong MAC) is counted and ignored: a forged epoch moves
// neither the epoch nor the FVs, a forged FV report does not resynchronise.
TEST(CanPortSecoc, ForgedReportsAreIgnored) {
    Pair p;
    hc::io::CanPort port(&p.port_end, kKey);
    p.start(port, 4);
    p.report(HC_CMD_FV_EPOCH, 9, true);
    p.report(0, 1000, true);
    drain(port);
    EXPECT_EQ(port.stats().cmd_fv_forged, 2u);
    EXPECT_EQ(port.stats().epoch_changes, 0u);
    EXPECT_EQ(port.stats().fv_resyncs, 0u);
    EXPECT_EQ(port.telemetry().boot_epoch, 4u);
    uint32_t fv = 0;
    port.send_mode(HC_CMD_ARM);
    EXPECT_EQ(p.verify_next(&fv), 0);   // still epoch 4, FV 1
    EXPECT_EQ(fv, 1u);
}

TEST(CanPortSecoc, NoEpochReportNoCommand) {
    Pair p;
    hc::io::CanPort port(&p.port_end, kKey);
    port.set_epoch_wait(0.2);
    p.report(0, 5);   // a command ID's report is not the epoch
    EXPECT_THROW(port.send_mode(HC_CMD_ARM), std::runtime_error);
    hc_can_frame f;
    int64_t t;
    EXPECT_EQ(hc_can_link_recv(&p.ctl_end, &f, &t, 0), 0);   // nothing was sent
}

}  // namespace
