// implementation.hpp: hinfgen's implementation stages, run after synthesis:
//   1. the sampled-data design at [implementation] ts_s / delay_steps: the discrete generalized
//      plant of the loop that runs (codegen/sampled), mapped to the w-plane, solved by the
//      standard-problem solver handed in, mapped back (H_d);
//   2. the paper's continuous path: the continuous H, reduced, Tustin, in the same sampled loop;
//   3. order reduction of both (balanced truncation, DC-matched balanced SPA, closed-loop
//      balancing), each candidate measured in the sampled loop;
//   3b. with [implementation] stiffness_range_n_per_m: extra candidates with a low-pass on the z
//      force error (force_lowpass_hz), and every candidate checked on the contact plant
//      (codegen/sampled/contact_plant.hpp) over that stiffness range; failing ones are not
//      admissible;
//   4. the choice: lowest order that is stable, within reduction_tol of its path's full-order
//      gamma and of the sampled optimum, whose force-step torque stays under tau_max and whose
//      Nyquist torque component stays under chatter_limit of the peak torque;
//   5. emission (codegen/emit) of the chosen one in a float32 realization that passes the loop
//      checks: block-diagonal modal (scaled, O(nx) update) when its measured float32 error is
//      within kModalErrFactor of the balanced one's, else balanced; re-reading of the emitted
//      numbers, verification from them, golden vectors, sampled_dc.toml, report fields, report
//      section and plots.
// A compensator whose sampled loop (from the emitted numbers) is unstable is refused unless force.
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "codegen/emit/emit.hpp"
#include "codegen/lib/margins.hpp"
#include "codegen/lib/state_space.hpp"
#include "codegen/sampled/contact_plant.hpp"
#include "codegen/sampled/impl_spec.hpp"
#include "codegen/sampled/sampled_loop.hpp"

