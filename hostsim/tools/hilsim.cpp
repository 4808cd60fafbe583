// hilsim: the HIL loop of one scenario in one process, for screening designs in a second instead
// of a VM run: hostsim's plant loop (sim/plant_loop, ODE, lockstep, one control step of delay)
// against firmware/core's controller (hc_ctrl, the law of eqs 3-4 and the generated compensator,
// float32 as on the target) with the designs fw-linux links (the generated registry). The
// sensor samples and the setpoint commands go through can/proto's pack and unpack, so the
// controller sees the wire's fixed-point values, and the controller is armed and run at the
// first steps as fw-linux --auto-run does. What it leaves out is the bus itself (frames, CRC,
// counters, timing), which the HIL run measures: its summary.json has the figures of the issue
// with frames_sent = frames_lost = crc_errors = 0 and controller "hilsim (in process, no bus)".
//
//   hilsim --scenario FILE --design NAME [--sampled-dc FILE] [--out DIR]
//     prints one line of figures; with --out writes DIR/summary.json (hiltable reads it)
// Refused (exit 1, before the run): a scenario whose control_step_s is not the design's ts_s.
// A run whose state, force or torque becomes non-finite exits 1 after writing what it has.
// Usage errors exit 2; --help, --version (can/tools/hc_cli11.hpp).
//
// Measured against the VM HIL (the same scenario and design): paper_contact, lee_yae_example:
// settling 0.370 s vs 0.372 s, overshoot 6.2 % vs 6.1 %; the old lee_yae_high_dc: 97.4 % vs 97.3 %,
// 1.051 s vs 1.059 s (the in-process loop skips the VM's start-up; the step loop is the same).
#include "hc_cli11.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "figures.hpp"
#include "plant_loop.hpp"
#include "scenario.hpp"
#include "summary.hpp"
#include "timeline.hpp"

extern "C" {
#include "hc_can_msgs.h"
#include "hc_ctrl.h"
#include "hc_design_registry.h"
}

namespace {

using namespace hc::sim;

// The controller in process: every sensor step is answered at once (lockstep).
class InProcessFirmware : public ControllerPort {
  public:
    // The simulated sensor's noise is declared to the controller as a sensor's datasheet would.
    InProcessFirmware(const hc_design *d, const SensorModel &sensor) {
        hc_ctrl_config cfg;
        hc_ctrl_config_default(&cfg, d);
        cfg.f_noise_n = static_cast<float>(sensor.f_noise_n);
        cfg.qd_noise_rad_s = static_cast<float>(sensor.qd_noise_rad_s);
        cfg.q_noise_rad = static_cast<float>(sensor.q_noise_rad);
        if (hc_ctrl_init(&ctrl_, &cfg) < 0) throw std::runtime_error("hilsim: hc_ctrl_init refused the design");
    }
    void send_command(const SetpointCmd &c) override { pending_.push_back(c); }
    SensorSample as_received(const SensorSample &s) const override {
        hc_msg_sensor_a a{};
        hc_msg_sensor_b b{};
        for (int i = 0; i < 2; ++i) {
            a.q_rad[i] = static_cast<float>(s.q_rad[i]);
            a.f_n[i] = static_cast<float>(s.f_n[i]);
            b.qd_rad_s[i] = static_cast<float>(s.qd_rad_s[i]);
        }
        hc_can_frame f[2];
        if (hc_can_pack_sensor(&a, &b, f) != 2 || hc_can_unpack_sensor(&f[0], &f[1], &a, &b) != 0)
            throw std::runtime_error("hilsim: a sensor sample does not fit the sensor frames");
        SensorSample r = s;
        for (int i = 0; i < 2; ++i) {
            r.q_rad[i] = a.q_rad[i];
            r.f_n[i] = a.f_n[i];
            r.qd_rad_s[i] = b.qd_rad_s[i];
        }
        return r;
    }
    void send_sensors(uint8_t seq, const SensorSample &s0) override {
        // commands first, as they arrive before the step's sensor frames on the bus
        for (const SetpointCmd &c : pending_) {
            const float ramp = static_cast<float>(std::round(c.ramp_s * 10.0) / 10.0);  // the frames' 0.1 s
            const struct { int axis; double v; } sp[] = {{HC_SP_X, c.x_m}, {HC_SP_Z, c.z_m}, {HC_SP_FX, c.fx_n}, {HC_SP_FZ, c.fz_n}};
            for (const auto &p : sp) {
                if (hc_ctrl_set_setpoint(&ctrl_, p.axis, wire_value(p.axis, p.v), ramp) < 0) ++rejected_;
            }
        }
        pending_.clear();
        const SensorSample s = as_received(s0);
        hc_ctrl_input in{};
        in.fresh = 1;
        in.seq = seq;
        for (int i = 0; i < 2; ++i) {
            in.q_rad[i] = static_cast<float>(s.q_rad[i]);
            in.qd_rad_s[i] = static_cast<float>(s.qd_rad_s[i]);
            in.f_n[i] = static_cast<float>(s.f_n[i]);
        }
        hc_ctrl_output out{};
        hc_ctrl_step(&ctrl_, &in, &out);
        if (!auto_done_) {  // fw-linux --auto-run
            if (ctrl_.mode == HC_CTRL_DISABLED) hc_ctrl_command(&ctrl_, HC_CTRL_CMD_ARM);
            else if (ctrl_.mode == HC_CTRL_ARMED && hc_ctrl_command(&ctrl_, HC_CTRL_CMD_RUN) == 0) auto_done_ = true;
        }
        tau_ = {out.tau_nm[0], out.tau_nm[1]};
        mode_ = out.mode;
        fault_ = out.fault;
        sat_ = out.saturated;
        last_ = seq;
    }
    TorqueWait wait_torque(uint8_t seq, bool, double, int64_t, TorqueAnswer *out) override {
        if (seq != last_) return TorqueWait::kMissed;
        out->tau_nm = tau_;
        out->mode = mode_;
        out->fault = fault_;
        out->saturated = sat_;
        return TorqueWait::kGot;
    }
    long rejected() const { return rejected_; }
    const hc_plaus &plaus() const { return ctrl_.plaus; }
    uint8_t fault() const { return fault_; }

