// scenario.hpp: a HIL run described in TOML (hostsim/scenarios/*.toml; format in
// hostsim/README.md). Parsing validates every field and throws std::runtime_error naming the
// file, the line and the condition; nothing is defaulted silently except the documented
// defaults below.
#pragma once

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
