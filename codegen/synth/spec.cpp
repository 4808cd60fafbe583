// spec.cpp: TOML spec parsing with toml++; see spec.hpp for the schema, the validation and the
// error format.
#include "spec.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include "toml_checked.hpp"  // toml++ with its internal checks as exceptions

#include "model_matching.hpp"
#include "sha256.hpp"
#include "ss_ops.hpp"
#include "spawn.hpp"  // printable
#include "can/linux/hc_input.h"
#include "toml_precheck.hpp"

namespace hc {

double Spec::Implementation::tau_max_over_joints_n_m() const {
    double m = 0.0;  // every limit is >= 1e-3 N m (the schema's range); 0 only without joints
    for (double t : tau_max_n_m) m = std::max(m, t);
    return m;
}

bool TransferFunction::is_zero() const {
    for (double c : num)
        if (c != 0.0) return false;
    return true;
}

WeightMatrix WeightMatrix::diagonal(const std::vector<TransferFunction>& d) {
    WeightMatrix w;
    w.n = static_cast<int>(d.size());
    w.entries.assign(d.size() * d.size(), TransferFunction{{0.0}, {1.0}});
    for (int i = 0; i < w.n; ++i) w.entries[static_cast<size_t>(i * w.n + i)] = d[static_cast<size_t>(i)];
    return w;
}

bool WeightMatrix::is_diagonal() const {
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            if (i != j && !(*this)(i, j).is_zero()) return false;
    return true;
}

bool WeightMatrix::row_is_zero(int i) const {
    for (int j = 0; j < n; ++j)
        if (!(*this)(i, j).is_zero()) return false;
    return true;
}

bool WeightMatrix::col_is_zero(int j) const {
    for (int i = 0; i < n; ++i)
        if (!(*this)(i, j).is_zero()) return false;
    return true;
}

bool WeightMatrix::is_zero() const {
    for (const TransferFunction& f : entries)
        if (!f.is_zero()) return false;
    return true;
}

namespace {

constexpr int kMaxAxes = 6;  // a manipulator's Cartesian space has at most 6 axes

// The physical range of every number of the spec. The gate refuses a number outside its range
// with the range and its unit, so that no later stage's numerics meet a value it was not built
// for (an E of 1e-300 N/m, a torque limit that is 0 in float32, a step of 1e-300 s).
struct PhysRange {
    double lo, hi;
    bool lo_open;  // (lo, hi] instead of [lo, hi]
    const char* unit;
    const char* why;
};
constexpr PhysRange kStiffness{1.0, 1e9, false, "N/m", "a contact stiffness (soft foam to steel)"};
constexpr PhysRange kMass{0.0, 1e4, false, "kg", "an environment mass"};
constexpr PhysRange kDamping{0.0, 1e7, false, "N s/m", "an environment damping"};
constexpr PhysRange kKv{0.0, 1e5, true, "1/s", "a target damping gain (eq 25)"};
constexpr PhysRange kKp{0.0, 1e9, true, "1/s^2", "a target stiffness gain (eq 25)"};
constexpr PhysRange kJacobian{1e-6, 1e3, false, "m/rad", "every singular value of J"};
constexpr PhysRange kLambda{1e-6, 1e6, false, "kg", "every singular value of the task-space inertia"};
constexpr PhysRange kRho{0.0, 1e3, true, "", "a torque weight (eq 28)"};
constexpr PhysRange kWeightFreq{1e-6, 1e8, false, "rad/s", "every |pole| and |zero| of a weight"};
constexpr PhysRange kWeightGain{0.0, 1e9, false, "", "the peak |W(jw)| of a weight"};
// 50 us: the M4F control step alone is about 1900 instructions (11 us at 168 MHz, tests/bench),
// and a finer step leaves no time for the bus; 0.1 s is below any useful contact bandwidth
constexpr PhysRange kTs{5e-5, 0.1, false, "s", "a control step"};
// float32 holds it with full precision (the firmware's limits are float32)
constexpr PhysRange kTorque{1e-3, 1e5, false, "N m", "a joint torque limit"};
constexpr PhysRange kLowpass{1.0, 1e6, false, "Hz", "a force low-pass corner (and below Nyquist)"};

// The ranges of the dimensionless tuning numbers and the integer keys: the schema's text and the
// checks both read these.
struct Interval {
    double lo, hi;
    bool lo_open, hi_open;
};
constexpr Interval kGammaRelTol{0.0, 0.1, true, false};
constexpr Interval kBackoff{0.0, 1.0, false, true};
constexpr Interval kReductionTol{0.0, 10.0, false, true};
constexpr Interval kLowpassBackoff{0.0, 0.05, true, false};
constexpr Interval kJacobianCondition{1.0, 1e12, false, false};
constexpr int kMaxDelaySteps = 20, kMaxOrder = kMaxCompensatorOrder, kMinGridPoints = 2, kMaxGridPoints = 64;

std::string range_text(const Interval& r) {
    std::ostringstream m;
    m << (r.lo_open ? "(" : "[") << r.lo << ", " << r.hi << (r.hi_open ? ")" : "]");
    return m.str();
}

std::string int_range_text(int lo, int hi) { return std::to_string(lo) + " .. " + std::to_string(hi); }

// A default as the schema prints it: an integer as one, else the shortest %g text that reads
// back as the value, a two-digit exponent shortened ("1e-06" -> "1e-6"). The values come from a default Spec, so the
// schema and the parser cannot disagree.
std::string default_text(double v) {
    if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
    char b[40];
    for (int prec = 1; prec <= 17; ++prec) {
        std::snprintf(b, sizeof b, "%.*g", prec, v);
        if (std::strtod(b, nullptr) == v) break;
    }
    std::string t(b);
    const size_t e = t.find("e");
    if (e != std::string::npos && e + 2 < t.size() && t[e + 2] == '0') t.erase(e + 2, 1);
    return t;
}
std::string default_text(int v) { return std::to_string(v); }

std::string range_text(const PhysRange& r) {
    std::ostringstream m;
    m << (r.lo_open ? "(" : "[") << r.lo << ", " << r.hi << "]";
    return m.str();
}

// Keys renamed so that every key carries its unit the same way (N s/m -> _n_s_per_m, N m ->
// _n_m): the old name is an error naming the new one.
// Keys whose value the tool now computes: the message says what to write instead.
const std::map<std::string, std::string> kRemoved = {
    {"arm.jacobian", "J is computed from the robot description: write arm.urdf, arm.tool_link, arm.design_q_rad and "
                     "arm.task_axes instead (report.json shows the computed jacobian)"},
    {"arm.lambda", "Lambda is computed from the robot description: write arm.urdf, arm.tool_link, arm.design_q_rad "
                   "and arm.task_axes instead (report.json shows the computed lambda)"},
};

const std::map<std::string, std::string> kRenamed = {
    {"environment.damping_ns_per_m", "environment.damping_n_s_per_m"},
    {"implementation.tau_max_nm", "implementation.tau_max_n_m"},
};

}  // namespace

// The schema: every key, in file order. known_keys() and `hinfgen --schema` read this table;
// the ranges of physical quantities are the PhysRange constants above, which the checks use.
const std::vector<SchemaKey>& spec_schema() {
    static const Spec d;  // the defaults, as parse_spec leaves them when a key is absent
    static const Spec::Implementation& di = d.implementation;
    static const std::vector<SchemaKey> k = {
        {"name", "string", "", "[a-z_][a-z0-9_]*, at most 48 characters", "required",
         "names the output folder build/gen/<name>/ and the emitted C symbols"},
        {"environment.mass_kg", "n numbers", "kg (kg m^2 on rx, ry, rz)", range_text(kMass), "required",
         "environment mass per axis (eq 6); 0 for the implementation stages"},
        {"environment.damping_n_s_per_m", "n numbers", "N s/m (N m s/rad on rx, ry, rz)", range_text(kDamping), "required",
         "environment damping per axis (eq 6); 0 for the implementation stages"},
        {"environment.stiffness_n_per_m", "n numbers", "N/m (N m/rad on rx, ry, rz)", range_text(kStiffness), "required",
         "surface stiffness E per axis (eqs 6, 24); its length sets n, 1 to 6 axes"},
        {"target.kv", "n numbers", "1/s", range_text(kKv), "required", "G(s) = s^2 + kv s + kp per axis (eq 25)"},
        {"target.kp", "n numbers", "1/s^2", range_text(kKp), "required", "G(s) = s^2 + kv s + kp per axis (eq 25)"},
        {"arm.urdf", "string", "", "a regular file of at most 1 MiB", "required",
         "the robot description (URDF), relative to the spec file: a serial chain, n moving joints"},
        {"arm.tool_link", "string", "", "a link of the description", "required",
         "the end-effector link: the chain runs from the description's root link to it"},
        {"arm.design_q_rad", "n numbers", "rad (m for prismatic)", "within the joint limits", "required",
         "the design configuration: J and Lambda = (J M^-1 J^T)^-1 there (eq 29) go into report.json"},
        {"arm.task_axes", "n strings", "", "distinct, each \"x\", \"y\", \"z\", \"rx\", \"ry\" or \"rz\"", "required",
         "the task axis of each entry: x, y, z translate the tool link along the root frame's axis (m, N, N/m); rx, ry, rz "
         "rotate it about that axis (rad, N m, N m/rad): every per-axis key takes that axis' units"},
        {"arm.max_jacobian_condition", "number", "", range_text(kJacobianCondition), default_text(d.arm.max_jacobian_condition),
         "refuse a design configuration with cond(J) above this (near a singularity)"},
        {"weights.w1x", "n tables {num, den}, or n x n", "",
         "proper, stable, minimum phase; |poles|, |zeros| in " + range_text(kWeightFreq) +
             " rad/s; peak gain <= 1e9; n x n: entries proper and stable, the nonzero rows and columns a square "
             "block invertible at s = 0 with its invariant zeros in Re s < 0",
         "required", "position-error weight, descending powers of s; num = [0.0] is zero; n x n row-major: [i][j] from error j to output i (eq 26)"},
        {"weights.w1f", "n tables {num, den}, or n x n", "", "as w1x; not every W1 entry zero", "required",
         "force-error weight (eq 26); the force-controlled axes are those with a nonzero row or column"},
        {"weights.w2x", "string", "", "\"inverse_stiffness\"", "required", "W2x = E^-1 (eq 27)"},
        {"weights.w2f", "string", "", "\"zero\"", "required", "W2f = 0 (eq 27)"},
        {"weights.rho", "number", "", range_text(kRho), "required", "torque weight W3tau = rho I (eq 28)"},
        {"synthesis.gamma_rel_tol", "number", "", range_text(kGammaRelTol), default_text(d.gamma_rel_tol), "relative tolerance of the gamma bisection"},
        {"synthesis.backoff", "number", "", range_text(kBackoff), default_text(d.backoff), "the central controller at (1 + backoff) gamma_opt"},
        {"implementation.ts_s", "number", "s", range_text(kTs), default_text(di.ts_s), "control step of the firmware"},
        {"implementation.delay_steps", "integer", "steps", int_range_text(0, kMaxDelaySteps), default_text(di.delay_steps), "samples-to-torque delay"},
        {"implementation.reduction_tol", "number", "", range_text(kReductionTol), default_text(di.reduction_tol), "relative gamma tolerance of the order choice"},
        {"implementation.order", "integer or \"auto\"", "", int_range_text(0, kMaxOrder), di.order < 0 ? "\"auto\"" : default_text(di.order), "emit exactly this order"},
        {"implementation.tau_max_n_m", "n numbers", "N m", range_text(kTorque), default_text(kDefaultTauMaxNm) + " each", "joint torque limits"},
        {"implementation.prewarp_rad_s", "number", "rad/s", "[0, pi/ts_s)", default_text(di.prewarp_rad_s), "Tustin prewarp frequency (0: none)"},
        {"implementation.chatter_limit", "number", "", "> 0", default_text(di.chatter_limit),
         "admissible Nyquist torque component / force-step peak torque"},
        {"implementation.stiffness_range_n_per_m", "2 numbers", "N/m (N m/rad on rx, ry, rz)", range_text(kStiffness) + ", lo <= hi", "none",
         "the emitted loop must be stable on this range of surface stiffness"},
        {"implementation.stiffness_grid_points", "integer", "", int_range_text(kMinGridPoints, kMaxGridPoints), default_text(di.stiffness_grid_points), "log grid points of that range"},
        {"implementation.force_lowpass_hz", "up to 8 numbers", "Hz", range_text(kLowpass) + ", below pi/ts_s", "none",
         "candidates with a 2nd-order low-pass on the z force error"},
        {"implementation.force_lowpass_backoff", "number", "", range_text(kLowpassBackoff), default_text(di.force_lowpass_backoff),
         "gamma backoff of the design those low-pass candidates go with"},
        {"compensator.kind", "string", "", "\"hinf\" or \"constant\"", "\"" + d.compensator_kind + "\"", "constant: H = diag(gain), no synthesis"},
        {"compensator.gain_m_per_s2_per_n", "n numbers", "m/s^2/N (rad/s^2/(N m) on rx, ry, rz)", "finite", "required for constant",
         "the constant compensator's gains"},
    };
    return k;
}

std::string schema_table() {
    std::ostringstream m;
    m << "| key | type | unit | range | default | meaning |\n|---|---|---|---|---|---|\n";
    for (const SchemaKey& e : spec_schema())
        m << "| `" << e.key << "` | " << e.type << " | " << (e.unit.empty() ? "-" : e.unit) << " | " << e.range << " | "
          << e.dflt << " | " << e.doc << " |\n";
    return m.str();
}

namespace {

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

// Roots of a polynomial (descending powers, leading coefficient nonzero, all finite) from its
// companion matrix; false when they cannot be computed (non-finite companion, no convergence).
bool poly_roots(const std::vector<double>& p, std::vector<cplx>& roots) {
    roots.clear();
    const size_t deg = p.size() - 1;
    if (deg == 0) return true;
    Mat Cm = Mat::Zero(static_cast<long>(deg), static_cast<long>(deg));
    for (size_t k = 0; k < deg; ++k) Cm(0, static_cast<long>(k)) = -p[k + 1] / p[0];
    for (size_t k = 1; k < deg; ++k) Cm(static_cast<long>(k), static_cast<long>(k - 1)) = 1.0;
    if (!Cm.allFinite()) return false;
    Eigen::EigenSolver<Mat> es(Cm, false);
    if (es.info() != Eigen::Success) return false;
    for (long k = 0; k < es.eigenvalues().size(); ++k) roots.push_back(es.eigenvalues()(k));
    return true;
}

// max |W(jw)| of a proper weight: at w = 0, at w = infinity and on a log grid between the
// extremes of kWeightFreq (its poles and zeros lie there, so the peak of a degree <= 2 weight is
// found to well within a factor 2)
double peak_gain(const TransferFunction& f) {
    auto at = [&](cplx s) {
        cplx nu = 0, de = 0;
        for (double c : f.num) nu = nu * s + c;
        for (double c : f.den) de = de * s + c;
        return std::abs(nu / de);
    };
    double g = at(cplx(0, 0));
    if (f.num.size() == f.den.size()) g = std::max(g, std::abs(f.num[0] / f.den[0]));
    for (double lw = -7; lw <= 9; lw += 0.05) g = std::max(g, at(cplx(0, std::pow(10.0, lw))));
    return g;
}

std::string root_str(const cplx& r) {
    std::ostringstream m;
    const double im = r.imag() == 0.0 ? 0.0 : r.imag();  // -0 prints as 0
    m << r.real() << (im >= 0 ? "+" : "") << im << "i";
    return m.str();
}

class Reader {
  public:
    Reader(const toml::table& root, std::string path, Spec& spec) : root_(root), path_(std::move(path)), spec_(spec) {}