  private:
    // the command frames' value as the firmware unpacks it
    static float wire_value(int axis, double v) {
        hc_can_frame f;
        uint32_t id = 0;
        if (axis == HC_SP_X || axis == HC_SP_Z) {
            hc_msg_cmd_pos m{0, static_cast<float>(v), 0.0f};
            if (hc_can_pack_cmd_pos(axis == HC_SP_X ? HC_CAN_ID_CMD_X_D : HC_CAN_ID_CMD_Z_D, &m, &f) < 0 ||
                hc_can_unpack_cmd_pos(&f, &id, &m) < 0)
                throw std::runtime_error("hilsim: a position setpoint does not fit its command frame");
            return m.pos_m;
        }
        hc_msg_cmd_force m{0, static_cast<float>(v), 0.0f};
        if (hc_can_pack_cmd_force(axis == HC_SP_FX ? HC_CAN_ID_CMD_FX_D : HC_CAN_ID_CMD_FZ_D, &m, &f) < 0 ||
            hc_can_unpack_cmd_force(&f, &id, &m) < 0)
            throw std::runtime_error("hilsim: a force setpoint does not fit its command frame");
        return m.f_n;
    }
    hc_ctrl ctrl_{};
    std::vector<SetpointCmd> pending_;
    Vec2 tau_{};
    uint8_t last_ = 0xff, mode_ = 0, fault_ = 0, sat_ = 0;
    bool auto_done_ = false;
    long rejected_ = 0;
};

}  // namespace

