// emit.hpp: stage 6 of the implementation pipeline: the chosen float32 numbers written as
// compensator.{h,c} (codegen/emit/emit.hpp), re-read from compensator.c and compared bit for bit
// with those written, the golden vectors, and (stable loop) sampled_dc.toml.
#pragma once

#include <string>
#include <vector>

#include "codegen/emit/pipeline/types.hpp"

namespace hc::impl {

// What the banner states besides the numbers.
struct EmitFacts {
    std::string version, path, method, realization;
    int emitted_order = 0, full_order = 0;
    bool have_continuous = false;
    double gamma_opt_continuous = 0.0, gamma_opt_discrete = 0.0;
};

// The emit layer's description of the design: numbers, loop constants, banner lines.
emit::DesignData design_data(const Inputs& in, const emit::Coeffs& co, const sd::LoopFigures& pre, const EmitFacts& f);

// The stiffest surface the design is checked on: the largest of the spec's stiffness_n_per_m and
// the upper end of its stiffness_range_n_per_m (if set).
double stiffness_max_n_per_m(const hc::Spec& spec);

struct Emission {
    emit::Coeffs back;         // the numbers re-read from compensator.c (bit-identical to written)
    emit::GoldenStats golden;
};

// Writes into out_dir; `emitted` are the figures of the numbers (for sampled_dc.toml). Throws if
// the re-read numbers differ from those written.
Emission emit_design(const std::string& out_dir, const emit::DesignData& dd, const sd::LoopFigures& emitted, const sd::LoopSpec& s);

}  // namespace hc::impl
