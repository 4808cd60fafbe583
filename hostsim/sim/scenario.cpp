// scenario.cpp: TOML scenario reader (see scenario.hpp). Every key is checked against the
// tables' known keys, so a typo is an error rather than a silently ignored setting.
#include "scenario.hpp"

#include "../../codegen/lib/toml_checked.hpp"  // toml++ with its internal checks as exceptions

#include "../../codegen/lib/toml_precheck.hpp"  // shared with the spec reader

extern "C" {
#include "hc_input.h"
}

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

namespace hc::sim {
namespace {

struct Ctx {
    std::string path;
    [[noreturn]] void fail(const toml::source_region &where, const std::string &what) const {
        std::ostringstream os;
        // A key read from a `base` file names that file.
        os << (where.path && !where.path->empty() ? *where.path : path) << ":" << where.begin.line << ": " << what;
        throw std::runtime_error(os.str());
    }
    [[noreturn]] void fail(const std::string &what) const {
        throw std::runtime_error(path + ": " + what);
    }
};

void check_keys(const Ctx &c, const toml::table &t, const std::string &name,
                const std::set<std::string> &known) {
    for (auto &&[k, v] : t) {
        if (!known.count(std::string(k.str())))
            c.fail(v.source(), "unknown key '" + std::string(k.str()) + "' in " + name);
    }
}

double num(const Ctx &c, const toml::node &n, const std::string &key) {
    if (auto d = n.value_exact<double>()) return *d;
    if (auto i = n.value_exact<int64_t>()) return static_cast<double>(*i);
    c.fail(n.source(), "'" + key + "' must be a number");
}

// Reads an optional number; keeps def when absent. Checks finiteness and lo <= v (<= hi).
double get_num(const Ctx &c, const toml::table &t, const std::string &key, double def,
               double lo = -INFINITY, double hi = INFINITY, bool lo_open = false) {
    const toml::node *n = t.get(key);
    if (!n) return def;
    const double v = num(c, *n, key);
    if (!std::isfinite(v)) c.fail(n->source(), "'" + key + "' must be finite");
    if (v < lo || v > hi || (lo_open && v == lo)) {
        std::ostringstream os;
        os << "'" << key << "' = " << v << " is out of range " << (lo_open ? "(" : "[") << lo
           << ", " << hi << "]";
        c.fail(n->source(), os.str());
    }
    return v;
}

double req_num(const Ctx &c, const toml::table &t, const std::string &key, const std::string &tname,
               double lo = -INFINITY, double hi = INFINITY, bool lo_open = false) {
    if (!t.get(key)) c.fail(t.source(), "missing key '" + key + "' in " + tname);
    return get_num(c, t, key, 0.0, lo, hi, lo_open);
}

Vec2 get_vec2(const Ctx &c, const toml::table &t, const std::string &key, Vec2 def, double lo, double hi) {
    const toml::node *n = t.get(key);
    if (!n) return def;
    const toml::array *a = n->as_array();
    if (!a || a->size() != 2) c.fail(n->source(), "'" + key + "' must be an array of 2 numbers");
    Vec2 v{num(c, *a->get(0), key), num(c, *a->get(1), key)};
    if (!std::isfinite(v[0]) || !std::isfinite(v[1])) c.fail(n->source(), "'" + key + "' must be finite");
    for (double x : v)
        if (x < lo || x > hi) {
            std::ostringstream os;
            os << "'" << key << "' entry " << x << " is out of range [" << lo << ", " << hi << "]";
            c.fail(n->source(), os.str());
        }
    return v;
}

std::string get_str(const Ctx &c, const toml::table &t, const std::string &key, const std::string &def) {
    const toml::node *n = t.get(key);
    if (!n) return def;
    auto s = n->value_exact<std::string>();
    if (!s) c.fail(n->source(), "'" + key + "' must be a string");
    return *s;
}

const toml::table *sub(const Ctx &c, const toml::table &t, const std::string &key) {
    const toml::node *n = t.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) c.fail(n->source(), "'" + key + "' must be a table");
    return n->as_table();
}

// base's keys overridden by over's, tables merged recursively, arrays replaced whole.
void overlay(toml::table &base, const toml::table &over) {
    for (auto &&[k, v] : over) {
        toml::node *b = base.get(k);
        if (b && b->is_table() && v.is_table()) {
            overlay(*b->as_table(), *v.as_table());
        } else {
            base.insert_or_assign(k, v);
        }
    }
}

toml::table parse_table(const std::string &text, const std::string &path) {
    // ASCII first, then the header check (codegen/lib/toml_precheck.hpp: inputs on which toml++ 3.3
    // aborts or reaches undefined behaviour, found by tests/hostsim/fuzz_scenario.cpp).
    for (const hc::TomlPrecheckError &pe : {hc::toml_ascii_check(text, "scenario"), hc::toml_precheck(text)})
        if (pe.failed)
            throw std::runtime_error(path + ":" + std::to_string(pe.line) + ": TOML syntax error: " + pe.message);
    try {
        return toml::parse(text, path);
    } catch (const toml::parse_error &e) {
        std::ostringstream os;
        os << path << ":" << e.source().begin.line << ": TOML syntax error: " << e.description();
        throw std::runtime_error(os.str());
    } catch (const hc::TomlInternalError &e) {
        throw std::runtime_error(path + ": TOML syntax error: " + e.what());
    }
}

std::string read_text(const std::string &path) {
    // Regular files only, read once, at most kMaxScenarioBytes: `base = "/dev/zero"` (or a FIFO,
    // a folder) would read forever or block (can/linux/hc_input.h).
    char *text = nullptr;
    size_t len = 0;
    const int rc = hc_input_read(path.c_str(), kMaxScenarioBytes, &text, &len);
    if (rc == -EFBIG)
        throw std::runtime_error(path + ": cannot open scenario file (larger than " +
                                 std::to_string(kMaxScenarioBytes) + " bytes)");
    if (rc < 0) throw std::runtime_error(path + ": cannot open scenario file (" + hc_input_strerror(rc) + ")");
    std::string s(text, len);
    std::free(text);
    return s;
}

toml::table resolve(const std::string &text, const std::string &path, int depth) {
    toml::table t = parse_table(text, path);
    const toml::node *b = t.get("base");
    if (!b) return t;
    if (depth > 4) throw std::runtime_error(path + ": 'base' nests deeper than 4 files");
    auto name = b->value_exact<std::string>();
    if (!name) {
        std::ostringstream os;
        os << path << ":" << b->source().begin.line << ": 'base' must be a string";
        throw std::runtime_error(os.str());
    }
    const auto slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    const std::string bpath = (!name->empty() && (*name)[0] == '/') ? *name : dir + *name;
    toml::table merged = resolve(read_text(bpath), bpath, depth + 1);
    t.erase("base");
    merged.erase("name");
    merged.erase("description");
    overlay(merged, t);
    return merged;
}

void parse_faults(const Ctx &c, const toml::table &t, Scenario &s) {
    const toml::node *fn = t.get("fault");
    if (!fn) return;
    const toml::array *arr = fn->as_array();
    if (!arr || !arr->is_array_of_tables()) c.fail(fn->source(), "'fault' must be an array of tables [[fault]]");
    if (arr->size() > kMaxFaults)
        c.fail(fn->source(), "[[fault]]: " + std::to_string(arr->size()) + " entries; at most " + std::to_string(kMaxFaults));
    for (const toml::node &n : *arr) {
        const toml::table &e = *n.as_table();
        check_keys(c, e, "[[fault]]", {"kind", "t_s", "duration_s", "count", "probability", "steps",
                                       "per_step", "value", "frame", "seed"});
        FaultSpec f;
        f.line = static_cast<int>(e.source().begin.line);
        if (!e.get("kind")) c.fail(e.source(), "missing key 'kind' in [[fault]]");
        f.kind = get_str(c, e, "kind", "");
        const auto &kinds = fault_kinds();
        if (std::find(kinds.begin(), kinds.end(), f.kind) == kinds.end()) {
            std::string list;
            for (const auto &k : kinds) list += (list.empty() ? "" : ", ") + k;
            c.fail(e.get("kind")->source(), "unknown fault kind '" + f.kind + "' (known: " + list + ")");
        }
        f.t_s = req_num(c, e, "t_s", "[[fault]]", 0.0, s.duration_s);
        if (e.get("duration_s") && e.get("count"))
            c.fail(e.source(), "[[fault]] takes 'duration_s' or 'count', not both");
        f.duration_s = get_num(c, e, "duration_s", 0.0, 0.0, s.duration_s);
        f.count = static_cast<long>(get_num(c, e, "count", 1.0, 1.0, 1e6));
        if (e.get("count") && f.count != get_num(c, e, "count", 1.0))
            c.fail(e.get("count")->source(), "'count' must be a whole number");
        f.probability = get_num(c, e, "probability", 1.0, 0.0, 1.0);
        f.steps = static_cast<long>(get_num(c, e, "steps", 1.0, 1.0, 50.0));
        f.per_step = static_cast<long>(get_num(c, e, "per_step", 1.0, 1.0, 64.0));
        f.value = get_num(c, e, "value", 0.0);
        f.frame = get_str(c, e, "frame", "both");
        if (f.frame != "both" && f.frame != "s1" && f.frame != "s2")
            c.fail(e.get("frame")->source(), "'frame' must be \"both\", \"s1\" or \"s2\"");
        f.seed = static_cast<unsigned long long>(get_num(c, e, "seed", 1.0, 0.0, 9007199254740992.0));
        if (f.kind == "surface_drop" && !(f.value > 0.0 && f.value <= 1.0))
            c.fail(e.source(), "[[fault]] surface_drop: 'value' (the drop in m) must be in (0, 1]");
        if ((f.kind == "spike" || f.kind == "range") && !e.get("value"))
            c.fail(e.source(), "[[fault]] kind '" + f.kind + "' needs 'value'");
        if (f.kind == "range" && std::fabs(f.value) <= 3.14159265358979)
            c.fail(e.get("value")->source(), "[[fault]] range: 'value' (q2 in rad) must be outside [-pi, pi]");
        if (f.kind == "stale_counter" && f.steps > 7)
            c.fail(e.get("steps")->source(), "[[fault]] stale_counter: 'steps' must be 1..7 (a 4-bit counter)");
        s.faults.push_back(f);
    }
}

std::vector<std::string> get_str_list(const Ctx &c, const toml::table &t, const std::string &key) {
    std::vector<std::string> out;
    const toml::node *n = t.get(key);
    if (!n) return out;
    const toml::array *a = n->as_array();
    if (!a) c.fail(n->source(), "'" + key + "' must be an array of strings");
    for (const toml::node &e : *a) {
        auto v = e.value_exact<std::string>();
        if (!v || v->empty()) c.fail(e.source(), "'" + key + "' must be an array of non-empty strings");
        out.push_back(*v);
    }
    return out;
}

void parse_expect(const Ctx &c, const toml::table &t, Scenario &s) {
    const toml::table *e = sub(c, t, "expect");
    if (!e) return;
    check_keys(c, *e, "[expect]", {"measure", "detected_by", "detected_pct_min", "final_mode", "fault",
                                   "excursion_max_n", "overshoot_max_m", "contact_held", "reaction_min_steps",
                                   "reaction_max_steps", "hostsim_exit", "fw_exit_mode",
                                   "fw_missed_steps", "fw_hold_gravity", "security_event", "note"});
    FaultExpect &x = s.expect;
    x.present = true;
    x.line = static_cast<int>(e->source().begin.line);
    x.measure = get_str(c, *e, "measure", "run");
    if (x.measure != "run" && x.measure != "kill_controller" && x.measure != "kill_plant")
        c.fail(e->get("measure")->source(), "[expect] measure must be \"run\", \"kill_controller\" or \"kill_plant\"");
    x.detected_by = get_str_list(c, *e, "detected_by");
    x.detected_pct_min = get_num(c, *e, "detected_pct_min", NAN, 0.0, 100.0);
    const std::set<std::string> modes = {"", "DISABLED", "ARMED", "RUNNING", "FAULT"};
    x.final_mode = get_str(c, *e, "final_mode", "");
    x.fw_exit_mode = get_str(c, *e, "fw_exit_mode", "");
    for (const char *k : {"final_mode", "fw_exit_mode"})
        if (!modes.count(get_str(c, *e, k, "")))
            c.fail(e->get(k)->source(), std::string("[expect] ") + k + " must be DISABLED, ARMED, RUNNING or FAULT");
    x.fault = get_str(c, *e, "fault", "");
    x.excursion_max_n = get_num(c, *e, "excursion_max_n", NAN, 0.0);
    x.overshoot_max_m = get_num(c, *e, "overshoot_max_m", NAN, 0.0);
    if (const toml::node *n = e->get("contact_held")) {
        auto b = n->value_exact<bool>();
        if (!b) c.fail(n->source(), "'contact_held' must be true or false");
        x.contact_held = *b ? 1 : 0;
    }
    x.reaction_min_steps = get_num(c, *e, "reaction_min_steps", NAN, 0.0);
    if (const toml::node *n = e->get("reaction_max_steps")) {
        if (n->value_exact<std::string>()) {
            if (*n->value_exact<std::string>() != "watchdog")
                c.fail(n->source(), "'reaction_max_steps' must be a number or \"watchdog\"");
            x.reaction_max_watchdog = true;
        } else {
            x.reaction_max_steps = get_num(c, *e, "reaction_max_steps", NAN, 0.0);
        }
    }
    x.hostsim_exit = static_cast<int>(get_num(c, *e, "hostsim_exit", 0.0, 0.0, 255.0));
    x.fw_missed_steps = static_cast<long>(get_num(c, *e, "fw_missed_steps", -1.0, -1.0, 1e6));
    if (const toml::node *n = e->get("fw_hold_gravity")) {
        auto b = n->value_exact<bool>();
        if (!b) c.fail(n->source(), "'fw_hold_gravity' must be true or false");
        x.fw_hold_gravity = *b;
    }
    if (const toml::node *n = e->get("security_event")) {
        auto b = n->value_exact<bool>();
        if (!b) c.fail(n->source(), "'security_event' must be true or false");
        x.security_event = *b ? 1 : 0;
    }
    x.note = get_str(c, *e, "note", "");
}

}  // namespace

