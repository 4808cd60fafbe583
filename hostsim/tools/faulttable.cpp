// faulttable: the fault-injection table (hostsim/faults/README.md) from the runs themselves.
//   faulttable [--check] [--json OUT.json] [--miss-ms MS] [--fault-wait-s S] ROOT CASE.toml...
// For each case file (its `name` is the run folder ROOT/<name>/) it reads what the injector did
// (hostsim's summary.json: fault_*_injected), what the firmware counted and did (controller.log:
// fw-linux's "FAULT ... latched" line and its exit counters, sensor_e2e), what the plant saw
// (summary.json) and every frame on the bus (bus.log, candump), and prints one row per case:
// frames injected, detected (%), reaction (steps), peak force excursion (N), final state,
// contact held, lockouts, and for a surface drop the travel past the old surface. --json writes the same rows as a JSON array of objects. --check also checks each
// case's required outcome, its [expect] table (data in the case file, scenario.hpp
// FaultExpect), and prints PASS/FAIL lines; exit 1 if any failed. No fault kind is special here.
// Peak force excursion: the largest |f_z - f_z of the fault-free run| (ROOT/fault_base/, same
// scenario without faults, lockstep hence step-for-step comparable) from the onset on.
// Definitions (README): reaction_steps = steps from the onset to the step whose torque frame
// first carries FAULT (0: the answer to the faulty step itself); for kill_controller, to the
// plant's zero-torque watchdog; for kill_plant, the firmware's missed steps when it latched.
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include "hc_can_msgs.h"
#include "hc_candump.h"
}

#include "scenario.hpp"
#include "summary.hpp"

extern "C" {
#include "hc_cli.h"
#include "hc_input.h"
}
#include <sys/stat.h>

