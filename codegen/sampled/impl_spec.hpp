// impl_spec.hpp: the implementation stages' view of a design spec: the loop (environment,
// target, arm, weights) as a LoopSpec, and the [implementation] and [compensator] tables. It is
// made from the one parsed and validated spec (hc::Spec, codegen/synth/spec.hpp: the schema,
// the ranges, the defaults and the errors are there); nothing here reads TOML.
//
// [implementation] (defaults in hc::Spec::Implementation)
//   ts_s                     firmware step, s
//   delay_steps              samples-to-torque delay, steps
//   reduction_tol            relative gamma tolerance of the order choice
//   order                    "auto" (-1 here) or an integer: emit exactly that order
//   tau_max_n_m              joint torque limits (clipping; anti-windup)
//   prewarp_rad_s            Tustin prewarp of weights and of the continuous path
//   chatter_limit            admissible Nyquist torque component / step peak torque
//   stiffness_range_n_per_m  optional [lo, hi]: every admissible candidate must keep the
//                            contact-plant loop (contact_plant.hpp) stable on a log grid of
//                            surface stiffness over [lo, hi] (absent: no check)
//   stiffness_grid_points    points of that grid
//   force_lowpass_hz         extra candidates: the sampled designs with a 2nd-order low-pass
//                            (Butterworth) on the z force error, one per frequency
//   force_lowpass_backoff    gamma backoff of the rho x100 design those filters go with
// [compensator]
//   kind                     "hinf" or "constant": H = diag(gain), no synthesis
//   gain_m_per_s2_per_n      [g_x, g_z] for kind = "constant"
#pragma once

#include <array>
#include <string>
#include <vector>

#include "codegen/sampled/sampled_loop.hpp"
#include "spec.hpp"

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
    std::string path;    // the spec file (messages, banners)
    std::string sha256;  // of the text it was parsed from (banners, report.json spec_sha256)
};

// The implementation stages' view of a validated spec; throws hc::SpecError [unsupported] for
// what those stages do not model (check_implementation_scope: 2 axes, stiffness only).
DesignSpec design_spec_of(const hc::Spec& spec);
// hc::parse_spec (read once, validated), then design_spec_of.
DesignSpec read_design_spec(const std::string& path);

}  // namespace hc::sd