    [[noreturn]] void fail(const toml::node* at, const std::string& key, const std::string& what,
                           const std::string& kind) const {
        std::ostringstream m;
        m << path_ << ":" << (at ? at->source().begin.line : 1) << ": key '" << key << "': " << what;
        throw SpecError(m.str(), kind);
    }

    static std::string type_name(const toml::node& n) {
        switch (n.type()) {
            case toml::node_type::table: return "a table";
            case toml::node_type::array: return "an array";
            case toml::node_type::string: return "a string";
            case toml::node_type::integer: return "an integer";
            case toml::node_type::floating_point: return "a number";
            case toml::node_type::boolean: return "a boolean";
            default: return "a date/time";
        }
    }

    // Every key of t must be in known (typos are errors, never silently ignored); a renamed key
    // names its new name.
    void known_keys(const toml::table& t, const std::string& tname, const std::vector<std::string>& known) const {
        for (auto&& [k, v] : t) {
            const std::string key(k.str()), full = tname.empty() ? key : tname + "." + key;
            if (std::find(known.begin(), known.end(), key) != known.end()) continue;
            const auto rm = kRemoved.find(full);
            if (rm != kRemoved.end()) fail(&v, full, "removed: " + rm->second, "removed_key");
            const auto rn = kRenamed.find(full);
            if (rn != kRenamed.end())
                fail(&v, full, "renamed: write '" + rn->second + "' (every key carries its unit: hinfgen --schema)",
                     "renamed_key");
            std::string list;
            for (const std::string& c : known) list += (list.empty() ? "" : ", ") + c;
            fail(&v, full,
                 "unknown key (known " + (tname.empty() ? std::string("at the top level") : "in [" + tname + "]") +
                     ": " + list + ")",
                 "unknown_key");
        }
    }