const std::vector<std::string> &fault_kinds() {
    static const std::vector<std::string> k = {
        "sensor_loss", "sensor_burst", "torque_loss", "delay", "jitter", "duplicate", "reorder",
        "crc", "length", "stale_counter", "jump_counter", "unknown_id", "flood", "nan", "inf",
        "range", "spike", "frozen", "kill_controller", "kill_plant", "recover", "stale_cmd",
        "replayed_cmd", "forged_cmd", "restart_replay", "forged_cmd_fv", "surface_drop"};
    return k;
}

Scenario parse_scenario(const std::string &text, const std::string &path) {
    const Ctx c{path};
    const toml::table t = resolve(text, path, 0);
    check_keys(c, t, "the top level",
               {"name", "description", "design", "duration_s", "sim", "arm", "tool", "surface",
                "sensors", "setpoint", "figures", "fault", "expect"});
    Scenario s;
    s.source_path = path;
    s.name = get_str(c, t, "name", "");
    if (s.name.empty()) c.fail("missing key 'name'");
    for (char ch : s.name)
        if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'))
            c.fail(t.get("name")->source(), "'name' may hold only letters, digits, '_' and '-'");
    s.description = get_str(c, t, "description", "");
    s.design = get_str(c, t, "design", "lee_yae_example");
    s.duration_s = req_num(c, t, "duration_s", "the top level", 0.0, 3600.0, true);

    if (const toml::table *sim = sub(c, t, "sim")) {
        check_keys(c, *sim, "[sim]", {"control_step_s", "physics_step_s"});
        s.control_step_s = get_num(c, *sim, "control_step_s", s.control_step_s, 0.0, 0.1, true);
        s.physics_step_s = get_num(c, *sim, "physics_step_s", s.physics_step_s, kMinPhysicsStepS, 1e-3);
    }
    const double ratio = s.control_step_s / s.physics_step_s;
    if (std::fabs(ratio - std::round(ratio)) > 1e-9 * ratio)
        c.fail("[sim] control_step_s must be a whole multiple of physics_step_s");
    // The work a scenario may ask for: physics substeps in all (ODE world steps).
    if (s.duration_s / s.physics_step_s > kMaxPhysicsSubsteps) {
        std::ostringstream os;
        os << "duration_s / [sim] physics_step_s = " << s.duration_s / s.physics_step_s
           << " physics steps; at most " << kMaxPhysicsSubsteps << " (a shorter run or a coarser step)";
        c.fail(os.str());
    }
    if (s.duration_s / s.control_step_s > kMaxControlSteps) {
        std::ostringstream os;
        os << "duration_s / [sim] control_step_s = " << s.duration_s / s.control_step_s
           << " control steps; at most " << kMaxControlSteps << " (each is recorded)";
        c.fail(os.str());
    }
    if (const toml::table *arm = sub(c, t, "arm")) {
        check_keys(c, *arm, "[arm]", {"start_m"});
        s.start_tip_m = get_vec2(c, *arm, "start_m", s.start_tip_m, -INFINITY, INFINITY);
    }
    if (const toml::table *tool = sub(c, t, "tool")) {
        check_keys(c, *tool, "[tool]", {"radius_m"});
        s.tool_radius_m = get_num(c, *tool, "radius_m", s.tool_radius_m, 0.0, 0.5, true);
    }
    const toml::table *surf = sub(c, t, "surface");
    if (!surf) c.fail("missing table [surface]");
    check_keys(c, *surf, "[surface]", {"z_m", "stiffness_n_per_m", "damping_n_s_per_m", "friction_mu"});
    s.surface.z_m = req_num(c, *surf, "z_m", "[surface]");
    s.surface.stiffness_n_per_m = get_num(c, *surf, "stiffness_n_per_m", 1e5, 0.0, 1e9, true);
    s.surface.damping_n_s_per_m = get_num(c, *surf, "damping_n_s_per_m", 0.0, 0.0, 1e7);
    s.surface.friction_mu = get_num(c, *surf, "friction_mu", 0.0, 0.0, 10.0);

    if (const toml::table *sen = sub(c, t, "sensors")) {
        check_keys(c, *sen, "[sensors]", {"q_quantum_rad", "q_noise_rad", "qd_noise_rad_s",
                                          "f_noise_n", "f_bias_n", "f_lowpass_hz", "seed"});
        SensorModel &m = s.sensors;
        m.q_quantum_rad = get_num(c, *sen, "q_quantum_rad", 0.0, 0.0, 0.1);
        m.q_noise_rad = get_num(c, *sen, "q_noise_rad", 0.0, 0.0, 0.1);
        m.qd_noise_rad_s = get_num(c, *sen, "qd_noise_rad_s", 0.0, 0.0, 10.0);
        m.f_noise_n = get_num(c, *sen, "f_noise_n", 0.0, 0.0, 100.0);
        m.f_bias_n = get_vec2(c, *sen, "f_bias_n", m.f_bias_n, -300.0, 300.0);
        m.f_lowpass_hz = get_num(c, *sen, "f_lowpass_hz", 0.0, 0.0, 0.5 / s.control_step_s);
        m.seed = static_cast<unsigned>(get_num(c, *sen, "seed", 1.0, 0.0, 4294967295.0));
    }

    const toml::node *sp = t.get("setpoint");
    if (!sp) c.fail("missing [[setpoint]] entries (the timeline)");
    const toml::array *arr = sp->as_array();
    if (!arr || !arr->is_array_of_tables()) c.fail(sp->source(), "'setpoint' must be an array of tables [[setpoint]]");
    if (arr->size() > kMaxSetpoints)
        c.fail(sp->source(), "[[setpoint]]: " + std::to_string(arr->size()) + " entries; at most " +
                                 std::to_string(kMaxSetpoints));
    for (const toml::node &n : *arr) {
        const toml::table &e = *n.as_table();
        check_keys(c, e, "[[setpoint]]", {"t_s", "x_m", "z_m", "fx_n", "fz_n", "ramp_s", "on_contact_n"});
        SetpointCmd cmd;
        cmd.t_s = req_num(c, e, "t_s", "[[setpoint]]", 0.0, s.duration_s);
        cmd.x_m = req_num(c, e, "x_m", "[[setpoint]]", -4.0, 4.0);
        cmd.z_m = req_num(c, e, "z_m", "[[setpoint]]", -4.0, 4.0);
        cmd.fx_n = get_num(c, e, "fx_n", 0.0, -300.0, 300.0);
        cmd.fz_n = get_num(c, e, "fz_n", 0.0, -300.0, 300.0);
        cmd.ramp_s = get_num(c, e, "ramp_s", 0.0, 0.0, 60.0);
        cmd.on_contact_n = get_num(c, e, "on_contact_n", 0.0, 0.0, 300.0);
        if (!s.setpoints.empty() && cmd.t_s <= s.setpoints.back().t_s)
            c.fail(e.source(), "[[setpoint]] entries must have strictly increasing t_s");
        s.setpoints.push_back(cmd);
    }
    if (s.setpoints.empty() || s.setpoints.front().t_s != 0.0)
        c.fail(sp->source(), "the first [[setpoint]] must be at t_s = 0");

    const toml::table *fig = sub(c, t, "figures");
    if (!fig) c.fail("missing table [figures] (time windows of the summary figures)");
    check_keys(c, *fig, "[figures]", {"hold_s", "slide_s", "contact_end_s", "ss_fraction"});
    const Vec2 hold = get_vec2(c, *fig, "hold_s", {0.0, 0.0}, 0.0, INFINITY);
    const Vec2 slide = get_vec2(c, *fig, "slide_s", {0.0, 0.0}, 0.0, INFINITY);
    if (!(hold[0] < hold[1]) || hold[1] > s.duration_s) c.fail(fig->source(), "[figures] hold_s must be [begin, end] within the run");
    if (!(slide[0] < slide[1]) || slide[1] > s.duration_s) c.fail(fig->source(), "[figures] slide_s must be [begin, end] within the run");
    s.figures.hold_begin_s = hold[0];
    s.figures.hold_end_s = hold[1];
    s.figures.slide_begin_s = slide[0];
    s.figures.slide_end_s = slide[1];
    s.figures.contact_end_s = req_num(c, *fig, "contact_end_s", "[figures]", 0.0, s.duration_s);
    s.figures.ss_fraction = get_num(c, *fig, "ss_fraction", 0.25, 0.0, 1.0, true);

    parse_faults(c, t, s);
    parse_expect(c, t, s);

    // The start pose must be reachable and above the surface.
    try {
        inverse_kinematics(s.arm, s.start_tip_m);
    } catch (const std::invalid_argument &e) {
        c.fail(std::string("[arm] start_m: ") + e.what());
    }
    if (s.start_tip_m[1] - s.tool_radius_m <= s.surface.z_m)
        c.fail("[arm] start_m must put the tool above the surface (free space at t = 0)");
    return s;
}

Scenario load_scenario(const std::string &path) { return parse_scenario(read_text(path), path); }

}  // namespace hc::sim
