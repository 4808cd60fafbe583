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
    Timeline(const std::vector<SetpointCmd> &cmds, double control_step_s, const Vec2 &start_m);
    // Index of the first control step at which command i is sent: ceil(t_s / Ts).
    long step_of(size_t i) const;
    // Contact event: command i is sent at step k0 instead (k0 >= its step); later commands move
    // to no earlier than k0. The segments are rebuilt, so at() follows what was sent.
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
    std::vector<long> k_of_;
    Targets start_;
};

// Quintic blend 10 r^3 - 15 r^4 + 6 r^5 with r clamped to [0, 1].
double quintic(double r);

}  // namespace hc::sim
