// plant_loop.hpp: the plant side of the HIL loop, independent of the bus. Per control step k
// (period Ts, t_k = k Ts):
//   1. send the operator commands due at step k (scenario timeline);
//   2. sample the sensors at t_k and send them with seq = k mod 16;
//   3. get the torque that answers seq k (lockstep: wait for it, up to a timeout that counts a
//      deadline miss; realtime: whatever arrived by t_k+1 of wall time);
//   4. integrate t_k -> t_k+1 in physics substeps with the torque that answered step k - 1:
//      the torque computed from the samples of step k acts from t_k+1, one control step of
//      delay, as the design assumed (preamble, "timing convention").
// A missing answer holds the last torque; after watchdog_s without an answer the torque is
// zeroed, as a robot-side watchdog would.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "arm_world.hpp"
#include "scenario.hpp"
#include "sensors.hpp"
#include "timeline.hpp"

namespace hc::sim {

enum class TorqueWait { kGot, kMissed };

struct TorqueAnswer {
    Vec2 tau_nm{};
    uint8_t mode = 0;
    uint8_t saturated = 0;
    uint8_t fault = 0;
};

// What the loop needs from the bus (hostsim/io implements it over can/ and SocketCAN; tests
// may implement it in process).
class ControllerPort {
  public:
    virtual ~ControllerPort() = default;
    // Called once at the start of control step k, before its commands and sensor frames (the
    // fault injector's clock; hostsim/io/fault_injector.hpp).
    virtual void begin_step(long k) { (void)k; }
    // How far the surface is below its scenario height during step k (a surface_drop fault;
    // called after begin_step(k)); 0 by default.
    virtual double surface_drop_m(long k) const {
        (void)k;
        return 0.0;
    }
    virtual void send_command(const SetpointCmd &cmd) = 0;
    virtual void send_sensors(uint8_t seq, const SensorSample &s) = 0;
    // Lockstep: wait up to timeout_s of wall time for the torque echoing seq.
    // Realtime: collect until the absolute wall deadline (CLOCK_MONOTONIC ns) for seq.
    virtual TorqueWait wait_torque(uint8_t seq, bool lockstep, double timeout_s,
                                   int64_t deadline_ns, TorqueAnswer *out) = 0;
    // The sample exactly as the controller receives it (after the wire's fixed-point
    // resolution); identity unless the port quantizes.
    virtual SensorSample as_received(const SensorSample &s) const { return s; }
};

struct LoopOptions {
    bool lockstep = true;
    double lockstep_timeout_s = 2.0;  // per step; generous for the VM
    double watchdog_s = 0.02;         // zero the torque after this long without an answer
    bool progress = false;            // print progress to stderr on long runs
    // Start-up: step 0 (its commands and sensor frames) is re-sent every 1 s until the
    // controller answers it, for up to this long, so a controller still starting is not a
    // deadline miss; no answer by then ends the run (aborted) before step 0. 0: send once.
    double startup_wait_s = 0.0;
    // Lockstep: end the run after this many consecutive misses (a dead controller would
    // otherwise cost a timeout per remaining step). 0: never.
    long max_consecutive_misses = 50;
    // End the run after this much wall time from step 0 (0: never), e.g. a realtime benchmark
    // of fixed wall length on a host that cannot keep the period. LoopResult::wall_limited.
    double max_wall_s = 0.0;
};

// One control step's record (t_k sample and what happened over [t_k, t_k+1)).
struct StepRecord {
    long k = 0;
    double t_s = 0.0;
    ArmState truth;            // at t_k
    SensorSample sensed;       // sent at t_k
    Vec2 tip_seen_m{};         // the tip by the planar kinematics of the q the controller received
    Targets targets;           // x_d, f_d in force at step k (timeline.hpp)
    Vec2 tau_applied_nm{};     // over [t_k, t_k+1)
    bool answered = false;     // torque for seq k arrived in time
    uint8_t mode = 0;          // controller mode in the answer
    bool saturated = false;
    double fz_peak_n = 0.0;    // largest |f_z| of the substeps in [t_k, t_k+1)
    int contact_losses = 0;    // contact -> no contact transitions in the substeps
    int contact_gains = 0;
    double first_contact_s = -1.0;  // substep time of a no contact -> contact transition
};

struct LoopResult {
    long steps = 0;
    long deadline_misses = 0;
    long watchdog_zeroed_steps = 0;
    long startup_resends = 0;      // times step 0 was re-sent while the controller started
    bool controller_answered = false;  // step 0 was answered
    bool aborted = false;          // ended early: max_consecutive_misses in lockstep
    bool wall_limited = false;     // ended early, as asked: LoopOptions::max_wall_s reached
    double contact_tip_z_m = 0.0;  // x_o in z
    // Timing (CLOCK_MONOTONIC ns; summarized by rt_stats.hpp). Realtime mode only, steps 1..n-1:
    // period error |w_k - w_k-1 - Ts| of the wake-up times w_k after the sleep to step k's start,
    // and wake lateness w_k - (t0 + k Ts). Both modes, every answered step k >= 1: the round trip
    // from the return of send_sensors (both sensor frames handed to the kernel) to the return of
    // wait_torque with the torque frame echoing seq k.
    std::vector<int64_t> period_err_ns, wake_late_ns, roundtrip_ns;
};

// Runs the scenario to its end, calling sink for every step. Throws on bad input.
LoopResult run_plant(const Scenario &sc, ControllerPort &port, const LoopOptions &opt,
                     const std::function<void(const StepRecord &)> &sink);

}  // namespace hc::sim