namespace hc::impl {

// Solves the continuous standard problem for the w-plane plant (inputs [w; u], outputs [z; y],
// nmeas = ncon = 2): returns gamma_opt and the controller u = K y.
struct WplaneSolution {
    double gamma_opt = 0.0;
    StateSpace k;
};
using WplaneSolver = std::function<WplaneSolution(const StateSpace& pw, int nmeas, int ncon)>;

struct Inputs {
    sd::DesignSpec spec;  // the parsed spec (sd::design_spec_of / read_design_spec)
    std::string out_dir, version = "0";
    bool force = false;
    bool have_continuous = false;  // the continuous design from synthesis
    StateSpace h_continuous;       // H(s) of eq 10 (e -> y), may be unstable
    double gamma_opt_continuous = 0.0;
    WplaneSolver solver;           // empty: no sampled design (continuous path only)
    // the same solver at a given backoff (used: the backoff it settled on); empty: `solver`
    std::function<WplaneSolution(const StateSpace& pw, double backoff, double* used)> solver_at;
};

struct Candidate {
    std::string path;    // "sampled", "naive" (continuous, reduced, Tustin) or "constant"
    std::string method;  // "full", "bt", "bsp", "clbt", "gain"
    int order = 0;
    StateSpace h;        // discrete, double precision
    sd::LoopFigures fig;
    bool admissible = false;
    std::string note;    // why not admissible
    // [implementation] stiffness_range_n_per_m set: the contact-plant check (sd::stiffness_check)
    bool stiffness_checked = false, stiffness_stable = false;
    double stiffness_worst_max_abs_pole = 0.0, stiffness_worst_n_per_m = 0.0, stiffness_worst_ex = 0.0;
};

// A float32 realization of the chosen H_d and what the emit stage's loop checks say of it.
struct RealizationCheck {
    emit::Coeffs k;                                        // the float32-rounded numbers
    double err = std::numeric_limits<double>::infinity();  // float32 recursion vs double convolution, relative
    double cl_max_abs_pole = std::numeric_limits<double>::quiet_NaN();  // sampled loop, float32 numbers
    double stiffness_worst = std::numeric_limits<double>::quiet_NaN();  // contact plant over the range (if checked)
    bool stiffness_stable = false;
    bool ok = false;   // passes every loop check
    std::string note;  // why not, when !ok
};

// The block-diagonal modal realization (O(nx) executor update) is emitted when it passes the
// loop checks and its float32 error is at most this factor times the balanced one's: the factor
// the golden vectors already allow between float32 recursions of one realization
// (emit::golden_stats: tolerance 10x the measured error).
constexpr double kModalErrFactor = 10.0;
// No realization is emitted whose float32 recursion is further than this (relative to the peak
// output, emit's golden input) from the double-precision response of the realization: the loop
// checks run in double on the rounded coefficients and miss float32 arithmetic error. Measured:
// usable realizations of the specs 2e-7 ... 7e-6; the modal forms of near-non-minimal
// candidates (s3design's second-order lee_yae_high_dc, orders 9 and 11) 1e-2 ... 2e-2, with a
// golden-vector error of 6 % for the order-11 one.
constexpr double kMaxFloat32RelErr = 1e-4;

struct Outcome {
    sd::DesignSpec spec;
    std::string spec_sha256;
    double gamma_opt_discrete = 0.0;  // 0 if no sampled design
    std::vector<Candidate> candidates;
    int chosen = -1;
    std::string reason;
    Eigen::VectorXd hsv_sampled, hsv_naive, clhsv_sampled, clhsv_naive;
    std::string realization;           // "modal" or "balanced"
    double float_err_modal = 0, float_err_balanced = 0;
    RealizationCheck modal_check, balanced_check;  // of the emitted candidate
    sd::LoopFigures emitted;           // from the re-read float32 coefficients
    // the emitted loop's margins per axis (x, z), from the re-read numbers; set when it is stable
    std::array<Margins, 2> emitted_margins{};
    bool have_margins = false;
    sd::StiffnessCheck emitted_stiffness;  // the same, on the stiffness range (if set)
    int emitted_order = 0, full_order = 0;
    double golden_rel_err = 0, golden_snr_db = 0, golden_tol_rel = 0, golden_tol_snr_db = 0;
    double time_s = 0.0;
    // wall time per stage (s), in order: sampled_synthesis_s (the w-plane gamma iterations),
    // reduction_s (splits, Hankel values, balanced/SPA/closed-loop reductions, Tustin),
    // verification_s (every candidate in the sampled loop, the float32 realizations, the emitted
    // numbers), emission_s (compensator.{h,c}, re-read, golden vectors, sampled_dc.toml),
    // plots_s (data and gnuplot). Their sum is time_s less the report formatting.
    std::vector<std::pair<std::string, double>> stage_s;
    std::vector<std::pair<std::string, std::string>> json;  // report.json fields (JSON values)
    std::string markdown;                                   // report.md section
};

// Runs everything and writes DIR/compensator.{h,c}, compensator_golden.{h,c}, sampled_dc.toml,
// implementation plots (*.png via gnuplot) and their data. Throws with a message on failure.
Outcome run_implementation(const Inputs& in);

// The real modal realization (codegen/reduce modal_form: 1x1 and 2x2 diagonal blocks, exact
// zeros outside them) with every block's states scaled by one power of 2,
// t_i = 2^round(log2 sqrt(|B_i| / |C_i|)), so that |B_i| / |C_i| lies in [1/2, 2].
// Why: modal_form normalizes the eigenvectors, which leaves B and C as unbalanced as the modes'
// residues (paper's design: |B| up to 128 against |C| down to 2e-4). The closed loops the loop
// checks build from such a realization are so badly scaled that their eigenvalues (an unscaled
// double EigenSolver) come out wrong by up to 0.23 in |z|: the modal form of
// sampled_rho100_b0.01_lp120hz failed the stiffness-range check with max |z| 1.2258 at
// E = diag(1e5, 1e6) N/m (1.0028 even in double, before any float32 rounding), where the designed
// realization, the balanced one and the same modal one balanced and solved in long double all
// give 0.999178. A power of 2 changes no mantissa: the float32 recursion computes the same
// outputs bit for bit as the unscaled modal form, and A is unchanged (block-diagonal: the
// executor's O(nx) update). Throws as modal_form does (near-defective A).
StateSpace scaled_modal(const StateSpace& h);

// Hogan-style impedance gain for the baseline: the constant h with which the contact dynamics
// s^2 + kv s + (kp + h k_E) of axis i has damping ratio zeta (eq 2 with H = h, E = k_E).
double impedance_gain(double kp, double kv, double stiffness, double zeta);

}  // namespace hc::impl
