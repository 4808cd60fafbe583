// figures.hpp: the figures of a HIL run (summary.json keys, hostsim/README.md), computed from
// the per-step records, and the DC prediction of eq 8 from the codegen's sampled-loop
// sensitivities (build/gen/<design>/sampled_dc.toml).
#pragma once

#include <string>
#include <vector>

#include "plant_loop.hpp"

namespace hc::sim {

// Sampled-loop sensitivities at z = 1 (eq 8/9 at DC), row-major 2x2, axes (x, z).
struct SampledDc {
    double sff[2][2] = {{0, 0}, {0, 0}};
    double sfx[2][2] = {{0, 0}, {0, 0}};  // N/m
    double ts_s = 0.0;                     // the design's control step
    std::string source;
};
// Reads build/gen/<design>/sampled_dc.toml (a regular file of at most 64 KiB).
SampledDc load_sampled_dc(const std::string &path);

// Throws (naming the scenario file, both steps and the design) unless the scenario's
// control_step_s is the design's ts_s (relative 1e-4, hc_ctrl_init's tolerance).
void check_design_step(const Scenario &sc, double design_ts_s, const std::string &design);

// The step k of the first record with a non-finite state, force or torque; -1 when none.
long first_non_finite_step(const std::vector<StepRecord> &rec);

// Eq 8 at DC, z row: f_e,z = S_fx(1)_z. (x_d - x_o) + S_ff(1)_z. (f_d - f_o), f_e = f_d - f_s,
// with f_o = 0, x_o,z the tip height at first contact (surface + tool radius) and no
// environment along x (the x column of S_fx multiplies zero: a horizontal plane has no
// stiffness along x).
double predict_force_ss_error_z(const SampledDc &dc, const Targets &hold, double x_o_z_m);

struct Figures {
    double contact_time_s = -1.0;        // first touch (substep resolution); -1: never
    long bounces_after_first_contact = 0;  // contact lost after first touch, before contact_end_s
    double impact_peak_force_n = 0.0;    // largest |f_z| from first touch to the end of the hold
    double force_final_n = 0.0;          // mean |f_z| over the last part of the hold (truth)
    double force_overshoot_rel = 0.0;    // (peak - final) / final
    double force_settling_time_s = -1.0; // from first touch into the 2% band for good; -1: never
    double force_ss_error_n = 0.0;       // mean (f_d,z - f_s,z) over the last part of the hold
    double x_tracking_rms_m = 0.0;       // rms (x_d - x) during the slide
    double max_penetration_m = 0.0;
    // Mean (seen - true) tip height over the steady-state window: the offset of the surface in
    // the controller's coordinates caused by the wire's angle resolution (1e-5 rad).
    double seen_offset_z_m = 0.0;
    long steps = 0;
};

Figures compute_figures(const Scenario &sc, const std::vector<StepRecord> &rec);

}  // namespace hc::sim
