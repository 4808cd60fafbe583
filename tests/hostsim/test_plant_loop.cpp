// Closed-loop tests of hostsim's plant loop and figures against a TEST DOUBLE controller
// (impedance_double.hpp: the paper's law with a constant H), checked against closed forms:
// the DC force error of eq 8/9 for a constant H, no bounce, timing of the one-step delay.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "figures.hpp"
#include "impedance_double.hpp"
#include "plant_loop.hpp"

using namespace hc::sim;

namespace {
Scenario paper() { return load_scenario("hostsim/scenarios/paper_contact.toml"); }

std::vector<StepRecord> run(const Scenario &sc, hc::test::InProcessPort &port, LoopResult *res,
                            LoopOptions opt = LoopOptions{}) {
    std::vector<StepRecord> rec;
    *res = run_plant(sc, port, opt, [&](const StepRecord &r) { rec.push_back(r); });
    return rec;
}
}  // namespace

TEST(PlantLoop, ConstantGainReachesTheClosedFormDcForce) {
    const Scenario sc = paper();
    hc::test::InProcessPort port;
    LoopResult res;
    const auto rec = run(sc, port, &res);
    ASSERT_EQ(res.steps, std::lround(sc.duration_s / sc.control_step_s));
    EXPECT_EQ(res.deadline_misses, 0);
    const Figures f = compute_figures(sc, rec);
    ASSERT_GE(f.contact_time_s, 0.0);
    // S_ff = 1 / (1 + E h / Kp), f_e = S_ff (f_d - E (z_d - z_o)).
    const double E = sc.surface.stiffness_n_per_m, sff = 1.0 / (1.0 + E * port.ctl.h / port.ctl.kp);
    const double zd = -0.0002, zo = sc.surface.z_m + sc.tool_radius_m, fd = -10.0;
    const double want = sff * (fd - E * (zd - zo));
    EXPECT_NEAR(f.force_ss_error_n, want, 0.02 * std::fabs(want) + 0.01)
        << "closed form " << want << " N, measured " << f.force_ss_error_n << " N";
    // The same through figures.hpp's eq 8 with S_fx = -E S_ff (f_e = f_d - f_s convention).
    SampledDc dc;
    dc.sff[1][1] = sff;
    dc.sfx[1][1] = -E * sff;
    Targets hold{{2.0, zd}, {0.0, fd}};
    EXPECT_NEAR(predict_force_ss_error_z(dc, hold, zo), want, 1e-12);
    EXPECT_EQ(f.bounces_after_first_contact, 0);
    EXPECT_LT(f.x_tracking_rms_m, 0.01);
    std::printf("double: contact %.4f s, peak %.2f N, final %.2f N, overshoot %.3f, settling %.3f s, "
                "ss %.4f N (closed form %.4f), x rms %.5f m\n",
                f.contact_time_s, f.impact_peak_force_n, f.force_final_n, f.force_overshoot_rel,
                f.force_settling_time_s, f.force_ss_error_n, want, f.x_tracking_rms_m);
}

// The torque answering step k acts from t_k+1: with a double that answers a constant torque
// only from step 5 on, the state at t_6 is the first to differ from free fall.
TEST(PlantLoop, MissingAnswersAreCountedHeldAndZeroedByTheWatchdog) {
    Scenario sc = paper();
    sc.duration_s = 0.2;
    hc::test::InProcessPort port;
    port.drop_every = 10;
    LoopResult res;
    run(sc, port, &res);
    EXPECT_EQ(res.deadline_misses, 20);
    EXPECT_EQ(res.watchdog_zeroed_steps, 0);  // a single miss is held, not zeroed
    hc::test::InProcessPort dead;
    dead.drop_every = 1;  // never answers
    LoopOptions keep_going;
    keep_going.max_consecutive_misses = 0;
    run(sc, dead, &res, keep_going);
    EXPECT_EQ(res.deadline_misses, 200);
    EXPECT_EQ(res.watchdog_zeroed_steps, 200 - 19);  // 20 ms watchdog at 1 ms
    EXPECT_FALSE(res.aborted);
    EXPECT_FALSE(res.controller_answered);
}

