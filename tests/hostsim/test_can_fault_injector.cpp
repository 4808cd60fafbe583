// The fault injector (hostsim/io/fault_injector) on its own: each kind does exactly what its
// entry says to the frames (checked against can/proto's validation and E2E checker, not against
// the injector's own bookkeeping), counts what it did, and is deterministic with a seed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

extern "C" {
#include "hc_can_e2e.h"
#include "hc_can_msgs.h"
#include "hc_can_secoc.h"
#include "hc_can_table.h"
}

#include "fault_injector.hpp"

using hc::io::FaultInjector;
using hc::sim::FaultSpec;

namespace {

constexpr double kTs = 1e-3;

FaultSpec spec(const char *kind, double t_s, long count = 1) {
    FaultSpec s;
    s.kind = kind;
    s.t_s = t_s;
    s.count = count;
    return s;
}

// The genuine sensor pair of step k: q = (1.0 + k 1e-5, -2.0), qd = (0.1, -0.1), f = (0, -10).
void pair_of(long k, hc_can_frame f[2]) {
    hc_msg_sensor_a a{static_cast<uint8_t>(k & 15), {1.0f + 1e-5f * static_cast<float>(k % 1000), -2.0f}, {0.0f, -10.0f}};
    hc_msg_sensor_b b{static_cast<uint8_t>(k & 15), {0.1f, -0.1f}};
    ASSERT_EQ(2, hc_can_pack_sensor(&a, &b, f));
}

bool same(const hc_can_frame &a, const hc_can_frame &b) {
    if (a.id != b.id || a.len != b.len) return false;
    for (int i = 0; i < a.len; ++i)
        if (a.data[i] != b.data[i]) return false;
    return true;
}

// Runs steps [0, n) through the injector; returns the bus, step by step.
std::vector<std::vector<hc_can_frame>> run(FaultInjector &inj, long n) {
    std::vector<std::vector<hc_can_frame>> bus;
    for (long k = 0; k < n; ++k) {
        inj.begin_step(k);
        hc_can_frame p[2];
        pair_of(k, p);
        bus.push_back(inj.sensor_frames(k, p));
    }
    return bus;
}

}  // namespace

TEST(FaultInjector, NoEntriesPassesEveryFrameUnchanged) {
    FaultInjector inj({}, kTs);
    auto bus = run(inj, 40);
    for (long k = 0; k < 40; ++k) {
        hc_can_frame p[2];
        pair_of(k, p);
        ASSERT_EQ(bus[k].size(), 2u);
        EXPECT_TRUE(same(bus[k][0], p[0]) && same(bus[k][1], p[1])) << "step " << k;
    }
    EXPECT_EQ(inj.total_injected(), 0);
}

TEST(FaultInjector, BurstDropsExactlyItsStepsAndCountsFrames) {
    FaultInjector inj({spec("sensor_burst", 0.010, 3)}, kTs);
    auto bus = run(inj, 20);
    for (long k = 0; k < 20; ++k)
        EXPECT_EQ(bus[k].size(), (k >= 10 && k < 13) ? 0u : 2u) << "step " << k;
    EXPECT_EQ(inj.injected(0), 6);
    EXPECT_EQ(inj.first_step(0), 10);
    EXPECT_EQ(inj.onset_step(), 10);
}

// Random loss of each frame with p = 0.1 over 20000 steps: the count is binomial(20000, 0.1)
// (mean 2000, sd 42.4); 5 sd bounds. Same seed -> the same frames lost; another seed -> others.
TEST(FaultInjector, RandomLossIsBinomialAndSeeded) {
    auto lost_steps = [](unsigned long long seed) {
        FaultSpec s = spec("sensor_loss", 0.0);
        s.duration_s = 20.0;
        s.probability = 0.1;
        s.frame = "s1";
        s.seed = seed;
        FaultInjector inj({s}, kTs);
        std::vector<long> lost;
        for (long k = 0; k < 20000; ++k) {
            hc_can_frame p[2];
            pair_of(k, p);
            const auto out = inj.sensor_frames(k, p);
            if (out.size() == 1) {
                EXPECT_EQ(out[0].id, HC_CAN_ID_SENSOR_2);   // only SENSOR_1 is hit
                lost.push_back(k);
            }
        }
        EXPECT_EQ(inj.injected(0), static_cast<long>(lost.size()));
        return lost;
    };
    const auto a = lost_steps(5), b = lost_steps(5), c = lost_steps(6);
    EXPECT_NEAR(static_cast<double>(a.size()), 2000.0, 5 * std::sqrt(20000 * 0.1 * 0.9));
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
}