    // The keys of table tname ("" for the top level: its keys and tables) in the schema.
    void known_keys(const toml::table& t, const std::string& tname) const {
        std::vector<std::string> known;
        for (const SchemaKey& e : spec_schema()) {
            const size_t dot = e.key.find('.');
            const std::string table = dot == std::string::npos ? "" : e.key.substr(0, dot);
            const std::string name = tname.empty() ? (dot == std::string::npos ? e.key : table) : e.key.substr(dot + 1);
            if (table == tname || tname.empty())
                if (std::find(known.begin(), known.end(), name) == known.end()) known.push_back(name);
        }
        known_keys(t, tname, known);
    }

    const toml::table* table(const std::string& name, bool required) const {
        const toml::node* n = root_.get(name);
        if (!n) {
            if (required) fail(nullptr, name, "missing table [" + name + "]", "missing_key");
            return nullptr;
        }
        if (!n->is_table()) fail(n, name, "expected a table, got " + type_name(*n), "wrong_type");
        spec_.key_lines[name] = static_cast<int>(n->source().begin.line);
        return n->as_table();
    }

    const toml::node* get(const toml::table* t, const std::string& tname, const std::string& key, bool required,
                          const std::string& expect) const {
        const std::string full = tname.empty() ? key : tname + "." + key;
        const toml::node* n = t ? t->get(key) : nullptr;
        if (!n && required) fail(t, full, "missing, expected " + expect, "missing_key");
        if (n) spec_.key_lines[full] = static_cast<int>(n->source().begin.line);
        return n;
    }

    double number(const toml::node* n, const std::string& full) const {
        if (!n->is_number()) fail(n, full, "expected a number, got " + type_name(*n), "wrong_type");
        const double v = n->value<double>().value();
        if (!std::isfinite(v)) fail(n, full, "expected a finite number, got " + fmt(v), "non_finite");
        return v;
    }

    std::vector<double> numbers(const toml::node* n, const std::string& full, int len) const {
        if (!n->is_array()) fail(n, full, "expected an array of numbers, got " + type_name(*n), "wrong_type");
        const toml::array& a = *n->as_array();
        if (len >= 0 && static_cast<int>(a.size()) != len)
            fail(n, full, "expected " + std::to_string(len) + " entries (one per axis), got " + std::to_string(a.size()),
                 "wrong_dimension");
        std::vector<double> v;
        for (size_t i = 0; i < a.size(); ++i) v.push_back(number(a.get(i), full + "[" + std::to_string(i) + "]"));
        return v;
    }

    Mat matrix(const toml::node* n, const std::string& full, int dim) const {
        if (!n->is_array())
            fail(n, full, "expected an array of " + std::to_string(dim) + " rows, got " + type_name(*n), "wrong_type");
        const toml::array& a = *n->as_array();
        if (static_cast<int>(a.size()) != dim)
            fail(n, full, "expected " + std::to_string(dim) + " rows, got " + std::to_string(a.size()), "wrong_dimension");
        Mat M(dim, dim);
        for (int i = 0; i < dim; ++i) {
            const std::vector<double> r = numbers(a.get(static_cast<size_t>(i)), full + "[" + std::to_string(i) + "]", dim);
            for (int j = 0; j < dim; ++j) M(i, j) = r[static_cast<size_t>(j)];
        }
        return M;
    }

    std::string string(const toml::node* n, const std::string& full) const {
        if (!n->is_string()) fail(n, full, "expected a string, got " + type_name(*n), "wrong_type");
        return n->value<std::string>().value();
    }

