// spec.hpp: the design spec (TOML), parsed and validated.
//
// Schema (codegen/specs/lee_yae_example.toml is the paper's example, eqs 24-29). n = number of Cartesian axes = length of environment.stiffness_n_per_m.
//
//   name = "..."                         [a-z_][a-z0-9_]*, at most 48 characters: names the output
//                                        folder build/gen/<name>/ and the emitted C symbols
//   [environment]  mass_kg, damping_n_s_per_m, stiffness_n_per_m: n numbers each (eq 6, diagonal)
//                  mass in [0, 1e4] kg, damping in [0, 1e7] N s/m, stiffness in [1, 1e9] N/m
//   [target]       kv in (0, 1e5] 1/s, kp in (0, 1e9] 1/s^2: n numbers (eq 25: G = s^2 + kv s + kp)
//   [arm]          urdf (the robot description, relative to the spec file), tool_link,
//                  design_q_rad (one per joint, within the joint limits), task_axes (n of "x",
//                  "y", "z": translations; "rx", "ry", "rz": rotations about the root frame's
//                  axes, whose per-axis numbers are in N m/rad, N m, rad, kg m^2), max_jacobian_condition (default 100): J and Lambda at the design
//                  configuration (eq 29) are computed from the description (codegen/robot);
//                  singular values of J in [1e-6, 1e3] m/rad, of Lambda in [1e-6, 1e6] kg
//   [weights]      w1x, w1f: n diagonal entries { num = [...], den = [...] } (descending powers
//                  of s; num = [0.0] is a zero entry), each proper, stable and minimum phase
//                  (eqs 26); or an n x n array of such tables, row-major (w1x[i][j] from error j
//                  to weighted output i): a full transfer matrix, its entries proper and stable,
//                  its nonzero rows and columns a square block W that is invertible at s = 0 and
//                  minimum phase (the invariant zeros of W in the open left half plane)
//                  w2x = "inverse_stiffness" (eq 27: W2x = E^-1, so E W2x = I)
//                  w2f = "zero" (eq 27; see codegen/README.md for why only zero is supported)
//                  rho in (0, 1e3] (eq 28: W3tau = rho I); not every W1 entry zero; every
//                  weight's |poles| and |zeros| in [1e-6, 1e8] rad/s, its peak gain <= 1e9
//   [synthesis]    gamma_rel_tol in (0, 0.1], backoff in [0, 1)            (optional, defaults)
//   [implementation]  ts_s in [5e-5, 0.1], delay_steps in 0..20, reduction_tol in [0, 10), order in
//                  0..16 or "auto" (the default), tau_max_n_m: n numbers in [1e-3, 1e5],
//                  force_lowpass_hz in [1, 1e6] and below Nyquist, stiffness_range_n_per_m
//                  [lo, hi] in [1, 1e9] N/m, stiffness_grid_points 2..64,
//                  prewarp_rad_s in [0, pi/ts_s), chatter_limit > 0            (optional, defaults)
//                  force_lowpass_backoff in (0, 0.05]; the implementation stages read them here
//                  (codegen/emit/pipeline/types.hpp, impl::Inputs holds this Spec)
//   [compensator]  kind = "hinf" (default) or "constant"; gain_m_per_s2_per_n: n finite numbers,
//                  required for "constant"                                     (optional)
// n <= 6. Any other key, in any table, is an error (a typo is never silently ignored).
//
// Validation after parsing, before any synthesis (each a named error, see SpecError::kind):
//   weights stable, proper and minimum phase (paper sec IV, after eqs 15 and 23);
//   G(s) = s^2 + kv s + kp Hurwitz, so that G^-1 and E G^-1 are stable and proper (the Lemma of
//   eq 10); D12 of the model-matching plant (eqs 22-23) of full column rank by the rank test
//   hinf_synthesize applies (codegen/synth/hinf.hpp, step 3), and every matrix of that plant
//   finite; the sampling step fine enough for the environment (ts_too_coarse, see
//   codegen/README.md "Bad specs"): the contact mode below Nyquist and the sampled target
//   dynamics Schur stable.
//
// Errors: hc::SpecError, what() = "FILE:LINE: key 'table.key': expected ..., got ... [kind]",
// where kind (also SpecError::kind) names the class of error: io (not a regular file, larger
// than kMaxSpecBytes, unreadable), syntax, missing_key,
// unknown_key, wrong_type, wrong_dimension, non_finite, out_of_range, bad_option, bad_name,
// renamed_key (an old key name: the message names the new one), removed_key (a key whose value
// is now computed: the message says what to write), improper_weight,
// unstable_weight, nonminimum_phase_weight, singular_weight, zero_weight, unstable_G, singular_jacobian,
// d12_rank_deficient, ts_too_coarse, unsupported (implementation scope); from the
// robot description (codegen/robot/robot.hpp, "FILE: element: ..."): robot_syntax, tool_link,
// joint_type, joint_limits, no_inertia, bad_mass, inertia_not_pd.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "codegen/robot/robot.hpp"
#include "linalg.hpp"