// A dead controller in lockstep ends the run after max_consecutive_misses steps instead of
// costing a timeout per remaining step.
TEST(PlantLoop, LockstepEndsAfterTooManyConsecutiveMisses) {
    Scenario sc = paper();
    hc::test::InProcessPort dead;
    dead.drop_every = 1;
    LoopOptions opt;
    opt.max_consecutive_misses = 30;
    LoopResult res;
    const auto rec = run(sc, dead, &res, opt);
    EXPECT_TRUE(res.aborted);
    EXPECT_EQ(res.steps, 30);
    EXPECT_EQ(rec.size(), 30u);
}

// The torque answering step k acts over [t_k+1, t_k+2): a port that answers a torque only to
// step 5 leaves the samples at t_0..t_6 equal to those of a run with zero torque, and t_7 not.
namespace {
class OneShotPort : public ControllerPort {
  public:
    long answer_step = -1;
    long n = 0;
    void send_command(const SetpointCmd &) override {}
    void send_sensors(uint8_t, const SensorSample &) override {}
    TorqueWait wait_torque(uint8_t, bool, double, int64_t, TorqueAnswer *out) override {
        out->tau_nm = (n++ == answer_step) ? Vec2{50.0, 0.0} : Vec2{0.0, 0.0};
        return TorqueWait::kGot;
    }
};
}  // namespace

TEST(PlantLoop, TorqueActsOneControlStepAfterTheSamplesItAnswers) {
    Scenario sc = paper();
    sc.duration_s = 0.01;
    OneShotPort zero, shot;
    shot.answer_step = 5;
    std::vector<StepRecord> a, b;
    run_plant(sc, zero, LoopOptions{}, [&](const StepRecord &r) { a.push_back(r); });
    run_plant(sc, shot, LoopOptions{}, [&](const StepRecord &r) { b.push_back(r); });
    ASSERT_EQ(a.size(), 10u);
    for (size_t k = 0; k <= 6; ++k) EXPECT_EQ(a[k].truth.q_rad[0], b[k].truth.q_rad[0]) << "k = " << k;
    EXPECT_GT(b[7].truth.qd_rad_s[0] - a[7].truth.qd_rad_s[0], 0.0);
    EXPECT_EQ(b[6].tau_applied_nm[0], 50.0);
    EXPECT_EQ(b[5].tau_applied_nm[0], 0.0);
}

// Realtime mode paces the steps on the wall clock: 50 steps of 1 ms take at least 49 ms.
TEST(PlantLoop, RealtimeStepsAtTheControlPeriod) {
    Scenario sc = paper();
    sc.duration_s = 0.05;
    hc::test::InProcessPort port;
    LoopOptions opt;
    opt.lockstep = false;
    long n = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const LoopResult res = run_plant(sc, port, opt, [&](const StepRecord &) { ++n; });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(n, 50);
    EXPECT_EQ(res.deadline_misses, 0);
    EXPECT_GE(wall, 0.049) << "realtime steps ran faster than the control period";
    // timing samples: steps 1..49 have a wake-up and (all answered) a round trip
    ASSERT_EQ(res.period_err_ns.size(), 49u);
    ASSERT_EQ(res.wake_late_ns.size(), 49u);
    ASSERT_EQ(res.roundtrip_ns.size(), 49u);
    for (size_t i = 0; i < 49; ++i) EXPECT_GE(res.wake_late_ns[i], 0) << "woke before the step's start";
    // paced at 1 ms, the median period error cannot be a whole period, and the in-process
    // controller answers within one
    auto median = [](std::vector<int64_t> v) {
        std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
        return v[v.size() / 2];
    };
    EXPECT_LT(median(res.period_err_ns), 1000000);
    EXPECT_LT(median(res.roundtrip_ns), 1000000);
    // the wake-ups are on the period's grid: they cannot all be late by more than the run
    EXPECT_LT(*std::min_element(res.wake_late_ns.begin(), res.wake_late_ns.end()), 1000000000);
}