    // One weight entry: proper, stable and (a diagonal entry) minimum phase (paper sec IV, after
    // eq 23: "stable, proper, real-rational, and minimum phase"); num = [0.0] is a zero entry. An
    // entry of a full matrix is not held to minimum phase: the matrix is (check_full_weight).
    TransferFunction tf(const toml::node* n, const std::string& full, bool minimum_phase = true) const {
        if (!n->is_table())
            fail(n, full, "expected a table { num = [...], den = [...] }, got " + type_name(*n), "wrong_type");
        const toml::table* t = n->as_table();
        known_keys(*t, full, std::vector<std::string>{"num", "den"});
        TransferFunction f;
        const toml::node* nn = t->get("num");
        const toml::node* nd = t->get("den");
        if (!nn) fail(n, full + ".num", "missing, expected an array of numbers (descending powers of s)", "missing_key");
        if (!nd) fail(n, full + ".den", "missing, expected an array of numbers (descending powers of s)", "missing_key");
        f.num = numbers(nn, full + ".num", -1);
        f.den = numbers(nd, full + ".den", -1);
        if (f.num.empty()) fail(nn, full + ".num", "expected at least one coefficient", "wrong_dimension");
        if (f.den.empty() || f.den[0] == 0.0)
            fail(nd, full + ".den", "expected a nonzero leading coefficient (descending powers of s)", "out_of_range");
        // The degrees as written (codegen/sampled reads the arrays as they are).
        if (f.num.size() > f.den.size())
            fail(n, full,
                 "expected a proper transfer function (numerator degree <= denominator degree), got degrees " +
                     std::to_string(f.num.size() - 1) + " > " + std::to_string(f.den.size() - 1),
                 "improper_weight");
        if (f.is_zero()) return f;
        if (f.num[0] == 0.0)
            fail(nn, full + ".num", "expected a nonzero leading coefficient (or num = [0.0] for a zero entry)", "out_of_range");
        std::vector<cplx> r;
        if (!poly_roots(f.den, r))
            fail(nd, full + ".den", "the denominator's roots cannot be computed (coefficients out of range)", "out_of_range");
        for (const cplx& p : r)
            if (!(p.real() < 0.0))
                fail(nd, full + ".den",
                     "expected a stable weight (all denominator roots in the open left half plane, paper sec IV), "
                     "got a root at " + root_str(p),
                     "unstable_weight");
        for (const cplx& p : r) within({std::abs(p)}, nd, full + ".den", kWeightFreq);
        if (!poly_roots(f.num, r))
            fail(nn, full + ".num", "the numerator's roots cannot be computed (coefficients out of range)", "out_of_range");
        if (!minimum_phase) r.clear();
        for (const cplx& z : r)
            if (!(z.real() < 0.0))
                fail(nn, full + ".num",
                     "expected a minimum-phase weight (all numerator roots in the open left half plane, paper sec IV), "
                     "got a zero at " + root_str(z),
                     "nonminimum_phase_weight");
        for (const cplx& z : r) within({std::abs(z)}, nn, full + ".num", kWeightFreq);
        within({peak_gain(f)}, n, full, kWeightGain);
        return f;
    }

    std::vector<TransferFunction> diag_tfs(const toml::node* n, const std::string& full, int dim) const {
        if (!n->is_array())
            fail(n, full, "expected an array of " + std::to_string(dim) + " transfer functions, got " + type_name(*n),
                 "wrong_type");
        const toml::array& a = *n->as_array();
        if (static_cast<int>(a.size()) != dim)
            fail(n, full, "expected " + std::to_string(dim) + " entries (one per axis), got " + std::to_string(a.size()),
                 "wrong_dimension");
        std::vector<TransferFunction> v;
        for (size_t i = 0; i < a.size(); ++i) v.push_back(tf(a.get(i), full + "[" + std::to_string(i) + "]"));
        return v;
    }

    // W1x or W1f: n diagonal tables, or an n x n array of tables (row-major, a full matrix).
    WeightMatrix weight(const toml::node* n, const std::string& full, int dim) const {
        const std::string expect = "an array of " + std::to_string(dim) + " tables { num, den } (diagonal) or of " +
                                   std::to_string(dim) + " arrays of " + std::to_string(dim) + " such tables (full, row-major)";
        if (!n->is_array()) fail(n, full, "expected " + expect + ", got " + type_name(*n), "wrong_type");
        const toml::array& a = *n->as_array();
        if (a.empty() || !a.get(0)->is_array()) return WeightMatrix::diagonal(diag_tfs(n, full, dim));
        if (static_cast<int>(a.size()) != dim)
            fail(n, full, "expected " + std::to_string(dim) + " rows (one per weighted output), got " + std::to_string(a.size()),
                 "wrong_dimension");
        WeightMatrix w;
        w.n = dim;
        w.full_form = true;
        for (int i = 0; i < dim; ++i) {
            const std::string ri = full + "[" + std::to_string(i) + "]";
            const toml::node* row = a.get(static_cast<size_t>(i));
            if (!row->is_array()) fail(row, ri, "expected a row: an array of " + std::to_string(dim) + " tables, got " + type_name(*row), "wrong_type");
            if (static_cast<int>(row->as_array()->size()) != dim)
                fail(row, ri, "expected " + std::to_string(dim) + " entries (one per error), got " +
                                  std::to_string(row->as_array()->size()), "wrong_dimension");
            for (int j = 0; j < dim; ++j)
                w.entries.push_back(tf(row->as_array()->get(static_cast<size_t>(j)), ri + "[" + std::to_string(j) + "]", false));
        }
        check_full_weight(w, n, full);
        return w;
    }

    // A full W1: its nonzero rows and columns a square block, invertible at s = 0 (so that the
    // weighted error bounds every error of that block at low frequency) and minimum phase (its
    // invariant zeros in the open left half plane: W^-1 stable, as the paper asks of each entry).
    void check_full_weight(const WeightMatrix& w, const toml::node* n, const std::string& full) const {
        std::vector<int> rows, cols;
        for (int i = 0; i < w.n; ++i) {
            if (!w.row_is_zero(i)) rows.push_back(i);
            if (!w.col_is_zero(i)) cols.push_back(i);
        }
        if (rows.empty()) return;
        auto list = [](const std::vector<int>& v) {
            std::string t;
            for (int i : v) t += (t.empty() ? "" : ", ") + std::to_string(i);
            return t;
        };
        if (rows.size() != cols.size())
            fail(n, full, "expected the nonzero rows and columns to form a square block, got rows {" + list(rows) +
                              "} and columns {" + list(cols) + "}: such a W is singular", "singular_weight");
        const int k = static_cast<int>(rows.size());
        std::vector<std::vector<double>> num, den;
        CMat w0(k, k);
        for (int i = 0; i < k; ++i)
            for (int j = 0; j < k; ++j) {
                const TransferFunction& f = w(rows[static_cast<size_t>(i)], cols[static_cast<size_t>(j)]);
                num.push_back(f.num);
                den.push_back(f.den);
                w0(i, j) = eval_tf(f, 0.0);
            }
        const Vec sv = Eigen::JacobiSVD<CMat>(w0).singularValues();
        if (!(sv(k - 1) > 1e-9 * sv(0)))
            fail(n, full, "expected W(0) of the nonzero block invertible, got singular values " + fmt(sv(0)) + " ... " +
                              fmt(sv(k - 1)) + " (a direction of the errors that the weight ignores at DC)",
                 "singular_weight");
        CVec z;
        try {
            z = invariant_zeros(tf_matrix_ss(k, k, num, den));
        } catch (const std::exception& e) {
            fail(n, full, std::string("the zeros of the weight cannot be computed: ") + e.what(), "singular_weight");
        }
        for (Eigen::Index i = 0; i < z.size(); ++i)
            if (!(z(i).real() < 0.0))
                fail(n, full,
                     "expected a minimum-phase weight (every invariant zero of W in the open left half plane, paper sec "
                     "IV), got a zero at " + root_str(z(i)),
                     "nonminimum_phase_weight");
    }