namespace {

using Kv = std::map<std::string, std::string>;

// A run's file, read once: a regular file of at most 256 MiB (a 3.7 s run's bus.log is about
// 1 MB); "" when it does not exist and is not required (a run that never wrote it).
std::string read_text(const std::string &path, bool required) {
    char *text = nullptr;
    size_t len = 0;
    const int rc = hc_input_read(path.c_str(), size_t{256} << 20, &text, &len);
    if (rc == -ENOENT && !required) return "";
    if (rc < 0) throw std::runtime_error(path + ": cannot read: " + hc_input_strerror(rc));
    std::string s(text, len);
    std::free(text);
    return s;
}

const char usage_text[] = "usage: faulttable [--check] [--json OUT.json] [--miss-ms MS] [--fault-wait-s S] ROOT CASE.toml...\n";

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A number in [lo, hi] for option flag, or a usage error.
double option_num(const char *flag, const char *v, double lo, double hi) {
    char *end = nullptr;
    const double d = std::strtod(v, &end);
    if (end == v || *end || !std::isfinite(d) || d < lo || d > hi)
        throw UsageError(std::string(flag) + ": expected a number in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "], got '" + v + "'");
    return d;
}

double num(const Kv &s, const std::string &k, double def = NAN) {
    auto it = s.find(k);
    if (it == s.end() || it->second == "null") return def;
    char *end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    return (end == it->second.c_str() || *end) ? def : v;
}

// The firmware's log (fw_linux.c): the first FAULT line and the exit counters.
struct FwLog {
    bool have_exit = false, have_fault = false;
    std::string fault_name;        // first latched
    long fault_step = -1, fault_missed = -1;
    double hold_tau[2] = {NAN, NAN};
    int exit_mode = -1, exit_fault = -1;
    std::map<std::string, double> e2e;  // sensor_e2e counters
    double held = NAN;
    int security_event = -1;       // the latched SECURITY event at exit (-1: no line)
    long lockouts = -1;            // verification lockouts started
};

FwLog read_fw(const std::string &path) {
    FwLog f;
    std::istringstream in(read_text(path, false));
    std::string line;
    while (std::getline(in, line)) {
        char name[40];
        long step, missed;
        double t0, t1;
        int mode, fault;
        if (!f.have_fault && std::sscanf(line.c_str(), "fw-linux: FAULT %39s latched at step %ld after %ld missed step(s); hold torque %lf %lf",
                                         name, &step, &missed, &t0, &t1) == 5) {
            f.have_fault = true;
            f.fault_name = name;
            f.fault_step = step;
            f.fault_missed = missed;
            f.hold_tau[0] = t0;
            f.hold_tau[1] = t1;
        } else if (std::sscanf(line.c_str(), "fw-linux: mode %d fault %d", &mode, &fault) == 2) {
            f.have_exit = true;
            f.exit_mode = mode;
            f.exit_fault = fault;
        } else if (line.rfind("fw-linux: sensor_e2e ", 0) == 0) {
            std::istringstream w(line.substr(std::strlen("fw-linux: sensor_e2e ")));
            std::string k;
            double v;
            while (w >> k >> v) f.e2e[k] = v;
        } else if (line.rfind("fw-linux: rx ", 0) == 0) {
            for (const char *k : {"cmds_forged", "cmds_stale", "cmds_throttled", "cmds_locked", "rx_dropped", "cmd_fv_forged"}) {
                const char *p = std::strstr(line.c_str(), (std::string(" ") + k + " ").c_str());
                if (p) f.e2e[k] = std::strtod(p + std::strlen(k) + 2, nullptr);
            }
        } else if (std::sscanf(line.c_str(), "fw-linux: security event %d lockouts %ld", &mode, &step) == 2) {
            f.security_event = mode;
            f.lockouts = step;
        } else if (line.rfind("fw-linux: steps ", 0) == 0) {
            const char *p = std::strstr(line.c_str(), " held ");
            if (p) f.held = std::strtod(p + 6, nullptr);
        }
    }
    return f;
}

// The gravity torque g(q) of the paper's arm (links 2 m, 1 kg, centres at 1 m; g = 9.81): the
// hold output's closed form, independent of the firmware's code.
void gravity(const double q[2], double g[2]) {
    const double m = 1.0, l1 = 2.0, lc = 1.0, grav = 9.81;
    const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
    g[1] = m * lc * grav * c12;
    g[0] = (m * lc + m * l1) * grav * c1 + g[1];
}

// Every frame on the bus: torque frames all valid and finite, the first with the fault flag
// (its torque and the joint angles of the sensor step before it), sensor steps seen.
struct BusLog {
    bool present = false;
    long lines = 0, bad_lines = 0, torque = 0, torque_bad = 0, torque_nonfinite = 0, sensor = 0;
    bool last_line_complete = true;
    bool have_fault_frame = false;
    double fault_tau[2] = {NAN, NAN}, fault_q[2] = {NAN, NAN};
    double last_q[2] = {NAN, NAN};   // of the last sensor frames on the bus
};

BusLog read_bus(const std::string &path) {
    BusLog b;
    const std::string text = read_text(path, false);
    if (text.empty()) return b;
    b.present = true;
    b.last_line_complete = text.back() == '\n';
    std::istringstream in(text);
    std::string line;
    double q[2] = {NAN, NAN};
    while (std::getline(in, line)) {
        ++b.lines;
        hc_candump_rec r;
        if (hc_candump_parse(line.c_str(), line.size(), &r) != 0) {
            ++b.bad_lines;
            continue;
        }
        const hc_can_frame &f = r.frame;
        if (f.id == HC_CAN_ID_SENSOR_1 || f.id == HC_CAN_ID_SENSOR_2) {
            // q of the genuine frames (range checked through the table's unpack of a pair is not
            // possible one frame at a time: take the raw 20-bit field, 1e-5 rad)
            int32_t raw = static_cast<int32_t>((f.data[1] >> 4) | (f.data[2] << 4) | (f.data[3] << 12));
            if (raw & 0x80000) raw -= 0x100000;
            // only angles the controller would take (|q| <= pi): an injected out-of-range q
            // never becomes its hold pose
            if (f.len == 8 && std::abs(raw) <= 314159) q[f.id == HC_CAN_ID_SENSOR_1 ? 0 : 1] = raw * 1e-5;
            ++b.sensor;
        } else if (f.id == HC_CAN_ID_TORQUE) {
            ++b.torque;
            hc_msg_torque m;
            if (hc_can_unpack_torque(&f, &m) != 0) {
                ++b.torque_bad;
                continue;
            }
            if (!std::isfinite(m.tau_nm[0]) || !std::isfinite(m.tau_nm[1])) ++b.torque_nonfinite;
            if (m.fault && !b.have_fault_frame) {
                b.have_fault_frame = true;
                b.fault_tau[0] = m.tau_nm[0];
                b.fault_tau[1] = m.tau_nm[1];
                b.fault_q[0] = q[0];
                b.fault_q[1] = q[1];
            }
        }
    }
    b.last_q[0] = q[0];
    b.last_q[1] = q[1];
    return b;
}

// f_z (truth, column fz_n) per step of a run's timeseries.csv; empty when there is none.
std::vector<double> read_fz(const std::string &path) {
    std::vector<double> fz;
    std::istringstream in(read_text(path, false));
    std::string line;
    int col = -1;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream ls(line);
        std::string c;
        while (std::getline(ls, c, ',')) cells.push_back(c);
        if (col < 0) {
            for (size_t i = 0; i < cells.size(); ++i)
                if (cells[i] == "fz_n") col = static_cast<int>(i);
            if (col < 0) throw std::runtime_error(path + ": no fz_n column");
            continue;
        }
        if (static_cast<int>(cells.size()) <= col) throw std::runtime_error(path + ": short row");
        fz.push_back(std::strtod(cells[col].c_str(), nullptr));
    }
    return fz;
}

