// hostsim: the plant of the HIL loop. Simulates the paper's arm against a stiff surface (ODE)
// for one scenario, exchanging sensor and torque frames with the controller over SocketCAN,
// and writes <out>/timeseries.csv and <out>/summary.json. See hostsim/README.md.
//
//   hostsim --scenario hostsim/scenarios/paper_contact.toml --if vcan0 --lockstep --out DIR
//           [--design NAME] [--sampled-dc build/gen/NAME/sampled_dc.toml] [--realtime]
#include "hc_cli11.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <sys/stat.h>

extern "C" {
#include "hc_candump.h"
}
#if HOSTSIM_WITH_LCM
#include "hc_bridge.h"
#include "hc_telem.h"
#endif

#include "can_port.hpp"
#include "fault_injector.hpp"
#include "hc_key_file.hpp"
#include "figures.hpp"
#include "plant_loop.hpp"
#include "scenario.hpp"
#include "rt_stats.hpp"
#include "summary.hpp"

namespace {

struct Args {
    std::string scenario, ifname = "vcan0", out, design, sampled_dc, mode = "lockstep", bus_log, lcm_url, controller = "unnamed", key_file;
    double timeout_s = 2.0, watchdog_s = 0.02, wait_controller_s = 30.0, max_wall_s = 0.0;
    long max_misses = 50;
    double fault_wait_s = 0.25;
    int controller_pid = 0;
    bool progress = false;
};

void write_csv(const std::string &path, const std::vector<hc::sim::StepRecord> &rec) {
    std::FILE *f = std::fopen(path.c_str(), "w");
    if (!f) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    std::fprintf(f, "t_s,q1_rad,q2_rad,qd1_rad_s,qd2_rad_s,x_m,z_m,xd_m,zd_m,fx_n,fz_n,fs_x_n,fs_z_n,"
                    "fd_x_n,fd_z_n,tau1_nm,tau2_nm,penetration_m,contact,fz_peak_n,answered,mode\n");
    for (const auto &r : rec) {
        std::fprintf(f, "%.4f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                        "%.9g,%.9g,%.9g,%d,%.9g,%d,%d\n",
                     r.t_s, r.truth.q_rad[0], r.truth.q_rad[1], r.truth.qd_rad_s[0], r.truth.qd_rad_s[1],
                     r.truth.tip_m[0], r.truth.tip_m[1], r.targets.x_m[0], r.targets.x_m[1],
                     r.truth.f_n[0], r.truth.f_n[1], r.sensed.f_n[0], r.sensed.f_n[1],
                     r.targets.f_n[0], r.targets.f_n[1], r.tau_applied_nm[0], r.tau_applied_nm[1],
                     r.truth.penetration_m, r.truth.in_contact ? 1 : 0, r.fz_peak_n, r.answered ? 1 : 0,
                     r.mode);
    }
    if (std::fclose(f) != 0) throw std::runtime_error(path + ": write failed");
}

#if HOSTSIM_WITH_LCM
// HC_TRUTH every control step (hostsim/telemetry/README.md): what only the simulation knows.
// HC_CONTROLLER and HC_BUS are not built here: every frame on the bus goes through hc_bridge
// (feed_bridge below), the decoder can2lcm runs on a real board or on this run's bus.log, so
// the simulation's channels are those of the hardware, message by message.
void publish_truth(hc_telem *tm, const hc::sim::Scenario &sc, const hc::sim::StepRecord &r) {
    hinfcontact_truth_t t{};
    t.step = r.k;
    t.t_s = r.t_s;
    for (int i = 0; i < 2; ++i) {
        t.q_rad[i] = r.truth.q_rad[i];
        t.qd_rad_s[i] = r.truth.qd_rad_s[i];
        t.tau_nm[i] = r.tau_applied_nm[i];
        t.f_contact_n[i] = r.truth.f_n[i];
        t.f_sensor_n[i] = r.sensed.f_n[i];
        t.f_d_n[i] = r.targets.f_n[i];
    }
    t.x_m = r.truth.tip_m[0];
    t.z_m = r.truth.tip_m[1];
    t.penetration_m = r.truth.penetration_m;
    t.in_contact = r.truth.in_contact;
    t.z_surface_m = sc.surface.z_m;
    t.x_d_m = r.targets.x_m[0];
    t.z_d_m = r.targets.x_m[1];
    t.fz_peak_n = r.fz_peak_n;
    hc_telem_publish_truth(tm, &t);
}

// One frame as the bus monitor received it (kernel time stamp), exactly as can2lcm's feed().
void feed_bridge(hc_telem *tm, hc_bridge *br, int64_t t_us, const hc_can_frame &f) {
    hinfcontact_controller_t ctl;
    hinfcontact_bus_t bus;
    const int due = hc_bridge_feed(br, t_us, &f, &ctl, &bus);
    if (due & HC_BRIDGE_BUS) hc_telem_publish_bus(tm, &bus);
    if (due & HC_BRIDGE_CONTROLLER) hc_telem_publish_controller(tm, &ctl);
}
#endif

// The fault run's figures (hostsim/faults/README.md), from this run's own records: what the
// injector did, when the first torque frame flagging FAULT came, the force excursion after the
// onset against the mean f_z of the 50 steps before it, whether contact held, and the step at
// which the plant applied zero torque (its watchdog) after the onset.
void add_fault_figures(hc::io::FlatJson &j, const hc::sim::Scenario &sc, const hc::io::FaultInjector &inj,
                       const hc::io::CanPort &port, const std::vector<hc::sim::StepRecord> &rec) {
    std::string kinds;
    for (size_t i = 0; i < inj.size(); ++i) {
        kinds += (kinds.empty() ? "" : "+") + inj.spec(i).kind;
        j.str("fault_" + std::to_string(i) + "_kind", inj.spec(i).kind);
        j.num("fault_" + std::to_string(i) + "_injected", static_cast<double>(inj.injected(i)));
        j.num("fault_" + std::to_string(i) + "_hit_steps", static_cast<double>(inj.hit_steps(i)));
    }
    const long onset = inj.onset_step();
    j.str("fault_kinds", kinds);
    j.num("fault_count", static_cast<double>(inj.size()));
    j.num("fault_onset_step", static_cast<double>(onset));
    j.num("fault_frames_injected", static_cast<double>(inj.total_injected()));
    j.num("torque_frames_injected_lost", static_cast<double>(port.stats().torque_injected_lost));
    j.num("cmd_fv_forged", static_cast<double>(port.stats().cmd_fv_forged));
    j.num("boot_epoch_changes", static_cast<double>(port.stats().epoch_changes));
    const long ff = port.stats().first_fault_frame_step;
    j.num("first_fault_frame_step", ff >= 0 ? static_cast<double>(ff) : NAN);
    j.num("reaction_steps", ff >= onset && onset >= 0 ? static_cast<double>(ff - onset + 1) : NAN);
    j.num("last_torque_mode", static_cast<double>(port.stats().last_torque_mode));
    j.num("last_torque_fault_flag", static_cast<double>(port.stats().last_torque_fault));
    double ref = 0.0;
    long nref = 0;
    for (const auto &r : rec)
        if (r.k >= onset - 50 && r.k < onset) {
            ref += r.truth.f_n[1];
            ++nref;
        }
    ref = nref ? ref / static_cast<double>(nref) : 0.0;
    double exc = 0.0;
    bool held = true, contact_before = nref > 0;
    long zero_step = -1, last_k = -1;
    for (const auto &r : rec) {
        if (r.k >= onset - 50 && r.k < onset && !r.truth.in_contact) contact_before = false;
        if (r.k < onset) continue;
        exc = std::max(exc, std::fabs(r.truth.f_n[1] - ref));
        exc = std::max(exc, std::fabs(r.fz_peak_n - std::fabs(ref)));
        if (!r.truth.in_contact || r.contact_losses > 0) held = false;
        if (zero_step < 0 && r.tau_applied_nm[0] == 0.0 && r.tau_applied_nm[1] == 0.0) zero_step = r.k;
        last_k = r.k;
    }
    j.num("fault_ref_fz_n", ref);
    j.num("peak_force_excursion_n", exc);
    j.boolean("contact_before_onset", contact_before);
    j.boolean("contact_held", contact_before && held && last_k >= onset);
    j.num("plant_zero_torque_step", zero_step >= 0 ? static_cast<double>(zero_step) : NAN);
    j.num("scenario_steps", std::round(sc.duration_s / sc.control_step_s));
    // A dropped surface: how far the tool went past where the surface was (below the contact
    // height of the tip over the old surface), its peak speed and when it came to rest (|v_z|
    // below 1 mm/s for the rest of the run), from the onset on.
    double drop = 0.0;
    for (size_t i = 0; i < inj.size(); ++i)
        if (inj.spec(i).kind == "surface_drop") drop += inj.spec(i).value;
    if (drop > 0.0 && onset >= 0) {
        const double z_contact = sc.surface.z_m + sc.tool_radius_m;
        double past = 0.0, vmax = 0.0;
        long last_moving = onset;
        for (const auto &s : rec) {
            if (s.k < onset) continue;
            past = std::max(past, z_contact - s.truth.tip_m[1]);
            const double v = std::fabs(s.truth.tip_vel_m_s[1]);
            vmax = std::max(vmax, v);
            if (v >= 1e-3) last_moving = s.k;
        }
        const bool rests = !rec.empty() && last_moving < rec.back().k;
        j.num("surface_drop_m", drop);
        j.num("surface_overshoot_m", past);
        j.num("surface_peak_speed_m_s", vmax);
        j.num("surface_rest_s", rests ? static_cast<double>(last_moving + 1 - onset) * sc.control_step_s : NAN);
    }
}

int run(const Args &a) {
    const hc::sim::Scenario sc = hc::sim::load_scenario(a.scenario);
    const std::string design = a.design.empty() ? sc.design : a.design;
    // The design's sampled DC data: its ts_s must be the scenario's control step (checked before
    // the run), and its sensitivities give the eq 8 prediction after it.
    std::string dc_path = a.sampled_dc.empty() ? "build/gen/" + design + "/sampled_dc.toml" : a.sampled_dc;
    std::unique_ptr<hc::sim::SampledDc> dc;
    struct stat dst;
    if (!a.sampled_dc.empty() || stat(dc_path.c_str(), &dst) == 0) {
        dc = std::make_unique<hc::sim::SampledDc>(hc::sim::load_sampled_dc(dc_path));
        hc::sim::check_design_step(sc, dc->ts_s, design);
    }
    if (mkdir(a.out.c_str(), 0777) != 0 && errno != EEXIST)
        throw std::runtime_error(a.out + ": cannot create output folder: " + std::strerror(errno));

    const std::array<uint8_t, 16> key = hc::can::read_key_file(a.key_file);
    hc_can_link link;
    const uint32_t ids[] = {HC_CAN_ID_TORQUE, HC_CAN_ID_HEARTBEAT, HC_CAN_ID_CMD_FV, HC_CAN_ID_TELEM_POS,
                            HC_CAN_ID_TELEM_FORCE, HC_CAN_ID_TELEM_COMP, HC_CAN_ID_TELEM_COUNTERS};
    const int rc = hc_can_link_open(&link, a.ifname.c_str(), ids, sizeof ids / sizeof ids[0]);
    if (rc == -ENODEV) throw std::runtime_error("no CAN interface " + a.ifname);
    if (rc == -EAFNOSUPPORT) throw std::runtime_error("this kernel has no CAN support (run inside tests/vm/with-vcan)");
    if (rc < 0) throw std::runtime_error("opening CAN interface " + a.ifname + ": " + std::strerror(-rc));
    hc::io::CanPort port(&link, key);
    if (a.wait_controller_s > 0.0) port.set_epoch_wait(a.wait_controller_s);
    // The scenario's [[fault]] entries (hostsim/faults/README.md), between packer and link.
    hc::io::FaultInjector injector(sc.faults, sc.control_step_s);
    if (!sc.faults.empty()) port.set_injector(&injector, a.controller_pid, a.fault_wait_s);

#if HOSTSIM_WITH_LCM
    hc_telem *tm = nullptr;
    if (!a.lcm_url.empty() && hc_telem_open(&tm, a.lcm_url.c_str()) < 0)
        throw std::runtime_error("cannot open LCM at " + a.lcm_url);
    // 128 KiB: on the heap, once, before the loop.
    std::unique_ptr<hc_bridge> bridge;
    if (tm) {
        bridge = std::make_unique<hc_bridge>();
        const hc_bridge_config bcfg = {HC_BRIDGE_DEFAULT_BUS_PERIOD_US, HC_BRIDGE_DEFAULT_WINDOW_US,
                                       HC_BRIDGE_DEFAULT_BITRATE_BPS};
        if (hc_bridge_init(bridge.get(), &bcfg) < 0) throw std::runtime_error("hc_bridge_init refused its configuration");
    }
    int64_t last_frame_us = -1;
#else
    if (!a.lcm_url.empty()) throw std::runtime_error("this hostsim was built without LCM telemetry");
#endif

    // Bus monitor: a second socket on the interface receives every frame on the bus (ours too:
    // SocketCAN loops sent frames back to the host's other sockets) in bus order, with kernel
    // time stamps. Each frame goes to the candump bus log (can/linux's logger) and through
    // hc_bridge to HC_CONTROLLER and HC_BUS; drained every step and at the end.
    hc_can_link logl;
    hc_candump_log blog;
    const bool logging = !a.bus_log.empty();
#if HOSTSIM_WITH_LCM
    const bool monitor = logging || tm != nullptr;
#else
    const bool monitor = logging;
#endif
    if (monitor) {
        int r = hc_can_link_open(&logl, a.ifname.c_str(), nullptr, 0);
        if (r < 0) throw std::runtime_error("opening the bus monitor on " + a.ifname + ": " + std::strerror(-r));
    }
    if (logging) {
        int r = hc_candump_open(&blog, a.bus_log.c_str(), a.ifname.c_str());
        if (r < 0) throw std::runtime_error(a.bus_log + ": cannot write the bus log: " + std::strerror(-r));
    }
    uint64_t logged = 0;
    // Drains what is queued, waiting at most linger_ms in all for frames still on their way
    // (bounded: the controller keeps sending heartbeats while idle).
    // drain(0) (every step): what is queued, but at most 256 frames, so a controller that keeps
    // sending faster than this host logs (realtime on a slow host) cannot hold the loop here; the
    // socket keeps the rest for the next step. drain(ms) (the end): until ms have passed.
    auto drain = [&](int linger_ms) {
        if (!monitor) return;
        const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(linger_ms);
        hc_can_frame f;
        int64_t t_ns;
        for (int n = 0; linger_ms > 0 || n < 256; ++n) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()).count();
            if (linger_ms > 0 && left <= 0) break;
            if (hc_can_link_recv(&logl, &f, &t_ns, left > 0 ? static_cast<int>(left) : 0) != 1) break;
            if (logging) {
                hc_candump_write(&blog, t_ns, &f);
                ++logged;
            }
#if HOSTSIM_WITH_LCM
            if (tm) {
                // the time base of the candump log (whole microseconds), so can2lcm on bus.log
                // gives the same messages, utime included
                last_frame_us = t_ns / 1000;
                hc_bridge_set_rx_overflow(bridge.get(), static_cast<int64_t>(logl.stats.rx_kernel_drops));
                feed_bridge(tm, bridge.get(), last_frame_us, f);
            }
#endif
        }
    };
    hc::sim::LoopOptions opt;
    opt.lockstep = a.mode == "lockstep";
    opt.lockstep_timeout_s = a.timeout_s;
    opt.watchdog_s = a.watchdog_s;
    opt.progress = a.progress;
    opt.startup_wait_s = a.wait_controller_s;
    opt.max_consecutive_misses = a.max_misses;
    opt.max_wall_s = a.max_wall_s;
    std::vector<hc::sim::StepRecord> rec;
    rec.reserve(static_cast<size_t>(sc.duration_s / sc.control_step_s) + 1);
    const auto t0 = std::chrono::steady_clock::now();
    const hc::sim::LoopResult res = hc::sim::run_plant(sc, port, opt, [&](const hc::sim::StepRecord &r) {
        rec.push_back(r);
        drain(0);
#if HOSTSIM_WITH_LCM
        if (tm) publish_truth(tm, sc, r);
#endif
    });
    drain(200);  // the last answers and anything still queued
    if (monitor) hc_can_link_close(&logl);
    if (logging) hc_candump_close(&blog);