    void positive(const std::vector<double>& v, const toml::node* n, const std::string& full, bool strict,
                  const std::string& why = "", const std::string& kind = "out_of_range") const {
        for (size_t i = 0; i < v.size(); ++i)
            if (strict ? !(v[i] > 0.0) : !(v[i] >= 0.0))
                fail(n, full + "[" + std::to_string(i) + "]",
                     std::string("expected ") + (strict ? "> 0" : ">= 0") + why + ", got " + fmt(v[i]), kind);
    }

    // Every v[i] inside its physical range r (kind out_of_range).
    void within(const std::vector<double>& v, const toml::node* n, const std::string& full, const PhysRange& pr) const {
        for (size_t i = 0; i < v.size(); ++i)
            if ((pr.lo_open ? !(v[i] > pr.lo) : !(v[i] >= pr.lo)) || !(v[i] <= pr.hi))
                fail(n, v.size() > 1 ? full + "[" + std::to_string(i) + "]" : full,
                     "expected " + std::string(pr.why) + " in " + (pr.lo_open ? "(" : "[") + fmt(pr.lo) + ", " +
                         fmt(pr.hi) + "]" + (*pr.unit ? std::string(" ") + pr.unit : std::string()) + ", got " + fmt(v[i]),
                     "out_of_range");
    }

    // The singular values of M inside r (a matrix whose scale is out of any physical range).
    void singular_values_within(const Mat& M, const toml::node* n, const std::string& full, const PhysRange& pr) const {
        const Vec sv = Eigen::JacobiSVD<Mat>(M).singularValues();
        for (double v : {sv.maxCoeff(), sv.minCoeff()}) within({v}, n, full, pr);
    }

    void range(double v, const Interval& iv, const toml::node* n, const std::string& full) const {
        range(v, iv.lo, iv.hi, iv.lo_open, iv.hi_open, n, full);
    }

    void range(double v, double lo, double hi, bool lo_open, bool hi_open, const toml::node* n, const std::string& full) const {
        if ((lo_open ? !(v > lo) : !(v >= lo)) || (hi_open ? !(v < hi) : !(v <= hi)))
            fail(n, full,
                 "expected a number in " + std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open ? ")" : "]") +
                     ", got " + fmt(v),
                 "out_of_range");
    }

    const std::string& path() const { return path_; }

