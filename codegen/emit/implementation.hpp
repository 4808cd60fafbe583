// implementation.hpp: hinfgen's implementation stages, run after synthesis, as a pipeline of
// stages with typed inputs and outputs (codegen/emit/pipeline/, one file each; README.md):
//   1. candidates: the sampled-data design at [implementation] ts_s / delay_steps (the discrete
//      generalized plant of the loop that runs, codegen/sampled, mapped to the w-plane, solved by
//      the standard-problem solver handed in, mapped back: H_d), its rho x100 and force low-pass
//      variants, and the paper's continuous path (the continuous H, reduced, Tustin);
//   2. reduce: balanced truncation, DC-matched balanced SPA, closed-loop balancing of each;
//   3. measure: every candidate in the sampled loop, and with [implementation]
//      stiffness_range_n_per_m on the contact plant (codegen/sampled/contact_plant.hpp) over
//      that range;
//   4. select: a pure function of the figures and the spec's criteria: lowest order that is
//      stable (on the range), within reduction_tol of its path's full-order gamma and of the
//      sampled optimum, whose force-step torque stays under tau_max and whose Nyquist torque
//      component stays under chatter_limit of the peak; every other candidate ranked as a
//      fallback or rejected, each with its reason;
//   5. realize: the first ranked candidate in a float32 realization that passes the loop checks
//      (block-diagonal modal, scaled, O(nx) update, when its measured float32 error is within
//      kModalErrFactor of the balanced one's, else balanced);
//   6. emit: compensator.{h,c}, the re-read numbers checked bit for bit, golden vectors,
//      sampled_dc.toml; verification from the re-read numbers; plots;
//   7. report: report.json fields (every candidate with its figures, rank and reason) and the
//      report.md section.
// A candidate that meets no criterion is emitted only with force (a fallback tier); a
// compensator whose sampled loop (from the emitted numbers) is unstable is refused unless force.
#pragma once

#include "codegen/emit/pipeline/realize.hpp"
#include "codegen/emit/pipeline/types.hpp"

namespace hc::impl {

// Runs every stage and writes DIR/compensator.{h,c}, compensator_golden.{h,c}, sampled_dc.toml,
// implementation plots (*.png via gnuplot) and their data. Throws with a message on failure.
Outcome run_implementation(const Inputs& in);

// Hogan-style impedance gain for the baseline: the constant h with which the contact dynamics
// s^2 + kv s + (kp + h k_E) of axis i has damping ratio zeta (eq 2 with H = h, E = k_E).
double impedance_gain(double kp, double kv, double stiffness, double zeta);

}  // namespace hc::impl