// A wall-time limit ends a realtime run early, as asked (not an abort): 0.03 s of wall time
// cover about 30 of the 1000 steps of 1 ms (fewer on a loaded host).
TEST(PlantLoop, WallTimeLimitEndsTheRun) {
    Scenario sc = paper();
    sc.duration_s = 1.0;
    hc::test::InProcessPort port;
    LoopOptions opt;
    opt.lockstep = false;
    opt.max_wall_s = 0.03;
    LoopResult res;
    run(sc, port, &res, opt);
    EXPECT_TRUE(res.wall_limited);
    EXPECT_FALSE(res.aborted);
    EXPECT_GE(res.steps, 1);
    EXPECT_LT(res.steps, 1000);
}

// Lockstep has no period (no timing samples) but measures the round trip of every step k >= 1.
TEST(PlantLoop, LockstepRecordsRoundTripsOnly) {
    Scenario sc = paper();
    sc.duration_s = 0.02;
    hc::test::InProcessPort port;
    LoopResult res;
    run(sc, port, &res);
    EXPECT_TRUE(res.period_err_ns.empty());
    EXPECT_TRUE(res.wake_late_ns.empty());
    EXPECT_EQ(res.roundtrip_ns.size(), 19u);
}

// With a start-up wait, a controller that never answers step 0 ends the run before it starts.
TEST(PlantLoop, NoControllerAtStartUpEndsTheRunAtOnce) {
    Scenario sc = paper();
    hc::test::InProcessPort dead;
    dead.drop_every = 1;
    LoopOptions opt;
    opt.startup_wait_s = 0.01;
    LoopResult res;
    const auto rec = run(sc, dead, &res, opt);
    EXPECT_TRUE(res.aborted);
    EXPECT_FALSE(res.controller_answered);
    EXPECT_EQ(rec.size(), 0u);
}

// A contact event ([[setpoint]] on_contact_n, paper_contact_event.toml) is sent at the first
// step after one whose sensed |f_z| reached the threshold, never before, and the recorded f_d
// follows what was sent: 0 during the approach.
namespace {
class EventPort : public hc::test::InProcessPort {
  public:
    long steps = 0;
    std::vector<std::pair<long, double>> sent;  // (step, fz_n) of each command
    std::vector<double> fz_sensed;
    void send_command(const SetpointCmd &c) override {
        sent.emplace_back(steps, c.fz_n);
        InProcessPort::send_command(c);
    }
    void send_sensors(uint8_t seq, const SensorSample &s) override {
        fz_sensed.push_back(s.f_n[1]);
        ++steps;
        InProcessPort::send_sensors(seq, s);
    }
};
}  // namespace

TEST(PlantLoop, ContactEventIsSentWhenTheSensedForceReachesItsThreshold) {
    Scenario sc = load_scenario("hostsim/scenarios/paper_contact_event.toml");
    sc.duration_s = 1.2;
    ASSERT_GT(sc.setpoints[2].on_contact_n, 0.0);
    const double thr = sc.setpoints[2].on_contact_n;
    EventPort port;
    std::vector<StepRecord> rec;
    run_plant(sc, port, LoopOptions{}, [&](const StepRecord &r) { rec.push_back(r); });
    ASSERT_GE(port.sent.size(), 3u);
    const long ke = port.sent[2].first;  // steps of sensor frames sent before it: ke = its step
    EXPECT_EQ(port.sent[2].second, -10.0);
    ASSERT_GT(ke, 1);
    ASSERT_LT(ke, static_cast<long>(port.fz_sensed.size()));
    EXPECT_GE(std::fabs(port.fz_sensed[ke - 1]), thr) << "sent at step " << ke;
    for (long k = 0; k + 1 < ke; ++k)
        ASSERT_LT(std::fabs(port.fz_sensed[k]), thr) << "threshold reached at step " << k << " but sent at " << ke;
    EXPECT_GT(ke * sc.control_step_s, sc.setpoints[2].t_s);
    for (long k = 0; k < ke; ++k) ASSERT_EQ(rec[k].targets.f_n[1], 0.0) << "recorded f_d before the event, k = " << k;
    EXPECT_LT(rec.back().targets.f_n[1], -9.99);
    // the event is sent once; the next command (t = 2 s) is beyond this run
    EXPECT_EQ(port.sent.size(), 3u);
}