  private:
    const toml::table& root_;
    std::string path_;
    Spec& spec_;
};

// ---- validation of the design problem (after parsing; see spec.hpp) ---------------------------

// D12 of the model-matching plant and the rank test of hinf_synthesize (hinf.cpp, normalize():
// relative 1e-12 and absolute 1e-15 of the plant scale), so that a rank-deficient D12 is a named
// spec error before any synthesis. Also: every matrix of the plant finite.
void check_plant(const Reader& r, const Spec& s, const toml::node* nrho) {
    ModelMatching mm;
    try {
        mm = build_model_matching(s);
    } catch (const std::exception& e) {
        r.fail(nrho, "weights.rho", std::string("the model-matching plant (eqs 22-23) cannot be formed: ") + e.what(),
               "out_of_range");
    }
    const StateSpace& P = mm.P;
    if (!(P.A.allFinite() && P.B.allFinite() && P.C.allFinite() && P.D.allFinite()))
        r.fail(nrho, "weights.rho",
               "the model-matching plant (eqs 22-23) has non-finite entries: the spec's numbers are out of range",
               "out_of_range");
    const int n = s.n;
    const Mat D12 = P.D.block(0, 2 * n, P.D.rows() - n, n);
    Eigen::JacobiSVD<Mat> svd(D12);
    const Vec sv = svd.singularValues();
    const double pscale = std::max({1.0, P.A.norm(), P.B.norm(), P.C.norm(), P.D.norm()});
    if (!(sv(0) > 0.0) || sv(n - 1) <= 1e-12 * sv(0) || sv(n - 1) <= 1e-15 * pscale)
        r.fail(nrho, "weights.rho",
               "D12 = [0; -W1f(inf) M_E; -rho J^T (Lambda + M_E)] of the model-matching plant (eqs 22-23, 28) does not "
               "have full column rank (singular values " + fmt(sv(0)) + " ... " + fmt(sv(n - 1)) + ", plant scale " +
                   fmt(pscale) + "): the H-infinity problem is singular; increase rho",
               "d12_rank_deficient");
}

// The sampling step against the environment and the target dynamics (codegen/README.md, "Bad
// specs: ts_too_coarse"):
//  1. the contact mode omega_E = sqrt(lambda_max((Lambda + M_E)^-1 E)), where the inertial and the
//     contact term of the linearized torque tau = J^T (Lambda a + f_s) (eq 3; eqs 16-18; the
//     sampled plant of codegen/sampled) balance, must lie below the Nyquist frequency pi/ts_s;
//  2. the target dynamics G (eq 25) as they run, a PD loop on a unit double integrator with
//     zero-order hold and delay_steps of delay (codegen/sampled/README.md, "The sampled plant"),
//     must be Schur stable: the sampled design relies on it (its Youla set is eq 10's, discrete).
void check_sampling(const Reader& r, const Spec& s, const toml::node* nts) {
    const double ts = s.implementation.ts_s;
    const int d = s.implementation.delay_steps;
    const std::string tskey = "implementation.ts_s";
    const std::string tsval = "ts_s = " + fmt(ts) + " s" + (nts ? "" : " (the default)");
    Mat E = Mat::Zero(s.n, s.n), ME = Mat::Zero(s.n, s.n);
    for (int i = 0; i < s.n; ++i) {
        E(i, i) = s.stiffness_n_per_m[static_cast<size_t>(i)];
        ME(i, i) = s.mass_kg[static_cast<size_t>(i)];
    }
    const Mat Lm = 0.5 * (s.lambda + s.lambda.transpose()) + ME;
    Eigen::GeneralizedSelfAdjointEigenSolver<Mat> ge(E, Lm, Eigen::EigenvaluesOnly);
    if (ge.info() != Eigen::Success || !ge.eigenvalues().allFinite())
        r.fail(nts, tskey, "the contact modes of E and Lambda cannot be computed (numbers out of range)", "out_of_range");
    const double w_e = std::sqrt(std::max(0.0, ge.eigenvalues().maxCoeff()));
    const double w_nyq = M_PI / ts;
    if (!(w_e < w_nyq))
        r.fail(nts, tskey,
               tsval + " is too coarse for the environment: the contact mode sqrt(lambda_max(Lambda^-1 E)) = " + fmt(w_e) +
                   " rad/s is not below the Nyquist frequency pi/ts_s = " + fmt(w_nyq) + " rad/s (need ts_s < " +
                   fmt(M_PI / w_e) + " s)",
               "ts_too_coarse");
    for (int i = 0; i < s.n; ++i) {
        const double kp = s.kp[static_cast<size_t>(i)], kv = s.kv[static_cast<size_t>(i)];
        // state [x_e, xd_e, q_1..q_d] with q_1 = a_k-1, ..., q_d = a_k-d and a = kp x_e + kv xd_e
        const int m = 2 + d;
        Mat A = Mat::Zero(m, m);
        Eigen::RowVectorXd a = Eigen::RowVectorXd::Zero(m);
        a(0) = kp;
        a(1) = kv;
        Eigen::RowVectorXd applied = a;  // the acceleration applied this step: a_k-d
        if (d > 0) {
            applied.setZero();
            applied(1 + d) = 1.0;
        }
        A(0, 0) = 1.0;
        A(0, 1) = ts;
        A.row(0) -= 0.5 * ts * ts * applied;
        A(1, 1) = 1.0;
        A.row(1) -= ts * applied;
        if (d > 0) {
            A.row(2) = a;
            for (int k = 1; k < d; ++k) A(2 + k, 1 + k) = 1.0;
        }
        if (!A.allFinite())
            r.fail(nts, tskey, "the sampled target dynamics cannot be formed (numbers out of range)", "out_of_range");
        Eigen::EigenSolver<Mat> es(A, false);
        if (es.info() != Eigen::Success)
            r.fail(nts, tskey, "the poles of the sampled target dynamics cannot be computed", "out_of_range");
        const double rho_max = es.eigenvalues().cwiseAbs().maxCoeff();
        if (!(rho_max < 1.0))
            r.fail(nts, tskey,
                   tsval + " is too coarse for the target dynamics of axis " + std::to_string(i) + ": G = s^2 + " +
                       fmt(kv) + " s + " + fmt(kp) + " (eq 25) with zero-order hold and " + std::to_string(d) +
                       " step(s) of delay has a pole at |z| = " + fmt(rho_max) + " >= 1 (unstable sampled loop)",
                   "ts_too_coarse");
    }
}

// The robot description's path: relative to the spec file's folder (absolute as it is).
std::string beside(const std::string& spec_path, const std::string& rel) {
    if (!rel.empty() && rel[0] == '/') return rel;
    return (std::filesystem::path(spec_path).parent_path() / rel).lexically_normal().string();
}

// [arm]: the robot description, the tool link, the design configuration and the task axes; J and
// Lambda there are computed (codegen/robot) and checked against the same ranges as before.
void read_arm(const Reader& r, const toml::table* arm, Spec& s, const std::string& path) {
    Spec::Arm& a = s.arm;
    const toml::node* nu = r.get(arm, "arm", "urdf", true, "the robot description's path (a string)");
    const std::string rel = r.string(nu, "arm.urdf");
    if (rel.empty() || rel.size() > 4096 || rel.find('\0') != std::string::npos)
        r.fail(nu, "arm.urdf", "expected a path of 1 to 4096 characters", "out_of_range");
    a.urdf = beside(path, rel);
    const toml::node* nt = r.get(arm, "arm", "tool_link", true, "the end-effector link's name (a string)");
    a.tool_link = r.string(nt, "arm.tool_link");
    const toml::node* nq = r.get(arm, "arm", "design_q_rad", true, "an array of joint positions");
    a.design_q_rad = r.numbers(nq, "arm.design_q_rad", -1);
    const toml::node* na = r.get(arm, "arm", "task_axes", true, "an array of \"x\", \"y\", \"z\", \"rx\", \"ry\" or \"rz\"");
    if (!na->is_array()) r.fail(na, "arm.task_axes", "expected an array of strings", "wrong_type");
    for (size_t i = 0; i < na->as_array()->size(); ++i) {
        const std::string ax = r.string(na->as_array()->get(i), "arm.task_axes");
        if (robot::task_row(ax) < 0) r.fail(na, "arm.task_axes", "unknown axis \"" + ax + "\" (expected x, y, z, rx, ry or rz)", "bad_option");
        for (const std::string& b : a.task_axes)
            if (b == ax) r.fail(na, "arm.task_axes", "axis \"" + ax + "\" twice", "bad_option");
        a.task_axes.push_back(ax);
    }
    if (static_cast<int>(a.task_axes.size()) != s.n)
        r.fail(na, "arm.task_axes",
               "expected " + std::to_string(s.n) + " axes (one per environment entry), got " + std::to_string(a.task_axes.size()),
               "wrong_dimension");
    if (const toml::node* nc = r.get(arm, "arm", "max_jacobian_condition", false, "a number")) {
        a.max_jacobian_condition = r.number(nc, "arm.max_jacobian_condition");
        r.range(a.max_jacobian_condition, kJacobianCondition, nc, "arm.max_jacobian_condition");
    }
    // the description's own errors at arm.urdf, the configuration's at arm.design_q_rad
    auto rethrow_at = [&](const toml::node* at, const std::string& key, const SpecError& e) { r.fail(at, key, e.message, e.kind); };
    try {
        a.robot = robot::load_robot(a.urdf, a.tool_link);
    } catch (const SpecError& e) {
        rethrow_at(nu, "arm.urdf", e);
    }
    if (a.design_q_rad.size() != a.robot.joints.size())
        r.fail(nq, "arm.design_q_rad",
               "expected " + std::to_string(a.robot.joints.size()) + " entries (one per moving joint of " + a.robot.name +
                   "), got " + std::to_string(a.design_q_rad.size()),
               "wrong_dimension");
    for (size_t i = 0; i < a.robot.joints.size(); ++i) {
        const robot::Joint& j = a.robot.joints[i];
        if (!(a.design_q_rad[i] >= j.lower && a.design_q_rad[i] <= j.upper))
            r.fail(nq, "arm.design_q_rad[" + std::to_string(i) + "]",
                   fmt(a.design_q_rad[i]) + " is outside joint '" + j.name + "''s limits [" + fmt(j.lower) + ", " + fmt(j.upper) + "]",
                   "out_of_range");
    }
    try {
        const robot::Pose p = robot::at_pose(a.robot, a.design_q_rad, a.task_axes, a.max_jacobian_condition);
        s.jacobian = p.jacobian;
        s.lambda = p.lambda;
        a.jacobian_condition = p.jacobian_condition;
    } catch (const SpecError& e) {
        rethrow_at(e.kind == "singular_jacobian" ? nq : nu, e.kind == "singular_jacobian" ? "arm.design_q_rad" : "arm.urdf", e);
    }
    r.singular_values_within(s.jacobian, nq, "arm.design_q_rad", kJacobian);
    r.singular_values_within(s.lambda, nq, "arm.design_q_rad", kLambda);
}

Spec parse_root(const toml::table& root, const std::string& path) {
    Spec s;
    Reader r(root, path, s);
    s.path = path;
    r.known_keys(root, "");
    const toml::node* nn = r.get(&root, "", "name", true, "a string");
    s.name = r.string(nn, "name");
    // it names the output folder and the emitted C symbols (hc_design_<name>): a lower-case C
    // identifier, so that the emitter never refuses what this gate accepted
    bool name_ok = !s.name.empty() && s.name.size() <= 48 && !std::isdigit(static_cast<unsigned char>(s.name[0]));
    for (char c : s.name) name_ok = name_ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_');
    if (!name_ok)
        r.fail(nn, "name",
               "expected a lower-case C identifier of at most 48 characters ([a-z_][a-z0-9_]*: it names the output "
               "folder and the emitted C symbols), got \"" + printable(s.name) + "\"",
               "bad_name");

    const toml::table* env = r.table("environment", true);
    r.known_keys(*env, "environment");
    const toml::node* nk = r.get(env, "environment", "stiffness_n_per_m", true, "an array of numbers, one per axis");
    s.stiffness_n_per_m = r.numbers(nk, "environment.stiffness_n_per_m", -1);
    s.n = static_cast<int>(s.stiffness_n_per_m.size());
    if (s.n < 1 || s.n > kMaxAxes)
        r.fail(nk, "environment.stiffness_n_per_m",
               "expected 1 to " + std::to_string(kMaxAxes) + " axes, got " + std::to_string(s.n) + " entries",
               "wrong_dimension");
    r.within(s.stiffness_n_per_m, nk, "environment.stiffness_n_per_m", kStiffness);
    const std::string per_axis = "an array of " + std::to_string(s.n) + " numbers";
    const toml::node* nm = r.get(env, "environment", "mass_kg", true, per_axis);
    s.mass_kg = r.numbers(nm, "environment.mass_kg", s.n);
    r.within(s.mass_kg, nm, "environment.mass_kg", kMass);
    const toml::node* nc = r.get(env, "environment", "damping_n_s_per_m", true, per_axis);
    s.damping_n_s_per_m = r.numbers(nc, "environment.damping_n_s_per_m", s.n);
    r.within(s.damping_n_s_per_m, nc, "environment.damping_n_s_per_m", kDamping);

    const toml::table* tg = r.table("target", true);
    r.known_keys(*tg, "target");
    const std::string hurwitz =
        " (G(s) = s^2 + kv s + kp, eq 25, must have its roots in the open left half plane so that G^-1 and E G^-1 are "
        "stable and proper, the Lemma of eq 10)";
    const toml::node* nkv = r.get(tg, "target", "kv", true, per_axis);
    s.kv = r.numbers(nkv, "target.kv", s.n);
    r.positive(s.kv, nkv, "target.kv", true, hurwitz, "unstable_G");
    r.within(s.kv, nkv, "target.kv", kKv);
    const toml::node* nkp = r.get(tg, "target", "kp", true, per_axis);
    s.kp = r.numbers(nkp, "target.kp", s.n);
    r.positive(s.kp, nkp, "target.kp", true, hurwitz, "unstable_G");
    r.within(s.kp, nkp, "target.kp", kKp);

    const toml::table* arm = r.table("arm", true);
    r.known_keys(*arm, "arm");
    read_arm(r, arm, s, path);

    const toml::table* w = r.table("weights", true);
    r.known_keys(*w, "weights");
    const std::string tfs = "an array of " + std::to_string(s.n) + " tables { num = [...], den = [...] } (or " +
                            std::to_string(s.n) + " rows of them)";
    s.w1x = r.weight(r.get(w, "weights", "w1x", true, tfs), "weights.w1x", s.n);
    const toml::node* n1f = r.get(w, "weights", "w1f", true, tfs);
    s.w1f = r.weight(n1f, "weights.w1f", s.n);
    {
        if (s.w1x.is_zero() && s.w1f.is_zero())
            r.fail(n1f, "weights.w1f",
                   "every entry of W1x and W1f is zero: the cost of eq 21 then weighs no position or force error and "
                   "any Q is optimal; give at least one nonzero W1 entry (eq 26)",
                   "zero_weight");
    }
    const toml::node* n2x = r.get(w, "weights", "w2x", true, "\"inverse_stiffness\"");
    s.w2x = r.string(n2x, "weights.w2x");
    if (s.w2x != "inverse_stiffness")
        r.fail(n2x, "weights.w2x", "expected \"inverse_stiffness\" (eq 27: W2x = E^-1), got \"" + s.w2x + "\"",
               "bad_option");
    const toml::node* n2f = r.get(w, "weights", "w2f", true, "\"zero\"");
    s.w2f = r.string(n2f, "weights.w2f");
    if (s.w2f != "zero")
        r.fail(n2f, "weights.w2f",
               "expected \"zero\" (eq 27; with W2f != 0 eq 21 has the repeated block Q2n = diag(Q, Q), which is not a "
               "standard problem), got \"" + s.w2f + "\"",
               "bad_option");
    const toml::node* nr = r.get(w, "weights", "rho", true, "a number > 0");
    s.rho = r.number(nr, "weights.rho");
    if (!(s.rho > 0.0))
        r.fail(nr, "weights.rho", "expected > 0 (eq 28; rho = 0 makes D12 rank deficient), got " + fmt(s.rho),
               "d12_rank_deficient");
    r.within({s.rho}, nr, "weights.rho", kRho);

    if (const toml::table* sy = r.table("synthesis", false)) {
        r.known_keys(*sy, "synthesis");
        if (const toml::node* n = r.get(sy, "synthesis", "gamma_rel_tol", false, "")) {
            s.gamma_rel_tol = r.number(n, "synthesis.gamma_rel_tol");
            r.range(s.gamma_rel_tol, kGammaRelTol, n, "synthesis.gamma_rel_tol");
        }
        if (const toml::node* n = r.get(sy, "synthesis", "backoff", false, "")) {
            s.backoff = r.number(n, "synthesis.backoff");
            r.range(s.backoff, kBackoff, n, "synthesis.backoff");
        }
    }
    s.implementation.tau_max_n_m.assign(static_cast<size_t>(s.n), kDefaultTauMaxNm);
    const toml::node* nts = nullptr;
    const toml::node* nlp = nullptr;  // implementation.force_lowpass_hz, checked against Nyquist last
    std::vector<double> lowpass_hz;
    if (const toml::table* im = r.table("implementation", false)) {
        r.known_keys(*im, "implementation");
        s.implementation.present = true;
        if ((nts = r.get(im, "implementation", "ts_s", false, ""))) {
            s.implementation.ts_s = r.number(nts, "implementation.ts_s");
            r.within({s.implementation.ts_s}, nts, "implementation.ts_s", kTs);
        }
        auto integer = [&](const char* key, int& out, int hi) {
            const std::string full = std::string("implementation.") + key;
            if (const toml::node* n = r.get(im, "implementation", key, false, "")) {
                if (!n->is_integer())
                    r.fail(n, full, "expected an integer in [0, " + std::to_string(hi) + "], got " + Reader::type_name(*n),
                           "wrong_type");
                const int64_t v = n->value<int64_t>().value();
                if (v < 0 || v > hi)
                    r.fail(n, full, "expected an integer in [0, " + std::to_string(hi) + "], got " + std::to_string(v),
                           "out_of_range");
                out = static_cast<int>(v);
            }
        };
        integer("delay_steps", s.implementation.delay_steps, kMaxDelaySteps);
        // order: an integer >= 0 or "auto" (= -1, chosen by reduction_tol), as the emit stage writes it.
        if (const toml::node* n = r.get(im, "implementation", "order", false, "")) {
            if (n->is_string()) {
                if (r.string(n, "implementation.order") != "auto")
                    r.fail(n, "implementation.order",
                           "expected an integer in [0, " + std::to_string(kMaxOrder) + "] or \"auto\", got \"" + r.string(n, "implementation.order") + "\"",
                           "bad_option");
            } else {
                integer("order", s.implementation.order, kMaxOrder);
            }
        }
        if (const toml::node* n = r.get(im, "implementation", "reduction_tol", false, "")) {
            s.implementation.reduction_tol = r.number(n, "implementation.reduction_tol");
            r.range(s.implementation.reduction_tol, kReductionTol, n, "implementation.reduction_tol");
        }
        if (const toml::node* n = r.get(im, "implementation", "tau_max_n_m", false, "")) {
            s.implementation.tau_max_n_m = r.numbers(n, "implementation.tau_max_n_m", s.n);
            r.within(s.implementation.tau_max_n_m, n, "implementation.tau_max_n_m", kTorque);
        }
        if (const toml::node* n = r.get(im, "implementation", "prewarp_rad_s", false, "")) {
            s.implementation.prewarp_rad_s = r.number(n, "implementation.prewarp_rad_s");
            r.range(s.implementation.prewarp_rad_s, 0.0, M_PI / s.implementation.ts_s, false, true, n,
                    "implementation.prewarp_rad_s");
        }
        if (const toml::node* n = r.get(im, "implementation", "chatter_limit", false, "")) {
            s.implementation.chatter_limit = r.number(n, "implementation.chatter_limit");
            if (!(s.implementation.chatter_limit > 0.0))
                r.fail(n, "implementation.chatter_limit", "expected > 0, got " + fmt(s.implementation.chatter_limit),
                       "out_of_range");
        }
        // Stiffness robustness (the implementation stages read them from Spec::Implementation; the same limits here, so
        // that a spec this gate accepts is never refused after synthesis)
        if (const toml::node* n = r.get(im, "implementation", "stiffness_range_n_per_m", false, "")) {
            const std::vector<double> v = r.numbers(n, "implementation.stiffness_range_n_per_m", 2);
            s.implementation.stiffness_range_n_per_m = v;
            r.within(v, n, "implementation.stiffness_range_n_per_m", kStiffness);
            if (!(v[1] >= v[0]))
                r.fail(n, "implementation.stiffness_range_n_per_m",
                       "expected [lo, hi] with lo <= hi, got [" + fmt(v[0]) + ", " + fmt(v[1]) + "]", "out_of_range");
        }
        int& grid_points = s.implementation.stiffness_grid_points;
        integer("stiffness_grid_points", grid_points, kMaxGridPoints);
        if (grid_points < kMinGridPoints)
            r.fail(r.get(im, "implementation", "stiffness_grid_points", false, ""), "implementation.stiffness_grid_points",
                   "expected an integer in [" + std::to_string(kMinGridPoints) + ", " + std::to_string(kMaxGridPoints) +
                       "], got " + std::to_string(grid_points), "out_of_range");
        if ((nlp = r.get(im, "implementation", "force_lowpass_hz", false, ""))) {
            lowpass_hz = r.numbers(nlp, "implementation.force_lowpass_hz", -1);
            r.within(lowpass_hz, nlp, "implementation.force_lowpass_hz", kLowpass);
            if (lowpass_hz.size() > 8)
                r.fail(nlp, "implementation.force_lowpass_hz",
                       "expected at most 8 frequencies, got " + std::to_string(lowpass_hz.size()), "wrong_dimension");
        }
        if (const toml::node* n = r.get(im, "implementation", "force_lowpass_backoff", false, "")) {
            const double b = r.number(n, "implementation.force_lowpass_backoff");
            r.range(b, kLowpassBackoff, n, "implementation.force_lowpass_backoff");
            s.implementation.force_lowpass_backoff = b;
        }
    }
    if (const toml::table* cm = r.table("compensator", false)) {
        r.known_keys(*cm, "compensator");
        if (const toml::node* n = r.get(cm, "compensator", "kind", false, "")) {
            s.compensator_kind = r.string(n, "compensator.kind");
            if (s.compensator_kind != "hinf" && s.compensator_kind != "constant")
                r.fail(n, "compensator.kind", "expected \"hinf\" or \"constant\", got \"" + s.compensator_kind + "\"",
                       "bad_option");
        }
        const toml::node* ng = r.get(cm, "compensator", "gain_m_per_s2_per_n", s.compensator_kind == "constant",
                                     per_axis + " (required for kind = \"constant\")");
        if (ng) s.compensator_gain = r.numbers(ng, "compensator.gain_m_per_s2_per_n", s.n);
    }

    check_plant(r, s, nr);
    check_sampling(r, s, nts);
    // after the Ts checks, so that a Ts too coarse is reported as that rather than as a filter
    // above the Nyquist frequency of that Ts
    for (double fc : lowpass_hz)
        r.range(fc, 0.0, 0.5 / s.implementation.ts_s, true, true, nlp, "implementation.force_lowpass_hz");
    s.implementation.force_lowpass_hz = lowpass_hz;
    return s;
}

}  // namespace

