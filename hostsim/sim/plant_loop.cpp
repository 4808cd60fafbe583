// plant_loop.cpp: see plant_loop.hpp.
#include "plant_loop.hpp"

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <ctime>

namespace hc::sim {
namespace {
int64_t now_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}
}  // namespace

LoopResult run_plant(const Scenario &sc, ControllerPort &port, const LoopOptions &opt,
                     const std::function<void(const StepRecord &)> &sink) {
    const double ts = sc.control_step_s;
    const long substeps = std::lround(ts / sc.physics_step_s);
    const long n_steps = std::lround(sc.duration_s / ts);
    const Vec2 q0 = inverse_kinematics(sc.arm, sc.start_tip_m);
    ArmWorld world(sc.arm, sc.surface, sc.tool_radius_m, q0, sc.physics_step_s);
    SensorChain sensors(sc.sensors, ts);
    Timeline timeline(sc.setpoints, ts, sc.start_tip_m, true);
    LoopResult res;
    res.contact_tip_z_m = world.contact_tip_z_m();

    Vec2 tau_apply{0.0, 0.0};  // torque acting over the present step (answer to step k - 1)
    Vec2 tau_last{0.0, 0.0};
    long steps_since_answer = 0;
    const long watchdog_steps = std::max(1L, std::lround(opt.watchdog_s / ts));
    size_t next_cmd = 0;
    const int64_t period_ns = std::llround(ts * 1e9);
    int last_pct = -1;

    // Start-up handshake: step 0 until the controller answers it (see LoopOptions).
    StepRecord first;
    first.truth = world.state();
    first.sensed = sensors.sample(first.truth);
    first.targets = timeline.at(0);
    first.tip_seen_m = forward_kinematics(sc.arm, port.as_received(first.sensed).q_rad);
    TorqueAnswer first_ans;
    TorqueWait first_wait = TorqueWait::kMissed;
    port.begin_step(0);
    {
        const int64_t end = now_ns() + static_cast<int64_t>(opt.startup_wait_s * 1e9);
        for (;;) {
            for (size_t i = 0; i < sc.setpoints.size() && timeline.step_of(i) <= 0; ++i)
                port.send_command(sc.setpoints[i]);
            port.send_sensors(0, first.sensed);
            const double left = static_cast<double>(end - now_ns()) * 1e-9;
            const double wait = opt.startup_wait_s > 0.0 ? std::min(1.0, std::max(left, 0.0))
                                                         : opt.lockstep_timeout_s;
            first_wait = port.wait_torque(0, true, opt.lockstep ? wait : std::min(wait, ts), 0, &first_ans);
            if (first_wait == TorqueWait::kGot || opt.startup_wait_s <= 0.0 || now_ns() >= end) break;
            ++res.startup_resends;
        }
        while (next_cmd < sc.setpoints.size() && timeline.step_of(next_cmd) <= 0) ++next_cmd;
        res.controller_answered = first_wait == TorqueWait::kGot;
        if (!res.controller_answered && opt.startup_wait_s > 0.0) {
            std::fprintf(stderr, "hostsim: no controller answered step 0 within %.1f s\n", opt.startup_wait_s);
            res.aborted = true;
            return res;
        }
    }
    long miss_run = 0;
    double surface_drop = 0.0;   // below sc.surface.z_m now
    double last_sensed_fz_n = first.sensed.f_n[1];
    res.roundtrip_ns.reserve(static_cast<size_t>(n_steps));
    if (!opt.lockstep) {
        res.period_err_ns.reserve(static_cast<size_t>(n_steps));
        res.wake_late_ns.reserve(static_cast<size_t>(n_steps));
    }
    int64_t prev_wake_ns = 0;
    const int64_t t0_ns = now_ns();

    for (long k = 0; k < n_steps; ++k) {
        if (!opt.lockstep) {
            // Realtime: step k starts at t0 + k Ts of wall time.
            const int64_t start = t0_ns + k * period_ns;
            timespec dl{static_cast<time_t>(start / 1000000000), static_cast<long>(start % 1000000000)};
            while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &dl, nullptr) != 0) {
            }
            const int64_t wake = now_ns();
            if (k > 0) {
                res.period_err_ns.push_back(std::llabs(wake - prev_wake_ns - period_ns));
                res.wake_late_ns.push_back(wake - start);
            }
            prev_wake_ns = wake;
        }
        StepRecord r;
        TorqueAnswer ans;
        TorqueWait w;
        if (k == 0) {
            r = first;  // sent by the start-up handshake
            ans = first_ans;
            w = first_wait;
        } else {
            port.begin_step(k);
            const double drop = port.surface_drop_m(k);
            if (drop != surface_drop) {
                world.set_surface_z(sc.surface.z_m - drop);
                surface_drop = drop;
            }
            while (next_cmd < sc.setpoints.size()) {
                const SetpointCmd &c = sc.setpoints[next_cmd];
                // a contact event waits for the sensed force of the last step to reach its threshold
                if (c.on_contact_n > 0.0 && timeline.step_of(next_cmd) == Timeline::kNever) {
                    if (timeline.earliest_of(next_cmd) > k || !(std::fabs(last_sensed_fz_n) >= c.on_contact_n)) break;
                    timeline.retime(next_cmd, k);
                }
                if (timeline.step_of(next_cmd) > k) break;
                port.send_command(sc.setpoints[next_cmd++]);
            }
            r.truth = world.state();
            r.sensed = sensors.sample(r.truth);
            r.targets = timeline.at(k);
            r.tip_seen_m = forward_kinematics(sc.arm, port.as_received(r.sensed).q_rad);
            const uint8_t seq = static_cast<uint8_t>(k & 15);
            port.send_sensors(seq, r.sensed);
            const int64_t sent_ns = now_ns();
            w = port.wait_torque(seq, opt.lockstep, opt.lockstep_timeout_s,
                                 t0_ns + (k + 1) * period_ns, &ans);
            if (w == TorqueWait::kGot) res.roundtrip_ns.push_back(now_ns() - sent_ns);
        }
        last_sensed_fz_n = r.sensed.f_n[1];
        r.k = k;
        r.t_s = static_cast<double>(k) * ts;
        r.tau_applied_nm = tau_apply;
        r.answered = w == TorqueWait::kGot;
        double fz_peak = std::fabs(r.truth.f_n[1]);
        bool was = r.truth.in_contact;
        for (long i = 0; i < substeps; ++i) {
            world.step(tau_apply);
            const ArmState &s = world.state();
            fz_peak = std::max(fz_peak, std::fabs(s.f_n[1]));
            if (s.in_contact && !was) {
                ++r.contact_gains;
                if (r.first_contact_s < 0.0) r.first_contact_s = world.time_s() - sc.physics_step_s;
            }
            if (!s.in_contact && was) ++r.contact_losses;
            was = s.in_contact;
        }
        r.fz_peak_n = fz_peak;
        // The answer to step k acts over the next step.
        if (r.answered) {
            tau_last = ans.tau_nm;
            steps_since_answer = 0;
            r.mode = ans.mode;
            r.saturated = ans.saturated != 0;
            tau_apply = tau_last;
            miss_run = 0;
        } else {
            ++res.deadline_misses;
            ++miss_run;
            ++steps_since_answer;
            if (steps_since_answer >= watchdog_steps) {
                tau_apply = {0.0, 0.0};
                ++res.watchdog_zeroed_steps;
            } else {
                tau_apply = tau_last;  // hold
            }
        }
        sink(r);
        ++res.steps;
        if (opt.lockstep && opt.max_consecutive_misses > 0 && miss_run >= opt.max_consecutive_misses) {
            res.aborted = true;
            std::fprintf(stderr, "hostsim: %ld consecutive steps unanswered at t = %.3f s: ending the run\n",
                         miss_run, r.t_s);
            break;
        }
        if (opt.max_wall_s > 0.0 && k + 1 < n_steps &&
            static_cast<double>(now_ns() - t0_ns) * 1e-9 >= opt.max_wall_s) {
            res.wall_limited = true;
            std::fprintf(stderr, "hostsim: wall-time limit %g s reached after %ld of %ld steps\n",
                         opt.max_wall_s, k + 1, n_steps);
            break;
        }
        if (opt.progress) {
            const int pct = static_cast<int>(100 * (k + 1) / n_steps);
            if (pct / 10 != last_pct / 10) {
                std::fprintf(stderr, "hostsim: %3d%% (t = %.2f s of %.2f s, misses %ld)\n", pct,
                             (k + 1) * ts, sc.duration_s, res.deadline_misses);
                last_pct = pct;
            }
        }
    }
    return res;
}

}  // namespace hc::sim