int main(int argc, char **argv) {
    CLI::App app{"hilsim: the HIL loop in one process (hostsim's plant loop against firmware/core), no bus"};
    std::string scen, design, dc_path, out;
    app.add_option("--scenario", scen, "scenario TOML file")->required();
    app.add_option("--design", design, "design name (one fw-linux links)")->required();
    app.add_option("--sampled-dc", dc_path, "sampled_dc.toml of the design (default build/gen/<design>/)");
    app.add_option("--out", out, "write OUT/summary.json");
    if (const int rc = hc::cli::parse(app, "hilsim", argc, argv); rc >= 0) return rc;
    try {
        const auto t0 = std::chrono::steady_clock::now();
        const Scenario sc = load_scenario(scen);
        const hc_design *d = nullptr;
        std::string names;
        for (unsigned i = 0; i < hc_design_registry_n; ++i) {
            names += std::string(i ? ", " : "") + hc_design_registry[i].name;
            if (design == hc_design_registry[i].name) d = hc_design_registry[i].design;
        }
        if (!d) throw std::runtime_error("hilsim: no design '" + design + "' linked (have: " + names + ")");
        check_design_step(sc, d->ts_s, design);
        InProcessFirmware port(d, sc.sensors);
        std::vector<StepRecord> rec;
        const LoopResult res = run_plant(sc, port, LoopOptions{}, [&](const StepRecord &r) { rec.push_back(r); });
        const long bad_k = first_non_finite_step(rec);
        const Figures f = compute_figures(sc, rec);
        const Timeline tl(sc.setpoints, sc.control_step_s, sc.start_tip_m);
        const Targets hold = tl.at(std::lround(sc.figures.hold_end_s / sc.control_step_s) - 1);
        if (dc_path.empty()) dc_path = "build/gen/" + design + "/sampled_dc.toml";
        struct stat st;
        double pred = NAN;
        if (stat(dc_path.c_str(), &st) == 0)
            pred = predict_force_ss_error_z(load_sampled_dc(dc_path), hold, res.contact_tip_z_m + f.seen_offset_z_m);
        else
            dc_path.clear();
        const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("%s / %s: contact %.4f s, bounces %ld, peak %.2f N, final %.3f N, overshoot %.1f %%, settling %.3f s, "
                    "ss error %.4f N (predicted %.4f N), x rms %.3f mm, misses %ld, rejected commands %ld, fault %u, "
                    "plausibility: rate use max %.3f of the bound, stuck run max %u (limit %u)\n",
                    sc.name.c_str(), design.c_str(), f.contact_time_s, f.bounces_after_first_contact, f.impact_peak_force_n,
                    f.force_final_n, 100.0 * f.force_overshoot_rel, f.force_settling_time_s, f.force_ss_error_n, pred,
                    1000.0 * f.x_tracking_rms_m, res.deadline_misses, port.rejected(), port.fault(),
                    port.plaus().rate_use_max, port.plaus().same_run_max, port.plaus().stuck_steps);
        if (!out.empty()) {
            if (mkdir(out.c_str(), 0777) != 0 && errno != EEXIST)
                throw std::runtime_error("hilsim: cannot create " + out + ": " + std::strerror(errno));
            hc::io::FlatJson j;
            j.str("scenario", sc.name);
            j.str("design", design);
            j.str("mode", "lockstep");
            j.str("controller", "hilsim (in process, no bus)");
            j.num("stiffness_n_per_m", sc.surface.stiffness_n_per_m);
            j.num("contact_time_s", f.contact_time_s);
            j.num("bounces_after_first_contact", static_cast<double>(f.bounces_after_first_contact));
            j.num("impact_peak_force_n", f.impact_peak_force_n);
            j.num("force_final_n", f.force_final_n);
            j.num("force_overshoot_rel", f.force_overshoot_rel);
            j.num("force_settling_time_s", f.force_settling_time_s);
            j.num("force_ss_error_n", f.force_ss_error_n);
            j.num("predicted_force_ss_error_n", pred);
            j.str("prediction_source", dc_path);
            j.num("x_tracking_rms_m", f.x_tracking_rms_m);
            j.num("max_penetration_m", f.max_penetration_m);
            j.num("frames_sent", 0);
            j.num("frames_lost", 0);
            j.num("crc_errors", 0);
            j.num("deadline_misses", static_cast<double>(res.deadline_misses));
            // what the bus would have shown (hiltable --check asserts both 0 when present)
            j.num("commands_rejected", static_cast<double>(port.rejected()));
            j.num("controller_fault", port.fault());
            // the force plausibility monitor's closest approach (firmware/core/hc_plaus.h)
            j.num("plaus_rate_use_max", port.plaus().rate_use_max);
            j.num("plaus_stuck_run_max", port.plaus().same_run_max);
            j.num("steps", static_cast<double>(res.steps));
            j.num("wall_time_s", wall_s);
            j.num("first_non_finite_step", bad_k >= 0 ? static_cast<double>(bad_k) : NAN);
            j.write(out + "/summary.json");
        }
        if (bad_k >= 0) {
            std::fprintf(stderr, "hilsim: the run diverged: non-finite state, force or torque at step %ld (t = %g s)\n",
                         bad_k, static_cast<double>(bad_k) * sc.control_step_s);
            return 1;
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