Spec parse_spec_text(const std::string& text, const std::string& path) {
    // ASCII first, then the header check (codegen/lib/toml_precheck.hpp: inputs on which toml++ 3.3
    // aborts or reaches undefined behaviour, found by tests/codegen/fuzz_spec.cpp).
    for (const hc::TomlPrecheckError& pe : {hc::toml_ascii_check(text, "spec"), hc::toml_precheck(text)})
        if (pe.failed)
            throw SpecError(path + ":" + std::to_string(pe.line) + ": TOML syntax error: " + pe.message, "syntax");
    toml::table root;
    try {
        root = toml::parse(text, path);
    } catch (const toml::parse_error& e) {
        std::ostringstream m;
        m << path << ":" << e.source().begin.line << ": TOML syntax error: " << e.description();
        throw SpecError(m.str(), "syntax");
    } catch (const hc::TomlInternalError& e) {
        throw SpecError(path + ": TOML syntax error: " + e.what(), "syntax");
    }
    Spec s = parse_root(root, path);
    s.text_sha256 = sha256_hex(text);
    return s;
}

std::string read_spec_file(const std::string& path, const std::string& what) {
    char* text = nullptr;
    size_t len = 0;
    const int rc = hc_input_read(path.c_str(), kMaxSpecBytes, &text, &len);
    if (rc != 0)
        throw SpecError(printable(path) + ":0: cannot read " + what + ": " + hc_input_strerror(rc) +
                            (rc == -EFBIG ? " of " + std::to_string(kMaxSpecBytes) + " bytes" : std::string()),
                        "io");
    std::string s(text, len);
    std::free(text);
    return s;
}