namespace hc {

struct SpecError : std::runtime_error {
    SpecError(const std::string& m, std::string k) : std::runtime_error(m + " [" + k + "]"), kind(std::move(k)), message(m) {}
    std::string kind;     // the class of error (list above)
    std::string message;  // what() without the " [kind]" suffix
};

struct TransferFunction {
    std::vector<double> num, den;  // descending powers of s
    bool is_zero() const;
};

// A weight W1 (eq 26) as an n x n transfer matrix: entry (i, j) maps error j to weighted output
// i. The spec writes it as its n diagonal entries (the off-diagonal ones zero) or in full.
struct WeightMatrix {
    int n = 0;
    std::vector<TransferFunction> entries;  // n * n, row-major
    bool full_form = false;                 // written as an n x n array in the spec
    static WeightMatrix diagonal(const std::vector<TransferFunction>& d);
    const TransferFunction& operator()(int i, int j) const { return entries.at(static_cast<size_t>(i * n + j)); }
    bool is_diagonal() const;  // every off-diagonal entry zero
    bool row_is_zero(int i) const;
    bool col_is_zero(int j) const;
    bool is_zero() const;
};

constexpr double kDefaultTauMaxNm = 150.0;  // implementation.tau_max_n_m of every joint when absent
// The largest compensator order the firmware executor runs (HC_COMP_MAX_NX in
// firmware/core/hc_design.h): the bound of implementation.order, of the selection and of emission.
constexpr int kMaxCompensatorOrder = 16;

struct Spec {
    std::string path;  // the file it came from (for messages)
    std::string text_sha256;  // sha256 of the text it was parsed from (the banners and report.json)
    std::string name;
    int n = 0;         // axes
    std::vector<double> mass_kg, damping_n_s_per_m, stiffness_n_per_m;
    std::vector<double> kv, kp;
    Mat jacobian, lambda;  // at the design configuration, computed from the robot description
    struct Arm {
        std::string urdf;                    // resolved path of the robot description
        std::string tool_link;
        std::vector<double> design_q_rad;
        std::vector<std::string> task_axes;  // n of "x", "y", "z", "rx", "ry", "rz"
        double max_jacobian_condition = 100.0;
        robot::Robot robot;
        double jacobian_condition = 0.0;
    } arm;
    WeightMatrix w1x, w1f;
    std::string w2x = "inverse_stiffness";
    std::string w2f = "zero";
    double rho = 0.0;
    double gamma_rel_tol = 1e-6;
    double backoff = 1e-3;
    struct Implementation {
        bool present = false;          // true if the [implementation] table was given
        double ts_s = 0.001;
        int delay_steps = 1;
        double reduction_tol = 0.02;
        int order = -1;                // -1 ("auto"): chosen by reduction_tol
        std::vector<double> tau_max_n_m;  // default kDefaultTauMaxNm per joint
        double prewarp_rad_s = 0.0;
        double chatter_limit = 0.1;
        std::vector<double> stiffness_range_n_per_m;  // empty: no stiffness-range check; else [lo, hi]
        int stiffness_grid_points = 9;
        std::vector<double> force_lowpass_hz;
        double force_lowpass_backoff = 0.01;
        // Facts the implementation stages derive from the fields above (no copies of them):
        bool has_stiffness_range() const { return !stiffness_range_n_per_m.empty(); }
        // The force-step torque limit of the selection: the largest joint's tau_max_n_m.
        double tau_max_over_joints_n_m() const;
    } implementation;
    std::string compensator_kind = "hinf";  // or "constant"
    std::vector<double> compensator_gain;    // m/s^2 per N, for "constant"
    // Line of every key read ("table.key" -> line), for errors of later stages.
    std::map<std::string, int> key_lines;
};

// The schema: one row per key (table.key), in file order. The parser's known keys come from it
// and `hinfgen --schema` prints it (schema_table: Markdown).
struct SchemaKey {
    std::string key, type, unit, range, dflt, doc;
};
const std::vector<SchemaKey>& spec_schema();
std::string schema_table();

// A spec file's text, read once through can/linux/hc_input: a regular file of at most
// kMaxSpecBytes (a FIFO, a device, a folder or a larger file is SpecError [io], before a byte is
// read). Every stage parses this one text; nothing opens the file again.
constexpr size_t kMaxSpecBytes = 1u << 20;
std::string read_spec_file(const std::string& path, const std::string& what = "the spec file");

// read_spec_file, then parse_spec_text.
Spec parse_spec(const std::string& path);
// Same, from text; `path` is used in messages only.
Spec parse_spec_text(const std::string& text, const std::string& path);

// What the implementation stages (codegen/sampled, codegen/emit) support beyond the spec itself:
// 1 to 6 axes with one joint each (n x n J), a stiffness-only environment (eq 24: mass_kg = damping_n_s_per_m = 0) and
// |det J| >= 1e-9. Throws SpecError [unsupported] naming the key; hinfgen calls it before
// synthesis unless --no-implementation.
void check_implementation_scope(const Spec& spec);

}  // namespace hc
