// verify.hpp: the measurements of the implementation pipeline.
//   measure (stage 3): every built candidate in the sampled loop (sd::evaluate: stability,
//     weighted gamma, DC sensitivities, force step torque, Nyquist chatter), and with
//     [implementation] stiffness_range_n_per_m every stable one on the contact plant over that
//     range (sd::stiffness_check on Inputs::range). An evaluation that throws makes the candidate failed, with
//     the message.
//   verify_emitted (after emission): the figures of the re-read float32 numbers: the stiffness
//     range and the margins per axis.
#pragma once

#include <vector>

#include "codegen/emit/pipeline/types.hpp"

namespace hc::impl {

// The contact plant over the spec's stiffness_range_n_per_m (sd::stiffness_check on in.loop, at
// stiffness_grid_points); the range must be set (Spec::Implementation::has_stiffness_range).
sd::StiffnessCheck range_check(const StateSpace& h, const Inputs& in);

// The candidates with their figures (in the same order); the sampled loops run on up to two
// threads (independent evaluations, stored in order).
std::vector<Candidate> measure(std::vector<Candidate> cs, const Inputs& in);

struct EmittedChecks {
    std::vector<Margins> margins;  // per axis (the paper's x, z); set when the loop is stable
    bool have_margins = false;
    sd::StiffnessCheck stiffness;      // set with a stiffness range and a stable loop
};
EmittedChecks verify_emitted(const StateSpace& emitted_h, const sd::LoopFigures& emitted, const Inputs& in);

}  // namespace hc::impl