// A delay of 3 steps: step 5's frames go on the bus after step 8's, byte for byte; the E2E
// checker sees counter 6 after 4 (one lost), then 7, 8, then 5: stale, refused.
TEST(FaultInjector, DelayedFramesArriveLateUnchangedAndAreStale) {
    FaultSpec s = spec("delay", 0.005);
    s.steps = 3;
    FaultInjector inj({s}, kTs);
    auto bus = run(inj, 12);
    EXPECT_TRUE(bus[5].empty());
    ASSERT_EQ(bus[8].size(), 4u);
    hc_can_frame p5[2];
    pair_of(5, p5);
    EXPECT_TRUE(same(bus[8][2], p5[0]) && same(bus[8][3], p5[1]));
    hc_can_e2e_rx rx;
    hc_can_e2e_init(&rx);
    int stale = 0;
    for (const auto &step : bus)
        for (const auto &f : step)
            if (hc_can_e2e_check(&rx, &f) == -ESTALE) ++stale;
    EXPECT_EQ(stale, 2);
    EXPECT_EQ(inj.injected(0), 2);
}

TEST(FaultInjector, ReorderSwapsTwoSteps) {
    FaultInjector inj({spec("reorder", 0.004)}, kTs);
    auto bus = run(inj, 8);
    EXPECT_TRUE(bus[4].empty());
    ASSERT_EQ(bus[5].size(), 4u);
    EXPECT_EQ(bus[5][0].data[1] & 15, 5);
    EXPECT_EQ(bus[5][2].data[1] & 15, 4);
}

// Extra frames: each fails can/proto's checks for its own reason; the genuine pair is intact.
TEST(FaultInjector, BadExtraFramesFailTheirCheckAndTheGenuinePairStays) {
    struct Case { const char *kind; int want; } cases[] = {
        {"crc", -EBADMSG}, {"length", -EMSGSIZE}, {"unknown_id", -ENOMSG}, {"flood", -ENOMSG}};
    for (const auto &c : cases) {
        FaultSpec s = spec(c.kind, 0.003);
        s.per_step = 3;
        FaultInjector inj({s}, kTs);
        auto bus = run(inj, 6);
        const size_t extra = (std::string(c.kind) == "unknown_id" || std::string(c.kind) == "flood") ? 3u : 2u;
        ASSERT_EQ(bus[3].size(), 2u + extra) << c.kind;
        for (size_t i = 0; i < extra; ++i) {
            EXPECT_EQ(hc_can_validate(&bus[3][i], nullptr), c.want) << c.kind;
            if (std::string(c.kind) == "flood") {
                EXPECT_EQ(bus[3][i].id, 0x000u);
            }
        }
        hc_can_frame p[2];
        pair_of(3, p);
        EXPECT_TRUE(same(bus[3][extra], p[0]) && same(bus[3][extra + 1], p[1])) << c.kind;
        EXPECT_EQ(inj.injected(0), static_cast<long>(extra)) << c.kind;
    }
}

TEST(FaultInjector, StaleCounterReplaysAValidOldFrame) {
    FaultSpec s = spec("stale_counter", 0.010);
    s.steps = 3;
    FaultInjector inj({s}, kTs);
    auto bus = run(inj, 12);
    ASSERT_EQ(bus[10].size(), 4u);
    hc_can_frame p7[2];
    pair_of(7, p7);
    EXPECT_TRUE(same(bus[10][2], p7[0]) && same(bus[10][3], p7[1]));
    EXPECT_EQ(hc_can_validate(&bus[10][2], nullptr), 0);
}

TEST(FaultInjector, JumpCounterKeepsAValidCrc) {
    FaultSpec s = spec("jump_counter", 0.004);
    s.steps = 5;
    FaultInjector inj({s}, kTs);
    auto bus = run(inj, 6);
    ASSERT_EQ(bus[4].size(), 2u);
    for (const auto &f : bus[4]) {
        EXPECT_EQ(f.data[1] & 15, 9);
        EXPECT_EQ(hc_can_validate(&f, nullptr), 0);
    }
}

// NaN and +inf have no fixed-point code: the raw value lands outside the declared range, the
// CRC is right, so the checks refuse it for its range (-ERANGE), and unpack never yields it.
TEST(FaultInjector, NanAndInfAreOutOfRangeRawValues) {
    for (const char *k : {"nan", "inf"}) {
        FaultSpec s = spec(k, 0.002);
        s.frame = "s2";
        FaultInjector inj({s}, kTs);
        auto bus = run(inj, 3);
        ASSERT_EQ(bus[2].size(), 2u);
        EXPECT_EQ(hc_can_validate(&bus[2][0], nullptr), 0) << k;
        EXPECT_EQ(hc_can_validate(&bus[2][1], nullptr), -ERANGE) << k;
        hc_msg_sensor_a a;
        hc_msg_sensor_b b;
        EXPECT_EQ(hc_can_unpack_sensor(&bus[2][0], &bus[2][1], &a, &b), -ERANGE) << k;
    }
}