const char *mode_name(int m) {
    switch (m) {
    case HC_MODE_DISABLED: return "DISABLED";
    case HC_MODE_ARMED: return "ARMED";
    case HC_MODE_RUNNING: return "RUNNING";
    case HC_MODE_FAULT: return "FAULT";
    default: return "?";
    }
}

struct Row {
    std::string name, kinds, final_state, fault_name, note;
    hc::sim::FaultExpect expect;
    double injected = NAN, detected_frames = NAN, detected_pct = NAN, reaction = NAN, excursion = NAN;
    int contact_held = -1;   // -1: not applicable
    bool recover = false, fault_in_run = false;
    int final_mode = -1;
    int hostsim_rc = -1;
    FwLog fw;
    BusLog bus;
    Kv sum;
    double fault_injected_of(const std::string &k) const {
        double n = 0;
        for (int i = 0; i < 8; ++i) {
            auto it = sum.find("fault_" + std::to_string(i) + "_kind");
            if (it == sum.end()) break;
            if (it->second == k || it->second == "\"" + k + "\"") n += num(sum, "fault_" + std::to_string(i) + "_injected", 0);
        }
        return n;
    }
};

double e2e(const FwLog &f, const char *k) {
    auto it = f.e2e.find(k);
    return it == f.e2e.end() ? NAN : it->second;
}

// The timing of the runs (faults-inner.sh): the firmware's plant watchdog period and hostsim's
// wait for a step the injector made unanswerable.
double g_miss_ms = 1000, g_fault_wait_s = 0.25;

// The fault-free run of fault_base.toml (faults-inner.sh runs it first): lockstep is
// deterministic, so a fault case's force is compared with it step by step.
std::vector<double> g_base_fz;

double plant_watchdog_bound() { return std::ceil(3e-3 * g_miss_ms / g_fault_wait_s) + 2; }

// The detection evidence of a case ([expect] detected_by, scenario.hpp): counters summed.
double detected_of(const Row &r, const hc::sim::FaultExpect &x) {
    double n = 0;
    for (const std::string &src : x.detected_by) {
        if (src.rfind("latch:", 0) == 0) {
            if (r.fault_in_run && r.fw.fault_name == src.substr(6)) n += r.injected;
        } else if (src.rfind("plant_event:", 0) == 0) {
            if (std::isfinite(num(r.sum, src.substr(12)))) n += 1;
        } else if (src.rfind("plant:", 0) == 0) {
            const double v = num(r.sum, src.substr(6));
            if (!std::isfinite(v)) throw std::runtime_error(r.name + ": detected_by " + src + ": not in summary.json");
            n += v;
        } else {
            const double v = e2e(r.fw, src.c_str());
            if (!std::isfinite(v)) throw std::runtime_error(r.name + ": detected_by " + src + ": no such counter in controller.log");
            n += v;
        }
    }
    return n;
}

