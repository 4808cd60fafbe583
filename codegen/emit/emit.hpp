// emit.hpp: the C data of a compensator (build/gen/<name>/compensator.{h,c}), its golden
// vectors (compensator_golden.{h,c}), the sampled-loop DC sensitivities for the HIL
// (sampled_dc.toml), and the re-reading of the emitted numbers for verification.
//
// The generated C matches firmware/core/hc_design.h (HC_DESIGN_ABI 2): one
// `const hc_design <name>_design`, row-major float arrays a, b, c, d, l, macros <NAME>_AXES (the
// design's task axes m: compensator inputs and outputs, joints), <NAME>_NX, <NAME>_NU, <NAME>_NY,
// <NAME>_TS_S, <NAME>_DELAY_STEPS, an #error if the ABI differs, an #error in compensator.c if
// <NAME>_AXES is not the HC_AXES the firmware core is built for (hc_design's per-axis arrays
// have HC_AXES entries: a design of another axis count is a build error, never misread), and a
// banner (tool, version, spec path and sha256, figures) with no timestamp: same input, same bytes.
// Coefficients are printed with %.9g, which round-trips every float32 exactly.
#pragma once

#include <string>
#include <vector>

#include "codegen/lib/sha256.hpp"
#include "codegen/lib/state_space.hpp"

namespace hc::emit {

using Eigen::MatrixXd;

constexpr int kAbi = 2;  // HC_DESIGN_ABI this emitter writes

struct Coeffs {  // float32 values held exactly in doubles
    StateSpace h;
    MatrixXd l;  // nx x m anti-windup gain (m = h.nu() = h.ny(), the axes)
};

struct DesignData {
    std::string name;         // C identifier: [a-z_][a-z0-9_]*
    std::string tool = "hinfgen";
    std::string version;
    std::string spec_path, spec_sha256;
    Coeffs coeffs;            // what is emitted (already float-rounded, see round_to_float)
    std::vector<double> kp, kv, tau_max_nm;  // one per axis (kp, kv) and per joint (tau_max_nm): m each
    double stiffness_max_n_per_m = 0;  // hc_design.stiffness_max_n_per_m
    int delay_steps = 1;
    std::vector<std::string> banner;  // further banner lines (figures), no timestamps
};

// Round every coefficient to float32 (nx == 0 becomes one inert state: the ABI wants arrays).
Coeffs round_to_float(const StateSpace& h, const MatrixXd& l);
// "%.9g" of a float, made a valid C float literal ("1" -> "1.0f", "1e-05" -> "1e-05f").
std::string c_float(float v);
// Throws unless name is a C identifier of lower-case letters, digits and '_'.
void check_name(const std::string& name);

void write_compensator(const std::string& dir, const DesignData& d);
// Re-read the arrays of DIR/compensator.c for `name` (the numbers exactly as emitted).
Coeffs read_compensator(const std::string& c_path, const std::string& name);

// Golden vectors: a step then a chirp on every input (N; the last axis like the paper's z, the
// others like its x), outputs of the emitted realization
// computed in double precision by impulse-response convolution (not by the recursion).
MatrixXd golden_input(double ts, int axes, int n_step = 1000, int n_chirp = 2000);
MatrixXd convolution_response(const StateSpace& h, const MatrixXd& u);
MatrixXd float32_recursion(const Coeffs& c, const MatrixXd& u);  // the executor, in float
struct GoldenStats {
    int n = 0;
    double rel_err = 0, snr_db = 0;       // measured float32 recursion vs golden
    double tol_rel = 0, tol_snr_db = 0;   // recommended tolerance for the firmware tests
};
GoldenStats golden_stats(const Coeffs& c, const MatrixXd& u, const MatrixXd& y);
GoldenStats write_golden(const std::string& dir, const DesignData& d);

struct DcSens {
    Eigen::MatrixXd sff, sfx, sxx, sxf;  // m x m
    double ts_s = 0;
    int delay_steps = 0;
    std::vector<std::string> axis_names;  // m: the rows and columns
    int step_axis = 1;  // the axis of sff22_dc_emitted (the force step's; the paper's z)
};
void write_sampled_dc(const std::string& dir, const std::string& name, const DcSens& s);

using hc::sha256_hex;  // codegen/lib/sha256.hpp
std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);

}  // namespace hc::emit
