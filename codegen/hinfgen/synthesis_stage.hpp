// synthesis_stage.hpp: hinfgen's first stage: the continuous design of the paper's
// force compensator, its figures and its report keys.
#pragma once

#include <string>

#include "model_matching.hpp"
#include "report.hpp"
#include "spec.hpp"

namespace hc {

// Paper's figures for its example (sec V), reported beside ours.
constexpr double kPaperSff22Dc = 0.1064;
constexpr double kPaperSxx11Dc = 5.335e-6;

// Checks the continuous design d = design_continuous(spec) independently (closed loop from the
// realized Q, |W1f,22 S_ff,22| on a dense grid, Q and H stable), adds the report keys, writes
// report.md and (if figures) the data and gnuplot script of figures 3-5 (figures.gp, rendered
// by the caller) into out_dir. Throws on any failed check. Reads only its arguments and writes
// only report and out_dir: it may run beside the implementation stage.
void check_and_report_synthesis(const Spec& spec, const ContinuousDesign& d, const std::string& out_dir, Report& report,
                                bool figures);


}  // namespace hc