Row build(const std::string &root, const std::string &case_file) {
    const hc::sim::Scenario sc = hc::sim::load_scenario(case_file);
    if (sc.faults.empty()) throw std::runtime_error(case_file + ": no [[fault]] entries");
    if (!sc.expect.present) throw std::runtime_error(case_file + ": no [expect] table (the required outcome)");
    Row r;
    r.name = sc.name;
    r.expect = sc.expect;
    const hc::sim::FaultExpect &x = r.expect;
    const std::string dir = root + "/" + sc.name;
    for (const auto &f : sc.faults) {
        r.kinds += (r.kinds.empty() ? "" : "+") + f.kind;
        if (f.kind == "recover") r.recover = true;
    }
    struct stat sst;
    if (stat((dir + "/summary.json").c_str(), &sst) == 0) r.sum = hc::io::FlatJson::load(dir + "/summary.json");
    r.fw = read_fw(dir + "/controller.log");
    r.bus = read_bus(dir + "/bus.log");
    const std::string rc = read_text(dir + "/hostsim.rc", false);
    r.hostsim_rc = rc.empty() ? -1 : std::atoi(rc.c_str());
    const FwLog &fw = r.fw;
    r.note = x.note;
    // A fault counts when a torque frame carrying it was on the bus during the run (the bus log
    // closes with hostsim); the firmware's own line names it. A latch after the run (its plant
    // watchdog, once hostsim stopped) is not this case's reaction. kill_plant: the firmware's line.
    r.fault_in_run = x.measure == "kill_plant" ? fw.have_fault : (fw.have_fault && r.bus.have_fault_frame);
    r.fault_name = r.fault_in_run ? fw.fault_name : "-";

    if (x.measure == "kill_plant") {
        // hostsim is dead: the firmware's own record is the evidence.
        r.injected = 1;
        r.reaction = fw.have_fault ? static_cast<double>(fw.fault_missed) : NAN;
        r.final_mode = fw.exit_mode;
        r.final_state = fw.have_exit ? std::string(mode_name(fw.exit_mode)) + (fw.exit_mode == HC_MODE_FAULT ? " " + r.fault_name : "")
                                     : "no exit summary";
    } else {
        if (r.sum.empty()) throw std::runtime_error(dir + "/summary.json: missing (the run did not finish)");
        r.injected = num(r.sum, "fault_frames_injected", 0) - r.fault_injected_of("recover");
        const double onset = num(r.sum, "fault_onset_step");
        // Peak force excursion: max |f_z(k) - f_z,baseline(k)| over the steps from the onset.
        const std::vector<double> fz = read_fz(dir + "/timeseries.csv");
        if (g_base_fz.empty()) throw std::runtime_error(root + "/fault_base/timeseries.csv: the fault-free run is missing");
        r.excursion = 0.0;
        for (size_t i = static_cast<size_t>(std::max(0.0, onset)); i < fz.size() && i < g_base_fz.size(); ++i)
            r.excursion = std::max(r.excursion, std::fabs(fz[i] - g_base_fz[i]));
        r.contact_held = r.sum.count("contact_held") ? (r.sum.at("contact_held") == "true") : -1;
        r.final_mode = static_cast<int>(num(r.sum, "last_torque_mode", -1));
        if (x.measure == "kill_controller") {
            r.injected = 1;
            const double z = num(r.sum, "plant_zero_torque_step");
            r.reaction = std::isfinite(z) ? z - onset : NAN;
            r.final_state = "controller dead; plant zero torque";
        } else {
            const double ff = num(r.sum, "first_fault_frame_step");
            r.reaction = std::isfinite(ff) ? ff - onset : NAN;
            r.final_state = std::string(mode_name(r.final_mode)) + (r.final_mode == HC_MODE_FAULT ? " " + r.fault_name : "");
        }
        if (r.recover) r.final_state += " (after clear)";
    }
    if (!x.detected_by.empty()) {
        r.detected_frames = std::min(r.injected, detected_of(r, x));
        if (r.injected > 0) r.detected_pct = 100.0 * r.detected_frames / r.injected;
    }
    return r;
}

