// candidates.hpp: stage 1 of the implementation pipeline, the designs to reduce and compare.
//   constant kind: the spec's gain ("constant", no reductions);
//   with a w-plane solver: the sampled-data design at the spec's weights ("sampled"), the same
//     with the torque weight rho raised 100x ("sampled_rho100": it penalizes the Nyquist
//     component of the command that the force cannot see; judged with the spec's weights), and
//     with force_lowpass_hz the rho x100 design at force_lowpass_backoff with a low-pass on the z
//     force error ahead of it ("sampled_rho100_b<backoff>_lp<fc>hz": rolls off H where a stiffer
//     surface's contact mode sits, codegen/sampled/README.md "Stiffness robustness"; closed-loop
//     reductions only, the open-loop ones of the filtered H were all unstable);
//   each of "sampled" and "sampled_rho100" also at the next two rungs of the solver's backoff
//     ladder above the one it settled on ("<path>_b<backoff>", closed-loop reductions only; why:
//     candidates.cpp, add_backoff_rungs);
//   with the continuous design from synthesis: the paper's path ("naive": H of eq 10, reduced,
//     then Tustin).
// The first sampled design defines gamma_opt_discrete, the reference of every comparison: its
// solver's exception propagates (hinfgen exits with it). Every other design whose solver throws
// is returned with the message as its failure, and stays a candidate with that reason.
#pragma once

#include <vector>

#include "codegen/emit/pipeline/types.hpp"

namespace hc::impl {

// Path names (Candidate::path): the report's reference rows look these up.
inline const char* const kPathSampled = "sampled";
inline const char* const kPathContinuous = "naive";
inline const char* const kPathConstant = "constant";

struct Designs {
    std::vector<Design> list;         // in the order above
    double gamma_opt_discrete = 0.0;  // of "sampled"; 0 without a solver
    double sampled_backoff = 0.0;     // the backoff "sampled" was formed at
    double synthesis_s = 0.0;         // wall time in the solver
};

// Throws if the spec gives no design at all (neither a solver nor a continuous design).
Designs design_candidates(const Inputs& in);

}  // namespace hc::impl