#if HOSTSIM_WITH_LCM
    if (tm && last_frame_us >= 0) {  // the last, partial bus period (as can2lcm at a log's end)
        hinfcontact_bus_t bus;
        hc_bridge_bus(bridge.get(), last_frame_us, &bus);
        hc_telem_publish_bus(tm, &bus);
    }
    const uint64_t lcm_failed = tm ? hc_telem_close(tm, stderr) : 0;
#else
    const uint64_t lcm_failed = 0;
#endif
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    hc_can_link_stats ls = link.stats;
    hc_can_link_close(&link);

    write_csv(a.out + "/timeseries.csv", rec);
    if (!res.controller_answered && res.startup_resends > 0)
        std::fprintf(stderr, "hostsim: the controller never answered step 0 (%ld re-sends)\n", res.startup_resends);
    hc::sim::Figures f;
    std::string figures_error;
    try {
        f = hc::sim::compute_figures(sc, rec);
    } catch (const std::exception &e) {
        figures_error = e.what();
    }
    const hc::sim::Targets hold = [&] {
        hc::sim::Timeline tl(sc.setpoints, sc.control_step_s, sc.start_tip_m);
        return tl.at(std::lround(sc.figures.hold_end_s / sc.control_step_s) - 1);
    }();
    double predicted = NAN, predicted_true_xo = NAN;
    if (dc) {
        // Eq 8 in the controller's coordinates: it sees the surface where the quantized joint
        // angles put it (x_o + offset); the same with the true x_o is reported beside it.
        predicted = hc::sim::predict_force_ss_error_z(*dc, hold, res.contact_tip_z_m + f.seen_offset_z_m);
        predicted_true_xo = hc::sim::predict_force_ss_error_z(*dc, hold, res.contact_tip_z_m);
    } else {
        std::fprintf(stderr, "hostsim: %s not found: no eq 8 prediction and no check of the design's "
                             "control step (run `make gen`)\n", dc_path.c_str());
        dc_path.clear();
    }
    const long bad_k = hc::sim::first_non_finite_step(rec);
    const hc_can_e2e_counts *tq = hc_can_e2e_counts_of(&port.e2e(), HC_CAN_ID_TORQUE);
    uint64_t lost = 0, crc = 0;
    for (size_t i = 0; i < HC_CAN_N_MESSAGES; ++i) {
        lost += port.e2e().msg[i].lost;
        crc += port.e2e().msg[i].crc_errors;
    }
    hc::io::FlatJson j;
    j.str("scenario", sc.name);
    j.str("design", design);
    j.str("mode", a.mode);
    j.str("controller", a.controller);
    j.boolean("aborted", res.aborted);
    j.boolean("wall_limited", res.wall_limited);
    j.boolean("controller_answered_step0", res.controller_answered);
    j.str("figures_error", figures_error);
    j.num("stiffness_n_per_m", sc.surface.stiffness_n_per_m);
    j.num("contact_time_s", f.contact_time_s);
    j.num("bounces_after_first_contact", static_cast<double>(f.bounces_after_first_contact));
    j.num("impact_peak_force_n", f.impact_peak_force_n);
    j.num("force_final_n", f.force_final_n);
    j.num("force_overshoot_rel", f.force_overshoot_rel);
    j.num("force_settling_time_s", f.force_settling_time_s);
    j.num("force_ss_error_n", f.force_ss_error_n);
    j.num("predicted_force_ss_error_n", predicted);
    j.str("prediction_source", dc_path);
    j.num("predicted_force_ss_error_true_xo_n", predicted_true_xo);
    j.num("controller_view_offset_z_m", f.seen_offset_z_m);
    j.num("hold_fd_z_n", hold.f_n[1]);
    j.num("hold_zd_m", hold.x_m[1]);
    j.num("contact_tip_z_m", res.contact_tip_z_m);
    j.num("x_tracking_rms_m", f.x_tracking_rms_m);
    j.num("max_penetration_m", f.max_penetration_m);
    j.num("frames_sent", static_cast<double>(port.stats().frames_sent));
    j.num("frames_received", static_cast<double>(port.stats().frames_received));
    j.num("frames_lost", static_cast<double>(lost + ls.rx_kernel_drops + ls.tx_full));
    j.num("crc_errors", static_cast<double>(crc));
    j.num("deadline_misses", static_cast<double>(res.deadline_misses));
    j.num("torque_frames_ok", static_cast<double>(port.stats().torque_ok));
    j.num("torque_frames_late", static_cast<double>(port.stats().torque_stale));
    j.num("torque_frames_lost", tq ? static_cast<double>(tq->lost) : 0.0);
    j.num("watchdog_zeroed_steps", static_cast<double>(res.watchdog_zeroed_steps));
    j.num("steps", static_cast<double>(res.steps));
    j.num("startup_resends", static_cast<double>(res.startup_resends));
    j.num("bus_log_frames", static_cast<double>(logged));
    j.num("lcm_publish_failures", static_cast<double>(lcm_failed));
    j.num("duration_s", sc.duration_s);
    j.num("wall_time_s", wall_s);
    // Timing (plant_loop.hpp, rt_stats.hpp): null when there are no samples (period and wake
    // in lockstep; round trip when nothing was answered).
    std::string timing_line;
    auto timing = [&](const char *name, const std::vector<int64_t> &v) {
        const std::string k(name);
        if (v.empty()) {
            for (const char *p : {"_p50", "_p99", "_max"}) j.num(k + p, NAN);
            j.num(k + "_n", 0);
            return;
        }
        const hc::sim::TimingStats t = hc::sim::timing_stats(v);
        j.num(k + "_p50", t.p50_us);
        j.num(k + "_p99", t.p99_us);
        j.num(k + "_max", t.max_us);
        j.num(k + "_n", static_cast<double>(t.n));
        char b[160];
        std::snprintf(b, sizeof b, "%s%s p50 %.1f p99 %.1f max %.1f (n %ld)", timing_line.empty() ? "" : ", ",
                      name, t.p50_us, t.p99_us, t.max_us, t.n);
        timing_line += b;
    };
    timing("period_err_us", res.period_err_ns);
    timing("wake_late_us", res.wake_late_ns);
    timing("roundtrip_us", res.roundtrip_ns);
    j.num("first_non_finite_step", bad_k >= 0 ? static_cast<double>(bad_k) : NAN);
    if (!sc.faults.empty()) add_fault_figures(j, sc, injector, port, rec);
    j.write(a.out + "/summary.json");

    std::printf("hostsim %s (%s, %s, k = %g N/m): contact %.3f s, bounces %ld, peak %.2f N, "
                "overshoot %.1f %%, settling %.3f s, ss error %.4f N (predicted %.4f N), x rms %.2e m, "
                "frames sent %llu lost %llu crc %llu, misses %ld, %.1f s wall\n",
                sc.name.c_str(), design.c_str(), a.mode.c_str(), sc.surface.stiffness_n_per_m,
                f.contact_time_s, f.bounces_after_first_contact, f.impact_peak_force_n,
                100.0 * f.force_overshoot_rel, f.force_settling_time_s, f.force_ss_error_n, predicted,
                f.x_tracking_rms_m, static_cast<unsigned long long>(port.stats().frames_sent),
                static_cast<unsigned long long>(lost), static_cast<unsigned long long>(crc),
                res.deadline_misses, wall_s);
    if (!timing_line.empty()) std::printf("hostsim timing (%s): %s\n", a.mode.c_str(), timing_line.c_str());
    if (bad_k >= 0) {
        std::fprintf(stderr, "hostsim: the run diverged: non-finite state, force or torque at step %ld (t = %g s)\n",
                     bad_k, static_cast<double>(bad_k) * sc.control_step_s);
        return 1;
    }
    if (res.aborted || !figures_error.empty()) {
        std::fprintf(stderr, "hostsim: run incomplete%s%s\n", figures_error.empty() ? "" : ": ", figures_error.c_str());
        return 1;
    }
    return 0;
}

}  // namespace