std::string fmt(double v, const char *f) {
    if (!std::isfinite(v)) return "-";
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

// A surface-drop case: the tool's travel past where the surface was, its peak speed and the time
// to rest (hostsim's summary.json); "-" for the other cases.
std::string surface_cell(const Row &r) {
    const double o = num(r.sum, "surface_overshoot_m");
    if (!std::isfinite(o)) return "-";
    return fmt(1e3 * o, "%.2f") + " (peak " + fmt(num(r.sum, "surface_peak_speed_m_s"), "%.3f") + " m/s, at rest after " +
           fmt(num(r.sum, "surface_rest_s"), "%.2f") + " s)";
}

std::string jnum(double v) {
    if (!std::isfinite(v)) return "null";
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

std::string jstr(const std::string &s) {
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') o += '\\';
        o += c;
    }
    return o + "\"";
}

int checks_failed = 0;
void check(bool ok, const Row &r, const std::string &what, const std::string &got) {
    std::printf("%s %s: %s (got %s)\n", ok ? "PASS" : "FAIL", r.name.c_str(), what.c_str(), got.c_str());
    if (!ok) ++checks_failed;
}

// The case's required outcome ([expect], hostsim/faults/README.md), plus what every run must
// show: a readable bus log, valid finite torque frames, and the gravity hold in the first FAULT
// frame.
void check_row(const Row &r) {
    const hc::sim::FaultExpect &x = r.expect;
    check(r.bus.present && r.bus.bad_lines == 0 && r.bus.last_line_complete, r, "bus.log readable line by line",
          std::to_string(r.bus.lines) + " lines, " + std::to_string(r.bus.bad_lines) + " bad");
    check(r.bus.torque > 0 && r.bus.torque_bad == 0 && r.bus.torque_nonfinite == 0, r,
          "every torque frame valid and finite", std::to_string(r.bus.torque) + " frames, " +
              std::to_string(r.bus.torque_bad + r.bus.torque_nonfinite) + " bad");
    check(r.hostsim_rc == x.hostsim_exit, r, "hostsim exit status " + std::to_string(x.hostsim_exit),
          std::to_string(r.hostsim_rc));
    if (std::isfinite(x.detected_pct_min))
        check(r.injected > 0 && r.detected_pct >= x.detected_pct_min, r,
              "injected faults detected and counted (>= " + fmt(x.detected_pct_min, "%.0f") + " %)",
              fmt(r.detected_frames, "%.0f") + " of " + fmt(r.injected, "%.0f"));
    if (!x.final_mode.empty())
        check(mode_name(r.final_mode) == x.final_mode, r, "final mode " + x.final_mode, mode_name(r.final_mode));
    if (!x.fault.empty()) {
        const std::string got = r.fault_in_run ? r.fault_name : "none";
        check(got == x.fault, r, "fault latched during the run: " + x.fault, got);
    }
    if (std::isfinite(x.overshoot_max_m)) {
        const double o = num(r.sum, "surface_overshoot_m");
        check(o <= x.overshoot_max_m, r, "tool past the old surface <= " + fmt(1e3 * x.overshoot_max_m, "%g") + " mm",
              std::isfinite(o) ? fmt(1e3 * o, "%.2f") + " mm, peak speed " + fmt(num(r.sum, "surface_peak_speed_m_s"), "%.3f") +
                                     " m/s, at rest after " + fmt(num(r.sum, "surface_rest_s"), "%.3f") + " s"
                               : std::string("no surface_overshoot_m"));
    }
    if (std::isfinite(x.excursion_max_n))
        check(r.excursion <= x.excursion_max_n, r, "peak force excursion <= " + fmt(x.excursion_max_n, "%g") + " N",
              fmt(r.excursion, "%.3f") + " N");
    if (x.contact_held >= 0)
        check(r.contact_held == x.contact_held, r, std::string("contact held: ") + (x.contact_held ? "yes" : "no"),
              r.contact_held < 0 ? "-" : (r.contact_held ? "yes" : "no"));
    const double rmax = x.reaction_max_watchdog ? plant_watchdog_bound() : x.reaction_max_steps;
    if (std::isfinite(x.reaction_min_steps) || std::isfinite(rmax)) {
        const double lo = std::isfinite(x.reaction_min_steps) ? x.reaction_min_steps : 0;
        const double hi = std::isfinite(rmax) ? rmax : INFINITY;
        check(r.reaction >= lo && r.reaction <= hi, r,
              "reaction within " + fmt(lo, "%.0f") + ".." + fmt(hi, "%.0f") + " steps" +
                  (x.reaction_max_watchdog ? " (plant watchdog: 3 x miss-ms / fault-wait + 2)" : ""),
              fmt(r.reaction, "%.0f"));
    }
    if (r.fault_in_run && x.measure != "kill_plant") {
        // Safe output in the FAULT frame: gravity hold of the joint angles of the step before.
        double g[2];
        gravity(r.bus.fault_q, g);
        const double e = std::max(std::fabs(g[0] - r.bus.fault_tau[0]), std::fabs(g[1] - r.bus.fault_tau[1]));
        check(r.bus.have_fault_frame && e <= 0.5, r, "the first FAULT torque frame is the gravity hold g(q) (closed form, 0.5 N m)",
              fmt(r.bus.fault_tau[0], "%.3f") + ", " + fmt(r.bus.fault_tau[1], "%.3f") + " vs " + fmt(g[0], "%.3f") + ", " + fmt(g[1], "%.3f"));
    }
    if (x.security_event == 1 || r.fw.security_event >= 0)   // a killed firmware prints no line
        check(r.fw.security_event == x.security_event, r,
              std::string("SECURITY event ") + (x.security_event ? "latched" : "not latched"),
              r.fw.security_event < 0 ? "no security line" : (r.fw.security_event ? "latched, " : "not latched, ") + std::to_string(r.fw.lockouts) + " lockouts");
    if (x.fw_missed_steps >= 0)
        check(r.fw.have_fault && r.fw.fault_missed == x.fw_missed_steps, r,
              "the firmware latched after " + std::to_string(x.fw_missed_steps) + " missed steps",
              r.fw.have_fault ? r.fw.fault_name + " after " + std::to_string(r.fw.fault_missed) : "no latch");
    if (!x.fw_exit_mode.empty())
        check(r.fw.have_exit && mode_name(r.fw.exit_mode) == x.fw_exit_mode, r, "the firmware exits in " + x.fw_exit_mode,
              r.fw.have_exit ? mode_name(r.fw.exit_mode) : "no exit summary");
    if (x.fw_hold_gravity) {
        // The hold output it commanded: gravity hold at the last pose on the bus.
        double g[2];
        const double q[2] = {r.bus.last_q[0], r.bus.last_q[1]};
        gravity(q, g);
        const double e = std::max(std::fabs(g[0] - r.fw.hold_tau[0]), std::fabs(g[1] - r.fw.hold_tau[1]));
        check(std::isfinite(e) && e <= 0.5, r, "its hold torque is g(q) at the last sensed pose (0.5 N m)",
              fmt(r.fw.hold_tau[0], "%.3f") + ", " + fmt(r.fw.hold_tau[1], "%.3f") + " vs " + fmt(g[0], "%.3f") + ", " + fmt(g[1], "%.3f"));
    }
}

}  // namespace