TEST(FaultInjector, ValueFaults) {
    FaultSpec r = spec("range", 0.001);
    r.value = 3.5;
    FaultSpec p = spec("spike", 0.002, 2);
    p.value = -50.0;
    FaultSpec z = spec("frozen", 0.005, 3);
    FaultInjector inj({r, p, z}, kTs);
    for (long k = 0; k < 10; ++k) {
        hc::sim::SensorSample s;
        s.q_rad = {1.0, -2.0};
        s.f_n = {0.0, -10.0 - static_cast<double>(k)};
        inj.apply_values(k, &s);
        EXPECT_DOUBLE_EQ(s.q_rad[1], k == 1 ? 3.5 : -2.0) << k;
        const double want = (k == 2 || k == 3) ? -10.0 - k - 50.0 : (k >= 5 && k < 8) ? -15.0 : -10.0 - k;
        EXPECT_DOUBLE_EQ(s.f_n[1], want) << k;
    }
}

TEST(FaultInjector, TorqueLossOnlyInItsWindow) {
    FaultInjector inj({spec("torque_loss", 0.004, 2)}, kTs);
    for (long k = 0; k < 10; ++k) EXPECT_EQ(inj.drop_torque(k), k == 4 || k == 5) << k;
    EXPECT_EQ(inj.injected(0), 2);
}

TEST(FaultInjector, ActionsAtTheirSteps) {
    FaultInjector inj({spec("kill_controller", 0.003), spec("kill_plant", 0.005), spec("recover", 0.007)}, kTs);
    for (long k = 0; k < 12; ++k) {
        const auto a = inj.begin_step(k);
        EXPECT_EQ(a.kill_controller, k == 3) << k;
        EXPECT_EQ(a.kill_plant, k == 5) << k;
        std::vector<uint8_t> want;
        if (k == 7) want = {HC_CMD_CLEAR_FAULT};
        if (k == 8) want = {HC_CMD_ARM};
        if (k == 9) want = {HC_CMD_RUN};
        EXPECT_EQ(a.mode_cmds, want) << k;
    }
}

// Reorder swaps pairs of steps: with probability 1 every other step is held, so every held pair
// arrives after a newer one (out of order), never carried along in order by the next hold.
TEST(FaultInjector, ReorderAtEveryStepSwapsPairs) {
    FaultInjector inj({spec("reorder", 0.002, 8)}, kTs);
    auto bus = run(inj, 12);
    for (long k = 2; k < 10; ++k) EXPECT_EQ(bus[k].size(), (k % 2 == 0) ? 0u : 4u) << "step " << k;
    hc_can_e2e_rx rx;
    hc_can_e2e_init(&rx);
    int stale = 0;
    for (const auto &step : bus)
        for (const auto &f : step)
            if (hc_can_e2e_check(&rx, &f) == -ESTALE) ++stale;
    EXPECT_EQ(stale, inj.injected(0));
    EXPECT_EQ(inj.injected(0), 8);
}

// Command faults, from genuine signed frames noted as hostsim sends them: stale_cmd re-sends
// the first of each ID byte for byte, replayed_cmd the latest, forged_cmd the first with the
// next counter and a changed MAC, its CRC right (so only the MAC check can refuse it).
TEST(FaultInjector, CommandFaultsFromGenuineFrames) {
    auto cmd = [](uint8_t seq, uint8_t mac0) {
        hc_can_frame f{};
        f.id = HC_CAN_ID_CMD_Z_D;
        f.len = 8;
        f.data[1] = seq;
        f.data[5] = mac0;
        hc::io::fix_crc(&f);
        return f;
    };
    const hc_can_frame first = cmd(1, 0x11), last = cmd(2, 0x22);
    for (const char *k : {"stale_cmd", "replayed_cmd", "forged_cmd"}) {
        FaultInjector inj({spec(k, 0.003)}, kTs);
        inj.note_command(first);
        inj.note_command(last);
        auto bus = run(inj, 5);
        ASSERT_EQ(bus[3].size(), 3u) << k;
        const hc_can_frame &f = bus[3][0];
        EXPECT_EQ(hc_can_frame_crc(&f), f.data[0]) << k;
        if (std::string(k) == "stale_cmd") {
            EXPECT_TRUE(same(f, first));
        }
        if (std::string(k) == "replayed_cmd") {
            EXPECT_TRUE(same(f, last));
        }
        if (std::string(k) == "forged_cmd") {
            EXPECT_EQ(f.data[1] & 15, 3);   // the next counter after the latest genuine one
            EXPECT_NE(f.data[5], first.data[5]);
        }
        EXPECT_EQ(inj.injected(0), 1) << k;
    }
}

