// fuzz_scenario.cpp: libFuzzer target for the HIL scenario reader (hostsim/sim/scenario.hpp,
// parse_scenario). Input: the text of a scenario file, named fuzz/scenario.toml (a folder that
// does not exist, so a relative `base` cannot be opened). Properties, checked with abort():
//  - nothing crashes, leaks, reads out of bounds or hits undefined behaviour (ASan/UBSan), and
//    nothing hangs (libFuzzer -timeout): a `base` naming a device or a folder is an error;
//  - the only exception is std::runtime_error, whose message names the file;
//  - an accepted scenario is consistent: duration in (0, 3600], setpoints sorted with the first
//    at t = 0, steps positive with the control step a whole multiple of the physics step, every
//    number finite;
//  - an accepted scenario is within every numeric range the reader promises (scenario.hpp's
//    bounds and hostsim/README.md): physics step >= 1e-6 s, at most 1e7 physics and 1e6 control
//    steps, at most 1000 setpoints and 64 faults, setpoint values, surface, tool and sensor model in range.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "scenario.hpp"

namespace {
[[noreturn]] void bad(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz_scenario: property violated: %s: %s\n", what, detail.c_str());
    std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    hc::sim::Scenario s;
    try {
        s = hc::sim::parse_scenario(text, "fuzz/scenario.toml");
    } catch (const std::runtime_error& e) {
        const std::string m = e.what();
        if (m.find("scenario.toml") == std::string::npos && m.find(": ") == std::string::npos)
            bad("error message names no file", m);
        return 0;
    } catch (const std::exception& e) {
        bad("an exception other than std::runtime_error", e.what());
    }
    if (!(s.duration_s > 0 && s.duration_s <= 3600)) bad("duration", text);
    if (!(s.control_step_s > 0 && s.physics_step_s > 0)) bad("steps", text);
    const double ratio = s.control_step_s / s.physics_step_s;
    if (std::fabs(ratio - std::round(ratio)) > 1e-9 * ratio) bad("step ratio", text);
    if (s.setpoints.empty() || s.setpoints.front().t_s != 0.0) bad("first setpoint", text);
    for (size_t i = 0; i < s.setpoints.size(); ++i) {
        const auto& c = s.setpoints[i];
        if (!(std::isfinite(c.x_m) && std::isfinite(c.z_m) && std::isfinite(c.fx_n) && std::isfinite(c.fz_n) &&
              std::isfinite(c.ramp_s) && c.t_s <= s.duration_s))
            bad("setpoint values", text);
        if (i > 0 && !(c.t_s > s.setpoints[i - 1].t_s)) bad("setpoints not increasing", text);
    }
    if (!(std::isfinite(s.surface.z_m) && s.surface.stiffness_n_per_m > 0)) bad("surface", text);
    if (!(s.figures.hold_begin_s < s.figures.hold_end_s && s.figures.hold_end_s <= s.duration_s)) bad("hold window", text);
    // the work bounds
    using namespace hc::sim;
    if (!(s.physics_step_s >= kMinPhysicsStepS && s.physics_step_s <= 1e-3 && s.control_step_s <= 0.1)) bad("step range", text);
    if (!(s.duration_s / s.physics_step_s <= kMaxPhysicsSubsteps)) bad("physics steps over the bound", text);
    if (!(s.duration_s / s.control_step_s <= kMaxControlSteps)) bad("control steps over the bound", text);
    if (s.setpoints.size() > kMaxSetpoints || s.faults.size() > kMaxFaults) bad("entry count over the bound", text);
    // the physical ranges
    auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
    for (const auto &c : s.setpoints)
        if (!(in(c.x_m, -4, 4) && in(c.z_m, -4, 4) && in(c.fx_n, -300, 300) && in(c.fz_n, -300, 300) &&
              in(c.ramp_s, 0, 60) && in(c.on_contact_n, 0, 300)))
            bad("setpoint out of range", text);
    const auto &sf = s.surface;
    if (!(in(sf.stiffness_n_per_m, 1e-300, 1e9) && in(sf.damping_n_s_per_m, 0, 1e7) && in(sf.friction_mu, 0, 10)))
        bad("surface out of range", text);
    if (!in(s.tool_radius_m, 1e-300, 0.5)) bad("tool radius out of range", text);
    const auto &m = s.sensors;
    if (!(in(m.q_quantum_rad, 0, 0.1) && in(m.q_noise_rad, 0, 0.1) && in(m.qd_noise_rad_s, 0, 10) && in(m.f_noise_n, 0, 100) &&
          in(m.f_bias_n[0], -300, 300) && in(m.f_bias_n[1], -300, 300) && in(m.f_lowpass_hz, 0, 0.5 / s.control_step_s)))
        bad("sensor model out of range", text);
    for (const auto &f : s.faults)
        if (!(in(f.t_s, 0, s.duration_s) && in(f.duration_s, 0, s.duration_s) && f.count >= 1 && f.count <= 1000000 &&
              in(f.probability, 0, 1) && f.steps >= 1 && f.steps <= 50 && f.per_step >= 1 && f.per_step <= 64 &&
              std::isfinite(f.value)))
            bad("fault out of range", text);
    return 0;
}