Spec parse_spec(const std::string& path) { return parse_spec_text(read_spec_file(path), path); }

void check_implementation_scope(const Spec& s) {
    auto fail = [&](const std::string& key, const std::string& what) {
        const auto it = s.key_lines.find(key);
        throw SpecError(s.path + ":" + std::to_string(it == s.key_lines.end() ? 1 : it->second) + ": key '" + key +
                            "': " + what + " (or run hinfgen --no-implementation for the continuous synthesis only)",
                        "unsupported");
    };
    if (s.n < 1 || s.n > 6)
        fail("environment.stiffness_n_per_m",
             "the implementation stages model 1 to 6 Cartesian axes, got " + std::to_string(s.n));
    if (s.jacobian.rows() != s.n || s.jacobian.cols() != s.n)
        fail("arm.task_axes", "the implementation stages need one joint per task axis (a non-redundant arm): J is " +
                                  std::to_string(s.jacobian.rows()) + " x " + std::to_string(s.jacobian.cols()));
    for (const char* k : {"environment.mass_kg", "environment.damping_n_s_per_m"}) {
        const std::vector<double>& v = std::string(k) == "environment.mass_kg" ? s.mass_kg : s.damping_n_s_per_m;
        for (double x : v)
            if (x != 0.0)
                fail(k, "the sampled loop models a stiffness-only environment (eq 24): expected all 0.0, got " + fmt(x));
    }
    if (std::abs(s.jacobian.determinant()) < 1e-9)
        fail("arm.jacobian", "|det J| = " + fmt(std::abs(s.jacobian.determinant())) +
                                 " is below the 1e-9 the implementation stages accept");
}

}  // namespace hc