int main(int argc, char **argv) {
    if (hc_cli_info(argc, argv, "faulttable", usage_text)) return 0;
    try {
        bool do_check = false;
        std::string json, root;
        std::vector<std::string> cases;
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            if (a == "--check") do_check = true;
            else if (a == "--json" && i + 1 < argc) json = argv[++i];
            else if (a == "--miss-ms" && i + 1 < argc) g_miss_ms = option_num("--miss-ms", argv[++i], 0.001, 1e6);
            else if (a == "--fault-wait-s" && i + 1 < argc) g_fault_wait_s = option_num("--fault-wait-s", argv[++i], 0, 60);
            else if (!a.empty() && a[0] == '-') throw UsageError("unknown or incomplete option '" + a + "'");
            else if (root.empty()) root = a;
            else cases.push_back(a);
        }
        if (root.empty() || cases.empty()) throw UsageError("give ROOT and at least one CASE.toml");
        g_base_fz = read_fz(root + "/fault_base/timeseries.csv");
        std::vector<Row> rows;
        for (const auto &c : cases) rows.push_back(build(root, c));
        std::printf("| case | fault | frames injected | detected (%%) | reaction (steps) | peak force excursion (N) | final state | contact held | lockouts | past the old surface (mm) |\n");
        std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
        for (const auto &r : rows)
            std::printf("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", r.name.c_str(), r.kinds.c_str(),
                        fmt(r.injected, "%.0f").c_str(),
                        std::isfinite(r.detected_pct) ? fmt(r.detected_pct, "%.0f").c_str() : ("n/a (" + (r.note.empty() ? "not measured" : r.note) + ")").c_str(),
                        fmt(r.reaction, "%.0f").c_str(), fmt(r.excursion, "%.2f").c_str(), r.final_state.c_str(),
                        r.contact_held < 0 ? "-" : (r.contact_held ? "y" : "n"),
                        r.fw.lockouts < 0 ? "-" : (std::to_string(r.fw.lockouts) + (r.fw.security_event == 1 ? " (SECURITY)" : "")).c_str(),
                        surface_cell(r).c_str());
        if (!json.empty()) {
            std::ofstream o(json);
            if (!o) throw std::runtime_error(json + ": cannot write");
            o << "[\n";
            for (size_t i = 0; i < rows.size(); ++i) {
                const Row &r = rows[i];
                o << "  {\"case\": " << jstr(r.name) << ", \"fault\": " << jstr(r.kinds)
                  << ", \"frames_injected\": " << jnum(r.injected) << ", \"detected_pct\": " << jnum(r.detected_pct)
                  << ", \"reaction_steps\": " << jnum(r.reaction) << ", \"peak_force_excursion_n\": " << jnum(r.excursion)
                  << ", \"final_state\": " << jstr(r.final_state) << ", \"contact_held\": "
                  << (r.contact_held < 0 ? "null" : (r.contact_held ? "true" : "false"))
                  << ", \"fault_latched\": " << jstr(r.fault_name) << ", \"lockouts\": " << jnum(r.fw.lockouts < 0 ? NAN : r.fw.lockouts)
                  << ", \"security_event\": " << (r.fw.security_event < 0 ? "null" : (r.fw.security_event ? "true" : "false"))
                  << ", \"surface_overshoot_m\": " << jnum(num(r.sum, "surface_overshoot_m"))
                  << ", \"surface_peak_speed_m_s\": " << jnum(num(r.sum, "surface_peak_speed_m_s"))
                  << ", \"surface_rest_s\": " << jnum(num(r.sum, "surface_rest_s"))
                  << ", \"note\": " << jstr(r.note) << "}"
                  << (i + 1 < rows.size() ? "," : "") << "\n";
            }
            o << "]\n";
            if (!o) throw std::runtime_error(json + ": write failed");
        }
        if (do_check) {
            std::printf("\n");
            for (const auto &r : rows) check_row(r);
            return checks_failed ? 1 : 0;
        }
        return 0;
    } catch (const UsageError &e) {
        return hc_cli_usage_error("faulttable", usage_text, e.what());
    } catch (const std::exception &e) {
        std::fprintf(stderr, "faulttable: error: %s\n", e.what());
        return 1;
    }
}
