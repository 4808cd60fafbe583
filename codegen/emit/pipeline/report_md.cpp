// report_md.cpp: the report.md section of report.hpp.
#include <cmath>
#include <sstream>

#include "codegen/emit/pipeline/report.hpp"
#include "codegen/emit/pipeline/text.hpp"

namespace hc::impl {

namespace {

std::string if_stable(const sd::LoopFigures& f, double v) { return f.stable ? g6(v) : "-"; }

// the summary table: optima, the emitted numbers, the reference rows; the emitted line
void summary_md(std::ostringstream& md, const Outcome& oc, const ReportContext& cx) {
    const hc::Spec::Implementation& im = cx.spec.implementation;
    const Candidate& ch = oc.candidates[oc.chosen];
    const References r = references_of(oc.candidates, cx.criteria.reduction_tol);
    md << "## Implementation: the sampled loop (ts = " << g6(im.ts_s) << " s, delay " << im.delay_steps << " step(s))\n\n";
    md << "| | gamma (weighted norm) | max abs pole | order | S_ff,22(DC) | S_xx,11(DC) | step peak torque (N m) | settling (s) | Nyquist chatter (m/s^2) | Nyquist torque (N m) |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|\n";
    if (cx.have_continuous) md << "| continuous optimum (s-plane, synthesis) | " << g6(cx.gamma_opt_continuous) << " | | | | | | | | |\n";
    if (oc.gamma_opt_discrete > 0) md << "| sampled-data optimum (gamma_opt_discrete) | " << g6(oc.gamma_opt_discrete) << " | | | | | | | | |\n";
    auto row = [&](const std::string& label, const sd::LoopFigures& f, int order) {
        md << "| " << label << " | " << g6(f.gamma) << " | " << g6(f.max_abs_pole) << " | " << order << " | "
           << if_stable(f, f.sff_step_dc()) << " | " << if_stable(f, f.sxx_first_dc()) << " | " << if_stable(f, f.step_peak_torque_nm) << " | "
           << if_stable(f, f.step_settling_s) << " | " << if_stable(f, f.nyquist_chatter) << " | "
           << if_stable(f, f.nyquist_chatter_torque_nm) << " |\n";
    };
    row("**emitted** (float32, re-read): " + ch.path + " " + ch.method, oc.emitted, oc.emitted_order);
    if (r.sampled_full) row("sampled-data design, full order", r.sampled_full->fig, r.sampled_full->order);
    if (r.naive_full) row("continuous path, full order, Tustin", r.naive_full->fig, r.naive_full->order);
    if (r.naive && r.naive != r.naive_full) row("continuous path, its own reduction (naive_*)", r.naive->fig, r.naive->order);
    md << "\n**Emitted:** " << ch.path << " / " << ch.method << " / order " << oc.emitted_order << ", realization "
       << oc.realization << " (float32 relative error: modal " << g6(oc.float_err_modal) << ", balanced " << g6(oc.float_err_balanced)
       << "). Why: " << oc.reason << ".\n\n";
}

void realization_md(std::ostringstream& md, const Outcome& oc) {
    if (oc.realization != "modal" && oc.realization != "balanced") return;
    md << "**Realization** (the emitted candidate, float32 numbers, the same loop checks for both):\n\n"
          "| realization | executor update | float32 rel. error | sampled loop max abs z | stiffness range worst max abs z | passes |\n"
          "|---|---|---|---|---|---|\n";
    auto rrow = [&](const char* name, const char* cost, const RealizationCheck& r) {
        md << "| " << name << " | " << cost << " | " << g6(r.err) << " | " << g6(r.cl_max_abs_pole) << " | "
           << (std::isfinite(r.stiffness_worst) ? g6(r.stiffness_worst) : std::string("-")) << " | "
           << (r.ok ? std::string("yes") : "no: " + r.note) << " |\n";
    };
    rrow("modal (1x1/2x2 blocks, power-of-2 scaled B/C)", "O(nx): block-diagonal A", oc.modal_check);
    rrow("balanced", "O(nx^2): dense A", oc.balanced_check);
    md << "\nRule: a realization passes when its float32 error is at most " << g6(kMaxFloat32RelErr)
       << " and both loop checks hold with its float32 numbers; the modal form is emitted when it passes and its error is at most "
       << g6(kModalErrFactor) << "x the balanced one's (the factor the golden-vector tolerance allows), else the balanced one if it passes.\n\n";
}

void stiffness_md(std::ostringstream& md, const Outcome& oc, const hc::Spec& spec) {
    const hc::Spec::Implementation& im = spec.implementation;
    if (!im.has_stiffness_range()) return;
    const sd::LoopSpec s = sd::loop_of(spec);
    // the swept (force) axis and the first other one: the paper's z and x
    const int fa = sd::step_axis(s), xa = sd::first_unswept_axis(s);
    const std::string Ez = "E_" + spec.arm.task_axes.at(static_cast<size_t>(fa)),
                      Ex = xa >= 0 ? "E_" + spec.arm.task_axes.at(static_cast<size_t>(xa)) : std::string("E_other");
    const std::string xname = xa >= 0 ? spec.arm.task_axes.at(static_cast<size_t>(xa)) : std::string("other");
    const double ex_n_per_m = xa >= 0 ? spec.stiffness_n_per_m.at(static_cast<size_t>(xa)) : 0.0;  // the spec's E_x (eq 24)
    const std::string ff = std::to_string(fa + 1) + std::to_string(fa + 1);
    const sd::StiffnessCheck& k = oc.emitted_stiffness;
    md << "**Stiffness range** " << g6(im.stiffness_range_n_per_m[0]) << " ... " << g6(im.stiffness_range_n_per_m[1])
       << " N/m: the emitted float32 compensator in the contact plant (the contact force acting on the arm between "
          "samples, its J^T f_s cancellation delayed with the torque; codegen/sampled/contact_plant.hpp), max |z| of "
          "the closed loop per surface stiffness " << Ez << ", with the " << xname << " axis free (" << Ex << " = 0, the HIL's frictionless surface) "
          "and with " << Ex << " = "
       << g6(ex_n_per_m) << " N/m (eq 24). Stable on the whole range: " << (k.stable ? "yes" : "**no**")
       << "; worst max |z| " << g6(k.worst_max_abs_pole) << " (margin " << g6(1.0 - k.worst_max_abs_pole)
       << ") at " << Ez << " = " << g6(k.worst_stiffness) << " N/m.\n\n| " << Ez << " (N/m) | max abs z, " << Ex << " = 0 | max abs z, " << Ex << " = "
       << g6(ex_n_per_m) << " | S_ff," << ff << "(1), " << Ex << " = 0 |\n|---|---|---|---|\n";
    for (size_t i = 0; i < k.x_free.size(); ++i)
        md << "| " << g6(k.x_free[i].stiffness_n_per_m) << " | " << g6(k.x_free[i].max_abs_pole) << " | "
           << g6(k.x_spec[i].max_abs_pole) << " | " << (k.x_free[i].stable ? g6(k.x_free[i].sff22_dc) : "-") << " |\n";
    md << "\n";
}

void hsv_md(std::ostringstream& md, const Outcome& oc) {
    auto line = [&](const char* label, const Eigen::VectorXd& v) {
        if (v.size() == 0) return;
        md << "- " << label << ":";
        for (Eigen::Index i = 0; i < v.size(); ++i) md << " " << g6(v(i));
        md << "\n";
    };
    md << "Hankel singular values (kept: the first emitted_order of the method used):\n\n";
    line("sampled-data H_d, open loop (stable part)", oc.hsv_sampled);
    line("sampled-data H_d, closed-loop weighted", oc.clhsv_sampled);
    line("continuous H, open loop (stable part)", oc.hsv_naive);
    line("continuous H, closed-loop weighted", oc.clhsv_naive);
}

// every candidate with its figures, its rank and its reason (report.json "candidates")
void candidates_md(std::ostringstream& md, const Outcome& oc, const SelectionCriteria& cr) {
    md << "\nAll candidates, each measured in the sampled loop (" << oc.candidates.size() << "), selected by reduction_tol "
       << g6(cr.reduction_tol) << ", tau_max " << g6(cr.tau_max_nm) << " N m, chatter_limit " << g6(cr.chatter_limit) << ", order "
       << (cr.fixed_order >= 0 ? std::to_string(cr.fixed_order) : std::string("auto")) << ", stiffness range "
       << (cr.range_required ? "required" : "not set") << ":\n\n";
    md << "| path | method | order | stable | max abs pole | gamma | S_ff,22(DC) | S_xx,11(DC) | peak torque | settling | Nyquist chatter | Nyquist torque | stiffness range worst max abs z | rank | admissible / reason |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < oc.candidates.size(); ++i) {
        const Candidate& c = oc.candidates[i];
        const auto& f = c.fig;
        const bool chosen = static_cast<int>(i) == oc.chosen;
        md << "| " << c.path << " | " << c.method << " | " << c.order << " | " << (f.stable ? "yes" : "no") << " | "
           << g6(f.max_abs_pole) << " | " << g6(f.gamma) << " | " << if_stable(f, f.sff_step_dc()) << " | " << if_stable(f, f.sxx_first_dc())
           << " | " << if_stable(f, f.step_peak_torque_nm) << " | " << if_stable(f, f.step_settling_s) << " | "
           << if_stable(f, f.nyquist_chatter) << " | " << if_stable(f, f.nyquist_chatter_torque_nm) << " | "
           << (!c.stiffness_checked ? std::string("-")
                                    : c.stiffness_stable ? g6(c.stiffness_worst_max_abs_pole)
                                                         : "> 1 (" + g6(c.stiffness_worst_max_abs_pole) + " at the first unstable point)")
           << " | "
           << (c.rank > 0 ? std::to_string(c.rank) : std::string("-")) << " | "
           << (chosen ? "**chosen**" : (c.admissible ? "admissible" : c.note)) << " |\n";
    }
}

void tail_md(std::ostringstream& md, const Outcome& oc, const std::vector<std::string>& axes) {
    md << "\nGolden vectors: float32 recursion vs double convolution, max relative error " << g6(oc.golden_rel_err) << ", SNR "
       << g6(oc.golden_snr_db) << " dB (recommended tolerance " << g6(oc.golden_tol_rel) << ", " << g6(oc.golden_tol_snr_db) << " dB).\n\n";
    if (oc.have_margins) {
        md << "**Margins** of the sampled loop with the emitted numbers, one axis at a time (broken at the compensator "
              "output y, the other " << (oc.emitted_margins.size() == 2 ? "axis" : "axes") << " closed; codegen/sampled/loop_margins.hpp): ";
        for (size_t a = 0; a < oc.emitted_margins.size(); ++a)
            md << (a ? "; " : "") << axes.at(a) << ": " << margins_text(oc.emitted_margins[a]);
        md << ".\n\n";
    }
    if (oc.emitted.stable)
        md << "![compensator Bode](impl_bode_compensator.png)\n\n![sampled loop Bode with margins](impl_bode_loop.png)\n\n"
              "![sampled-loop sensitivities](impl_sensitivity.png)\n\n"
              "![force step](impl_force_step.png)\n\n";
    md << "Implementation stages took " << g6(oc.time_s) << " s.\n";
}

}  // namespace

std::string report_markdown(const Outcome& oc, const ReportContext& cx) {
    std::ostringstream md;
    summary_md(md, oc, cx);
    realization_md(md, oc);
    stiffness_md(md, oc, cx.spec);
    hsv_md(md, oc);
    candidates_md(md, oc, cx.criteria);
    tail_md(md, oc, cx.spec.arm.task_axes);
    return md.str();
}

}  // namespace hc::impl
