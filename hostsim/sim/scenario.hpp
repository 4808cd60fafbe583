// scenario.hpp: a HIL run described in TOML (hostsim/scenarios/*.toml; format in
// hostsim/README.md). Parsing validates every field and throws std::runtime_error naming the
// file, the line and the condition; nothing is defaulted silently except the documented
// defaults below.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "arm_world.hpp"

namespace hc::sim {

// One operator command: from t_s the targets move to these values over ramp_s (the firmware
// does the ramp; hostsim sends the command frame at the first control step with t >= t_s).
struct SetpointCmd {
    double t_s = 0.0;
    double x_m = 0.0, z_m = 0.0;     // x_d
    double fx_n = 0.0, fz_n = 0.0;   // f_d (applied by the tool to the surface; press = fz < 0)
    double ramp_s = 0.0;
    // > 0: a contact event. The command is held back from t_s until the first control step at
    // which the sensed |f_z| reaches on_contact_n (the operator switching to force control on
    // contact), and sent at that step; later commands are sent no earlier than it.
    double on_contact_n = 0.0;
};

struct SensorModel {
    double q_quantum_rad = 0.0;      // encoder resolution (0: none)
    double q_noise_rad = 0.0;        // white noise sigma
    double qd_noise_rad_s = 0.0;
    double f_noise_n = 0.0;
    Vec2 f_bias_n{0.0, 0.0};
    double f_lowpass_hz = 0.0;       // first-order low-pass on the force (0: none)
    unsigned seed = 1;               // noise generator seed (runs are reproducible)
};

// Time windows the figures are computed over (summary.json).
struct FigureWindows {
    double hold_begin_s = 0.0, hold_end_s = 0.0;   // force regulation: overshoot, settling, ss
    double slide_begin_s = 0.0, slide_end_s = 0.0; // x tracking rms
    double contact_end_s = 0.0;                    // bounces counted up to here (lift-off after)
    double ss_fraction = 0.25;                     // last part of the hold averaged for ss error
};

// One injected fault (hostsim/faults/README.md): `[[fault]]` entries, applied by
// hostsim/io/fault_injector on the plant's side of the bus. The window is the control steps
// k with t_s <= k Ts < t_s + duration_s (or `count` steps from t_s; default one step); within it
// each step is hit with `probability` (seeded: runs are reproducible).
struct FaultSpec {
    std::string kind;            // one of fault_kinds()
    double t_s = 0.0;
    double duration_s = 0.0;     // 0: `count` steps
    long count = 1;
    double probability = 1.0;
    long steps = 1;              // delay / jitter bound / counter jump / stale age
    long per_step = 1;           // extra frames per step (unknown_id, flood)
    double value = 0.0;          // spike [N], range [rad]
    std::string frame = "both";  // sensor frames hit: "both", "s1" (SENSOR_1), "s2" (SENSOR_2)
    unsigned long long seed = 1;
    int line = 0;                // in the scenario file, for messages
};

// A fault case's required outcome (`[expect]`, hostsim/faults/README.md): data that
// build/bin/faulttable checks the run against; hostsim itself does not use it. Absent fields
// (NaN, -1, empty) are not checked.
struct FaultExpect {
    bool present = false;
    // How the case is measured: "run" (hostsim's logs), "kill_controller" (the plant's
    // zero-torque watchdog is the reaction), "kill_plant" (the firmware's own record).
    std::string measure = "run";
    // Evidence of detection, summed and capped at the frames injected: a firmware counter
    // (controller.log: sensor_e2e and rx counters, e.g. "crc", "cmds_forged"), "plant:KEY" (a
    // number in hostsim's summary.json), "latch:NAME" (all injected frames, if fault NAME
    // latched during the run).
    std::vector<std::string> detected_by;
    double detected_pct_min = NAN;
    std::string final_mode;          // HC mode name of the last torque frame
    std::string fault;               // latched during the run: a fault name, or "none"
    double excursion_max_n = NAN;
    double overshoot_max_m = NAN;    // surface_drop: the tool past the old surface at most this
    int contact_held = -1;           // 1: in contact at every step after the onset
    double reaction_min_steps = NAN, reaction_max_steps = NAN;
    bool reaction_max_watchdog = false;  // reaction_max_steps = "watchdog": the plant watchdog's bound
    int hostsim_exit = 0;
    std::string fw_exit_mode;        // the firmware's mode at exit
    long fw_missed_steps = -1;       // steps the firmware missed when it latched
    bool fw_hold_gravity = false;    // its logged hold torque is g(q) at the last sensed pose
    int security_event = 0;          // the firmware's SECURITY event latched (a lockout); false
                                     // unless the case says true (no false alarms)
    std::string note;                // shown in the table when detection is not measured
    int line = 0;
};

// The fault kinds [[fault]] accepts.
const std::vector<std::string> &fault_kinds();

struct Scenario {
    std::string name;
    std::string description;
    std::string design;              // design the scenario is meant for (make hil DESIGN=...)
    std::string source_path;
    double duration_s = 0.0;
    double control_step_s = 1e-3;
    double physics_step_s = 1e-4;
    ArmParams arm;
    Vec2 start_tip_m{2.0, 0.0};      // start pose of the tip (elbow down), at rest
    double tool_radius_m = 0.01;
    SurfaceParams surface;
    SensorModel sensors;
    std::vector<SetpointCmd> setpoints;  // sorted by t_s
    FigureWindows figures;
    std::vector<FaultSpec> faults;       // [[fault]], in file order
    FaultExpect expect;                  // [expect]
};

// Bounds on what a scenario may ask for (hostsim/README.md, "Scenarios"); beyond them the reader
// refuses the file, naming the bound.
constexpr size_t kMaxScenarioBytes = 1u << 20;    // one file (each `base` too)
constexpr double kMinPhysicsStepS = 1e-6;         // [sim] physics_step_s
// duration_s / physics_step_s: hilsim took 4.2 s for 3.7e5 (paper_contact run for 37 s), so
// the bound is about 2 min of ODE.
constexpr double kMaxPhysicsSubsteps = 1e7;
// duration_s / control_step_s: every step is recorded (0.6 KB a step measured, 22 MB for 37000
// steps), so the bound is about 0.6 GB.
constexpr double kMaxControlSteps = 1e6;
constexpr size_t kMaxSetpoints = 1000;            // [[setpoint]] entries
constexpr size_t kMaxFaults = 64;                 // [[fault]] entries

// Reads a scenario file. A scenario may name `base = "other.toml"` (relative to its own folder);
// its tables are read first and this file's keys override them key by key.
Scenario load_scenario(const std::string &path);
// Parses TOML text (path is used in messages and to resolve `base`).
Scenario parse_scenario(const std::string &text, const std::string &path);

}  // namespace hc::sim