// restart_replay: the kill at its step, no answer expected until the restart is seen, then
// every genuine command recorded before the restart, in order, one per step, byte for byte;
// commands after the restart are not replayed.
TEST(FaultInjector, RestartReplaysEveryEarlierCommandOncePerStep) {
    auto cmd = [](uint32_t id, uint8_t seq) {
        hc_can_frame f{};
        f.id = id;
        f.len = 8;
        f.data[1] = seq;
        f.data[5] = static_cast<uint8_t>(0x40 + seq);
        hc::io::fix_crc(&f);
        return f;
    };
    const hc_can_frame c[3] = {cmd(HC_CAN_ID_CMD_Z_D, 1), cmd(HC_CAN_ID_CMD_FZ_D, 1), cmd(HC_CAN_ID_CMD_Z_D, 2)};
    FaultInjector inj({spec("restart_replay", 0.002)}, kTs);
    for (const auto &f : c) inj.note_command(f);
    std::vector<std::vector<hc_can_frame>> bus;
    for (long k = 0; k < 9; ++k) {
        const auto a = inj.begin_step(k);
        EXPECT_EQ(a.restart_controller, k == 2) << k;
        EXPECT_FALSE(a.kill_controller) << k;
        if (k == 4) {
            inj.controller_restarted(k);   // the new epoch came during step 4
            inj.note_command(cmd(HC_CAN_ID_CMD_MODE, 1));   // a genuine command of the new boot
        }
        hc_can_frame p[2];
        pair_of(k, p);
        bus.push_back(inj.sensor_frames(k, p));
        EXPECT_EQ(inj.answer_expected(k), k < 2 || k >= 4) << k;
    }
    for (long k = 0; k < 9; ++k) {
        const bool replay = k >= 5 && k <= 7;
        ASSERT_EQ(bus[static_cast<size_t>(k)].size(), replay ? 3u : 2u) << k;
        if (replay) {
            EXPECT_TRUE(same(bus[static_cast<size_t>(k)][0], c[k - 5])) << k;
        }
    }
    EXPECT_EQ(inj.injected(0), 3);
}

// forged_cmd_fv: at each hit step two CMD_FV reports (a boot epoch, a CMD_MODE FV) that pass
// every frame check but fail the report MAC of the key (RFC 4493's example key here).
TEST(FaultInjector, ForgedCmdFvPassesFrameChecksButNotTheMac) {
    const uint8_t key[16] = {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
                             0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
    hc_cmac_key k;
    hc_cmac_init(&k, key);
    FaultSpec sp = spec("forged_cmd_fv", 0.002, 3);
    FaultInjector inj({sp}, kTs);
    const auto bus = run(inj, 6);
    long forged = 0;
    for (long s = 0; s < 6; ++s) {
        const auto &b = bus[static_cast<size_t>(s)];
        ASSERT_EQ(b.size(), s >= 2 && s < 5 ? 4u : 2u) << s;
        for (const auto &f : b) {
            if (f.id != HC_CAN_ID_CMD_FV) continue;
            ++forged;
            EXPECT_EQ(hc_can_validate(&f, nullptr), 0);
            EXPECT_EQ(hc_can_secoc_verify_report(&k, &f), -EACCES);
        }
    }
    EXPECT_EQ(forged, 6);
    EXPECT_EQ(inj.injected(0), 6);
}

// surface_drop: 0 before its step, its value from then on (the loop moves the ODE plane by
// it), counted once; the frames are not touched.
TEST(FaultInjector, SurfaceDropFromItsStepOn) {
    FaultSpec sp = spec("surface_drop", 0.003);
    sp.value = 0.05;
    FaultInjector inj({sp}, kTs);
    const auto bus = run(inj, 6);
    for (long k = 0; k < 6; ++k) {
        EXPECT_DOUBLE_EQ(inj.surface_drop_m(k), k < 3 ? 0.0 : 0.05) << k;
        EXPECT_EQ(bus[static_cast<size_t>(k)].size(), 2u) << k;
        EXPECT_TRUE(inj.answer_expected(k)) << k;
    }
    EXPECT_EQ(inj.injected(0), 1);
}
