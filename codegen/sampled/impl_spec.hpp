// impl_spec.hpp: the implementation stages' view of a design spec: the loop (environment,
// target, arm, weights) as a LoopSpec, and the [implementation] and [compensator] tables. It is
// made from the one parsed and validated spec (hc::Spec, codegen/synth/spec.hpp: the schema,
// the ranges, the defaults and the errors are there); nothing here reads TOML.
//
// The keys, their units, ranges, defaults and meaning: hc::spec_schema() (`hinfgen --schema`).
// ImplSpec::order is -1 for "auto"; stiffness_range {0, 0} means no stiffness-range check.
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