int main(int argc, char **argv) {
    CLI::App app{"hostsim: ODE arm against a stiff surface, the plant of the HIL loop over CAN"};
    Args a;
    app.add_option("--scenario", a.scenario, "scenario TOML file")->required();
    app.add_option("--if", a.ifname, "CAN interface")->capture_default_str();
    app.add_option("--out", a.out, "output folder (timeseries.csv, summary.json)")->required();
    app.add_option("--design", a.design, "design name (default: the scenario's)");
    app.add_option("--sampled-dc", a.sampled_dc, "sampled_dc.toml of the design (default build/gen/<design>/)");
    auto *ls = app.add_flag("--lockstep", "wait for the torque answering each step (default)");
    auto *rt = app.add_flag("--realtime", "fixed-rate steps; late/missing torques counted, held, zeroed");
    ls->excludes(rt);
    app.add_option("--timeout-s", a.timeout_s, "lockstep: wait per step before counting a miss")->capture_default_str()
        ->check(CLI::Range(1e-4, 600.0));
    app.add_option("--watchdog-s", a.watchdog_s, "zero the torque after this long without an answer")->capture_default_str()
        ->check(CLI::Range(1e-4, 10.0));
    app.add_option("--wait-controller-s", a.wait_controller_s, "re-send step 0 until the controller answers, up to this long")->capture_default_str()
        ->check(CLI::Range(0.0, 3600.0));
    app.add_option("--max-wall-s", a.max_wall_s, "end the run after this much wall time from step 0 (0: never); summary.json says wall_limited")
        ->check(CLI::Range(0.0, 86400.0));
    app.add_option("--controller-label", a.controller, "what answers on the bus (recorded in summary.json)");
    app.add_option("--bus-log", a.bus_log, "write every frame on the bus to this candump log");
    app.add_option("--lcm-url", a.lcm_url, "publish truth, controller and bus telemetry to this LCM URL");
    app.add_flag("--progress", a.progress, "print progress on stderr");
    app.add_option("--max-misses", a.max_misses, "lockstep: end the run after this many consecutive unanswered steps (0: never)")->capture_default_str()
        ->check(CLI::Range(0L, 1000000000L));
    app.add_option("--fault-wait-s", a.fault_wait_s, "lockstep: wait for a step the fault injector made unanswerable")->capture_default_str()
        ->check(CLI::Range(0.0, 60.0));
    app.add_option("--controller-pid", a.controller_pid, "the controller's process, for kill_controller faults")
        ->check(CLI::Range(1, 4194304));
    app.add_option("--key-file", a.key_file, "operator-command key (16 raw bytes, HC_KEY_FILE; make links build/keys/hc_cmac.key to it): every command is signed with it")->required();
    if (const int rc = hc::cli::parse(app, "hostsim", argc, argv); rc >= 0) return rc;
    if (rt->count()) a.mode = "realtime";
    try {
        return run(a);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hostsim: error: %s\n", e.what());
        return 1;
    }
}
