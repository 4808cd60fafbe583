// impl_spec.hpp: the parts of a design spec (codegen/specs/*.toml, schema in codegen/README.md)
// the implementation stages read: the loop (environment, target, arm, weights) as a LoopSpec,
// and the [implementation] and [compensator] tables.
//
// [implementation]                       defaults
//   ts_s = 0.001                          firmware step, s
//   delay_steps = 1                       samples-to-torque delay, steps
//   reduction_tol = 0.02                  relative gamma tolerance of the order choice
//   order = "auto"                        or an integer: emit exactly that order
//   tau_max_nm = [150.0, 150.0]           joint torque limits (clipping; anti-windup)
//   prewarp_rad_s = 0.0                   Tustin prewarp of weights and of the continuous path
//   chatter_limit = 0.1                   admissible Nyquist torque component / step peak torque
//   stiffness_range_n_per_m = [lo, hi]    optional: every admissible candidate must keep the
//                                         contact-plant loop (contact_plant.hpp) stable on a log
//                                         grid of surface stiffness over [lo, hi] (none: no check)
//   stiffness_grid_points = 9             points of that grid
//   force_lowpass_hz = []                 extra candidates: the sampled designs with a 2nd-order
//                                         low-pass (Butterworth) on the z force error, one per f
//   force_lowpass_backoff = 0.01          gamma backoff of the rho x100 design those filter
// [compensator]
//   kind = "hinf"                         or "constant": H = diag(gain), no synthesis
//   gain_m_per_s2_per_n = [g_x, g_z]      for kind = "constant"
// Errors name the file, the line, the key and what was expected.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "codegen/sampled/sampled_loop.hpp"

namespace hc::sd {

struct ImplSpec {
    std::string name;
    double ts_s = 0.001;
    int delay_steps = 1;
    double reduction_tol = 0.02;
    int order = -1;  // -1: automatic
    std::array<double, 2> tau_max_nm{150.0, 150.0};
    double prewarp_rad_s = 0.0;
    double chatter_limit = 0.1;
    std::array<double, 2> stiffness_range{0.0, 0.0};  // {0, 0}: no stiffness-range check
    int stiffness_grid_points = 9;
    std::vector<double> force_lowpass_hz;
    double force_lowpass_backoff = 0.01;
    bool has_stiffness_range() const { return stiffness_range[1] > 0.0; }
    std::string kind = "hinf";
    std::array<double, 2> gain{0.0, 0.0};
};

struct DesignSpec {
    LoopSpec loop;
    ImplSpec impl;
};

DesignSpec read_design_spec(const std::string& path);
// Same, from the text hc::read_spec_file read (codegen/synth/spec.hpp); path for messages only.
DesignSpec read_design_spec_text(const std::string& text, const std::string& path);

}  // namespace hc::sd
