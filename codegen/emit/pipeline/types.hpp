// types.hpp: the data the implementation pipeline's stages hand each other (README.md of this
// folder: the stages in order). Plain data; every stage takes what it reads as an argument and
// returns what it makes.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "codegen/emit/emit.hpp"
#include "codegen/lib/margins.hpp"
#include "codegen/lib/state_space.hpp"
#include "codegen/sampled/contact_plant.hpp"
#include "codegen/sampled/loop_from_spec.hpp"
#include "codegen/sampled/sampled_loop.hpp"

namespace hc::impl {

// Solves the continuous standard problem for the w-plane plant (inputs [w; u], outputs [z; y],
// nmeas = ncon = m, the axes): returns gamma_opt and the controller u = K y.
struct WplaneSolution {
    double gamma_opt = 0.0;
    StateSpace k;
    double backoff = 0.0;  // the backoff the central controller was formed at
};
using WplaneSolver = std::function<WplaneSolution(const StateSpace& pw, int nmeas, int ncon)>;

// The stiffness-range grid of a spec on its loop (sd::stiffness_grid over
// stiffness_range_n_per_m at stiffness_grid_points), or an empty one without a range.
inline sd::StiffnessGrid range_grid(const hc::Spec& spec, const sd::LoopSpec& loop) {
    const hc::Spec::Implementation& im = spec.implementation;
    if (!im.has_stiffness_range()) return {};
    return sd::stiffness_grid(loop, im.stiffness_range_n_per_m.at(0), im.stiffness_range_n_per_m.at(1), im.stiffness_grid_points);
}

struct Inputs {
    // spec: the one parsed spec (hc::parse_spec), read by every stage; loop: its sampled loop,
    // made from it once here (sd::loop_of; throws SpecError [unsupported] as that does)
    explicit Inputs(hc::Spec s) : spec(std::move(s)), loop(sd::loop_of(spec)), range(range_grid(spec, loop)) {}
    const hc::Spec spec;
    const sd::LoopSpec loop;
    // the contact plants of the spec's stiffness_range_n_per_m (empty without one), built once
    // for every compensator checked on it (verify.hpp range_check)
    const sd::StiffnessGrid range;
    std::string out_dir, version = "0";
    bool force = false;
    bool plots = true;  // the implementation figures (data, gnuplot scripts, PNGs; plots.hpp)
    bool have_continuous = false;  // the continuous design from synthesis
    StateSpace h_continuous;       // H(s) of eq 10 (e -> y), may be unstable
    double gamma_opt_continuous = 0.0;
    WplaneSolver solver;           // empty: no sampled design (continuous path only)
    // the same solver at a given backoff (used: the backoff it settled on); empty: `solver`
    std::function<WplaneSolution(const StateSpace& pw, double backoff, double* used)> solver_at;
};

// Which reductions a design gets (reduce.hpp).
enum class Reductions { all, closed_loop_only, none };

// One designed compensator of a path, before reduction (candidates.hpp). A design whose solver
// threw has an empty h and its exception's message in `failure`; it stays in the pipeline as a
// failed candidate.
struct Design {
    std::string path;
    StateSpace h;  // discrete (sampled paths, constant) or continuous (the paper's path)
    Reductions reductions = Reductions::all;
    std::string failure;
};

struct Candidate {
    std::string path;    // "sampled", "naive" (continuous, reduced, Tustin) or "constant", ...
    std::string method;  // "full", "bt", "bsp", "clbt", "gain"
    int order = 0;       // -1: a reduction method that failed before any order (see failure)
    bool full = false;   // the path's unreduced design: its gamma is the path's reference
    StateSpace h;        // discrete, double precision (empty if failure is set)
    std::string failure; // the design, reduction or evaluation threw: "failed: <message>"
    sd::LoopFigures fig;
    // [implementation] stiffness_range_n_per_m set: the contact-plant check, stopped at the first
    // unstable point (sd::stiffness_screen): worst_* is the worst point of the whole grid when
    // stiffness_stable, that first unstable point otherwise
    bool stiffness_checked = false, stiffness_stable = false;
    double stiffness_worst_max_abs_pole = 0.0, stiffness_worst_n_per_m = 0.0, stiffness_worst_ex = 0.0;
    int stiffness_points_checked = 0;
    std::string stiffness_worst_at;  // that point named by the task axes (sd::stiffness_point_text)
    // the selection's verdict (select.hpp), then the realization's (realize.hpp)
    bool admissible = false;
    int rank = 0;        // 1 = emitted, 2, 3, ...: the preference order; 0 = not ranked
    std::string note;    // why not admissible (or why no realization of it passes)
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

// Wall time of the stages (s), accumulated by the driver (Outcome::stage_s).
struct StageTimes {
    double sampled_synthesis_s = 0, reduction_s = 0, verification_s = 0, emission_s = 0, plots_s = 0;
};

// Hankel singular values of one path (reduce.hpp): open loop (stable part) and closed-loop weighted.
struct PathHsv {
    Eigen::VectorXd hsv, clhsv;
};

struct Outcome {
    double gamma_opt_discrete = 0.0;  // 0 if no sampled design
    double sampled_backoff = 0.0;     // the backoff of the "sampled" design (0 if none)
    std::vector<Candidate> candidates;
    int chosen = -1;
    std::string reason;
    Eigen::VectorXd hsv_sampled, hsv_naive, clhsv_sampled, clhsv_naive;
    std::string realization;           // "modal" or "balanced"
    double float_err_modal = 0, float_err_balanced = 0;
    RealizationCheck modal_check, balanced_check;  // of the emitted candidate
    sd::LoopFigures emitted;           // from the re-read float32 coefficients
    // the emitted loop's margins per axis (the paper's x, z), from the re-read numbers; set when it is stable
    std::vector<Margins> emitted_margins;
    bool have_margins = false;
    sd::StiffnessCheck emitted_stiffness;  // the same, on the stiffness range (if set)
    int emitted_order = 0, full_order = 0;
    double golden_rel_err = 0, golden_snr_db = 0, golden_tol_rel = 0, golden_tol_snr_db = 0;
    double time_s = 0.0;
    // wall time per stage (s), in order: sampled_synthesis_s (the w-plane gamma iterations),
    // reduction_s (splits, Hankel values, balanced/SPA/closed-loop reductions, Tustin),
    // verification_s (every candidate in the sampled loop and on the stiffness range, the
    // float32 realizations, the emitted numbers), emission_s (compensator.{h,c}, re-read, golden
    // vectors, sampled_dc.toml), plots_s (data and gnuplot). Their sum is time_s less the report
    // formatting.
    std::vector<std::pair<std::string, double>> stage_s;
    std::vector<std::pair<std::string, std::string>> json;  // report.json fields (JSON values)
    std::string markdown;                                   // report.md section
};

// The first candidate of `path` that is its path's full-order design, or null.
const Candidate* full_of(const std::vector<Candidate>& cs, const std::string& path);

}  // namespace hc::impl
