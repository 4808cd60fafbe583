// loop_from_spec.hpp: the sampled loop's physical model (sd::LoopSpec: environment, target, arm,
// weights, step and delay) made from the one parsed and validated spec (hc::Spec,
// codegen/synth/spec.hpp, where the schema, ranges, defaults and errors are). Nothing here reads
// TOML or holds a spec field of its own: the implementation stages read every other key from
// hc::Spec itself.
#pragma once

#include "codegen/sampled/sampled_loop.hpp"
#include "spec.hpp"

namespace hc::sd {

// The loop of a validated spec: Ts, delay and prewarp of [implementation], E = diag(stiffness),
// kv, kp, J, Lambda, W1x, W1f, W2x = E^-1 and W2f = 0 (eq 27, the only ones the spec accepts),
// rho. Throws hc::SpecError [unsupported] for what the implementation stages do not model
// (check_implementation_scope: 1 to 6 axes, one joint per axis, stiffness only).
LoopSpec loop_of(const hc::Spec& spec);

}  // namespace hc::sd
