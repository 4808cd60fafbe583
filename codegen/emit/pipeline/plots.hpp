// plots.hpp: the implementation figures of an emitted design (PNG via gnuplot, data files
// and scripts beside them in dir): impl_bode_compensator (emitted H against the sampled full
// order and the continuous path), impl_bode_loop (each axis's loop broken at y, margins marked),
// impl_sensitivity (S_xx,11 and S_ff,22 against the weights) and impl_force_step (f_s,z and
// torques, emitted against the continuous path). Throws if gnuplot fails (its messages in
// dir/impl_plots_1.gp.err, impl_plots_2.gp.err: two gnuplots, half of the scripts each).
#pragma once

#include <array>
#include <string>

#include "codegen/emit/pipeline/types.hpp"

namespace hc::impl {

// chosen: the emitted candidate with the emitted numbers' figures; full, naive: the reference
// rows (may be null); gamma_ref: the gamma the weights are scaled by in the sensitivity figure.
void write_plots(const std::string& dir, const Inputs& in, const Candidate& chosen, const StateSpace& emitted_h,
                 const Candidate* full, const Candidate* naive, double gamma_ref, const std::vector<Margins>& margins);

}  // namespace hc::impl
