// timeline.hpp: the setpoints x_d(t), f_d(t) the controller follows, as the firmware forms them
// from the operator commands (firmware/core/hc_ramp.h): each command starts, at the control step
// k0 it is sent, a quintic (minimum-jerk) blend from the present setpoint to its target over
// n = ramp_s / Ts steps, s(r) = 10 r^3 - 15 r^4 + 6 r^5, r = (k - k0) / n. hostsim uses it for
// the figures (x tracking) and the time series; the controller never sees it.
#pragma once

#include <vector>

#include "scenario.hpp"

namespace hc::sim {

struct Targets {
    Vec2 x_m{};   // x_d
    Vec2 f_n{};   // f_d
};

class Timeline {
  public:
    // start: x_d before the first command (the start pose); f_d starts at 0.
    // events_pending: contact events (on_contact_n > 0) are not placed until retime() (the plant
    // loop); otherwise they are placed at their t_s (what a hold regulates to).
    Timeline(const std::vector<SetpointCmd> &cmds, double control_step_s, const Vec2 &start_m,
             bool events_pending = false);
    // Index of the first control step at which command i is sent: ceil(t_s / Ts); a pending
    // contact event and the commands after it: kNever.
    long step_of(size_t i) const;
    // The earliest step of command i: ceil(t_s / Ts).
    long earliest_of(size_t i) const { return earliest_.at(i); }
    static constexpr long kNever = 1L << 40;
    // Contact event fired: pending command i is sent at step k0 (>= its earliest step); the
    // commands after it up to the next pending event get their times back, no earlier than k0.
    // The segments are rebuilt, so at() follows what was sent.
    void retime(size_t i, long k0);
    // Setpoints in force at control step k.
    Targets at(long k) const;
    // The command's final targets (what a hold regulates to).
    static Targets final_of(const SetpointCmd &c);

  private:
    void build();
    struct Seg {
        long k0;
        long n;
        Targets from, to;
    };
    std::vector<Seg> segs_;
    std::vector<long> k_of_, earliest_;
    std::vector<bool> pending_;
    Targets start_;
};

// Quintic blend 10 r^3 - 15 r^4 + 6 r^5 with r clamped to [0, 1].
double quintic(double r);

}  // namespace hc::sim
