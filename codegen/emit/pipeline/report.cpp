// report.cpp: see report.hpp.
#include "codegen/emit/pipeline/report.hpp"

#include <cmath>
#include <sstream>

#include "codegen/emit/pipeline/candidates.hpp"
#include "codegen/emit/pipeline/text.hpp"
#include "codegen/lib/json_text.hpp"

namespace hc::impl {

namespace {

using Fields = std::vector<std::pair<std::string, std::string>>;

std::string q(const std::string& s) { return json_quote(s); }
const char* tf(bool b) { return b ? "true" : "false"; }
// a figure that only a stable loop has (null otherwise)
double if_stable(const sd::LoopFigures& f, double v) { return f.stable ? v : NAN; }

void figures_json(Fields& j, const std::string& prefix, const Candidate& c) {
    const sd::LoopFigures& f = c.fig;
    j.emplace_back(prefix + "gamma", num(f.gamma));
    j.emplace_back(prefix + "max_abs_pole", num(f.max_abs_pole));
    j.emplace_back(prefix + "order", std::to_string(c.order));
    j.emplace_back(prefix + "reduction_method", q(c.method));
    j.emplace_back(prefix + "sff22_dc", num(f.sff_step_dc()));
    j.emplace_back(prefix + "sxx11_dc", num(f.sxx_first_dc()));
    j.emplace_back(prefix + "step_peak_torque_nm", num(if_stable(f, f.step_peak_torque_nm)));
    j.emplace_back(prefix + "step_settling_s", num(if_stable(f, f.step_settling_s)));
    j.emplace_back(prefix + "nyquist_chatter", num(if_stable(f, f.nyquist_chatter)));
    j.emplace_back(prefix + "nyquist_chatter_torque_nm", num(if_stable(f, f.nyquist_chatter_torque_nm)));
}

std::string realization_json(const RealizationCheck& r) {
    return "{\"float32_rel_err\": " + num(r.err) + ", \"closed_loop_max_abs_pole\": " + num(r.cl_max_abs_pole) +
           ", \"stiffness_worst_max_abs_pole\": " + num(r.stiffness_worst) + ", \"passes_loop_checks\": " + tf(r.ok) +
           ", \"note\": " + json_quote(r.note) + "}";
}

// ts, kind, gammas, orders, path, realization, the emitted numbers' nominal figures
void emitted_json(Fields& j, const Outcome& oc, const hc::Spec& spec) {
    const Candidate& ch = oc.candidates[oc.chosen];
    const sd::LoopFigures& e = oc.emitted;
    j.emplace_back("ts_s", num(spec.implementation.ts_s));
    j.emplace_back("delay_steps", std::to_string(spec.implementation.delay_steps));
    j.emplace_back("compensator_kind", q(spec.compensator_kind));
    j.emplace_back("gamma_opt_discrete", oc.gamma_opt_discrete > 0 ? num(oc.gamma_opt_discrete) : "null");
    j.emplace_back("gamma_emitted", num(e.gamma));
    j.emplace_back("emitted_max_abs_pole", num(e.max_abs_pole));
    j.emplace_back("emitted_closed_loop_stable", tf(e.stable));
    j.emplace_back("emitted_order", std::to_string(oc.emitted_order));
    j.emplace_back("full_order", std::to_string(oc.full_order));
    j.emplace_back("emitted_path", q(ch.path));
    j.emplace_back("reduction_method", q(ch.method));
    j.emplace_back("realization", q(oc.realization));
    j.emplace_back("float32_rel_err_modal", num(oc.float_err_modal));
    j.emplace_back("float32_rel_err_balanced", num(oc.float_err_balanced));
    if (oc.realization == "modal" || oc.realization == "balanced") {
        j.emplace_back("realization_modal", realization_json(oc.modal_check));
        j.emplace_back("realization_balanced", realization_json(oc.balanced_check));
    }
    j.emplace_back("sff22_dc_emitted", num(e.sff_step_dc()));
    j.emplace_back("sxx11_dc_emitted", num(e.sxx_first_dc()));
    j.emplace_back("sff_dc_emitted", mat_json(e.sff));
    j.emplace_back("sfx_dc_emitted", mat_json(e.sfx));
    j.emplace_back("step_force_n", num(e.step_force_n));
    j.emplace_back("step_peak_torque_nm", num(if_stable(e, e.step_peak_torque_nm)));
    j.emplace_back("step_settling_s", num(if_stable(e, e.step_settling_s)));
    j.emplace_back("nyquist_chatter", num(if_stable(e, e.nyquist_chatter)));
    j.emplace_back("nyquist_chatter_torque_nm", num(if_stable(e, e.nyquist_chatter_torque_nm)));
}

// the emitted numbers on the stiffness range (if set) and their margins (if stable)
void range_and_margins_json(Fields& j, const Outcome& oc, const hc::Spec& spec) {
    const hc::Spec::Implementation& im = spec.implementation;
    if (im.has_stiffness_range()) {
        const sd::StiffnessCheck& k = oc.emitted_stiffness;
        std::string ks = "[", a0 = "[", a1 = "[";
        for (size_t i = 0; i < k.x_free.size(); ++i) {
            ks += std::string(i ? ", " : "") + num(k.x_free[i].stiffness_n_per_m);
            a0 += std::string(i ? ", " : "") + num(k.x_free[i].max_abs_pole);
            a1 += std::string(i ? ", " : "") + num(k.x_spec[i].max_abs_pole);
        }
        j.emplace_back("stiffness_range_n_per_m", "[" + num(im.stiffness_range_n_per_m[0]) + ", " + num(im.stiffness_range_n_per_m[1]) + "]");
        j.emplace_back("stiffness_grid_n_per_m", ks + "]");
        j.emplace_back("emitted_stiffness_max_abs_pole_x_free", a0 + "]");
        j.emplace_back("emitted_stiffness_max_abs_pole_x_spec", a1 + "]");
        j.emplace_back("emitted_stiffness_stable", tf(oc.emitted.stable && k.stable));
        j.emplace_back("emitted_stiffness_worst_max_abs_pole", num(k.worst_max_abs_pole));
    }
    if (oc.have_margins)
        for (size_t a = 0; a < oc.emitted_margins.size(); ++a) {
            const Margins& m = oc.emitted_margins[a];
            const std::string p = "loop_" + spec.arm.task_axes.at(a) + "_";
            j.emplace_back(p + "gain_margin_db", num(m.gain_margin_db));
            j.emplace_back(p + "phase_crossover_rad_s", num(m.phase_crossover_rad_s));
            j.emplace_back(p + "phase_margin_deg", num(m.phase_margin_deg));
            j.emplace_back(p + "gain_crossover_rad_s", num(m.gain_crossover_rad_s));
        }
}

std::string candidate_json(const Outcome& oc, int i) {
    const Candidate& c = oc.candidates[static_cast<size_t>(i)];
    const sd::LoopFigures& f = c.fig;
    return "{\"path\": " + json_quote(c.path) + ", \"method\": " + json_quote(c.method) + ", \"order\": " + std::to_string(c.order) +
           ", \"stable\": " + tf(f.stable) + ", \"max_abs_pole\": " + num(f.max_abs_pole) + ", \"gamma\": " + num(f.gamma) +
           ", \"sff22_dc\": " + num(f.sff_step_dc()) + ", \"sxx11_dc\": " + num(f.sxx_first_dc()) +
           ", \"step_peak_torque_nm\": " + num(if_stable(f, f.step_peak_torque_nm)) +
           ", \"step_settling_s\": " + num(if_stable(f, f.step_settling_s)) +
           ", \"nyquist_chatter\": " + num(if_stable(f, f.nyquist_chatter)) +
           ", \"nyquist_chatter_torque_nm\": " + num(if_stable(f, f.nyquist_chatter_torque_nm)) +
           (c.stiffness_checked ? ", \"stiffness_worst_max_abs_pole\": " + num(c.stiffness_worst_max_abs_pole) : std::string()) +
           ", \"admissible\": " + tf(c.admissible) + ", \"chosen\": " + tf(i == oc.chosen) +
           ", \"name\": " + json_quote(c.path + "/" + c.method + "/" + std::to_string(c.order)) + ", \"full\": " + tf(c.full) +
           ", \"failed\": " + tf(!c.failure.empty()) + ", \"stiffness_checked\": " + tf(c.stiffness_checked) +
           ", \"stiffness_stable\": " + (c.stiffness_checked ? tf(c.stiffness_stable) : "null") +
           ", \"stiffness_worst_n_per_m\": " + num(c.stiffness_checked ? c.stiffness_worst_n_per_m : NAN) +
           ", \"stiffness_worst_ex_n_per_m\": " + num(c.stiffness_checked ? c.stiffness_worst_ex : NAN) +
           ", \"stiffness_points_checked\": " + std::to_string(c.stiffness_checked ? c.stiffness_points_checked : 0) +
           ", \"rank\": " + (c.rank > 0 ? std::to_string(c.rank) : "null") + ", \"reason\": " + json_quote(reason_of(oc, i)) + "}";
}

// the candidates, their counts and the criteria they were selected by
void candidates_json(Fields& j, const Outcome& oc, const SelectionCriteria& cr) {
    std::string a = "[";
    int failed = 0;
    for (size_t i = 0; i < oc.candidates.size(); ++i) {
        a += std::string(i ? ", " : "") + candidate_json(oc, static_cast<int>(i));
        failed += oc.candidates[i].failure.empty() ? 0 : 1;
    }
    j.emplace_back("candidates", a + "]");
    j.emplace_back("candidates_total", std::to_string(oc.candidates.size()));
    j.emplace_back("candidates_failed", std::to_string(failed));
    j.emplace_back("selection_criteria", "{\"reduction_tol\": " + num(cr.reduction_tol) + ", \"tau_max_nm\": " + num(cr.tau_max_nm) +
                                             ", \"chatter_limit\": " + num(cr.chatter_limit) + ", \"fixed_order\": " +
                                             (cr.fixed_order >= 0 ? std::to_string(cr.fixed_order) : "null") +
                                             ", \"stiffness_range_required\": " + tf(cr.range_required) + "}");
}

}  // namespace

References references_of(const std::vector<Candidate>& cs, double reduction_tol) {
    References r;
    r.sampled_full = full_of(cs, kPathSampled);
    r.naive_full = full_of(cs, kPathContinuous);
    if (r.naive_full) {
        for (const Candidate& c : cs)
            if (c.path == kPathContinuous && c.fig.stable && c.fig.gamma <= (1 + reduction_tol) * r.naive_full->fig.gamma &&
                (!r.naive || c.order < r.naive->order))
                r.naive = &c;
        if (!r.naive) r.naive = r.naive_full;
    }
    return r;
}

std::string reason_of(const Outcome& oc, int i) {
    const Candidate& c = oc.candidates[static_cast<size_t>(i)];
    if (i == oc.chosen) return oc.reason;
    if (!c.note.empty()) return c.note;
    return "admissible; ranked " + std::to_string(c.rank) + ", after the emitted one by (order, gamma)";
}

std::string margins_text(const Margins& m) {
    return "GM " + (std::isfinite(m.gain_margin_db) ? g6(m.gain_margin_db) + " dB at " + g6(m.phase_crossover_rad_s) + " rad/s"
                                                    : std::string("inf (no phase crossover)")) +
           ", PM " + (std::isfinite(m.phase_margin_deg) ? g6(m.phase_margin_deg) + " deg at " + g6(m.gain_crossover_rad_s) + " rad/s"
                                                       : std::string("inf (no gain crossover)"));
}

std::vector<std::pair<std::string, std::string>> report_json(const Outcome& oc, const ReportContext& cx) {
    Fields j;
    emitted_json(j, oc, cx.spec);
    range_and_margins_json(j, oc, cx.spec);
    j.emplace_back("golden_rel_err", num(oc.golden_rel_err));
    j.emplace_back("golden_snr_db", num(oc.golden_snr_db));
    j.emplace_back("hsv_sampled", vec_json(oc.hsv_sampled));
    j.emplace_back("closed_loop_hsv_sampled", vec_json(oc.clhsv_sampled));
    j.emplace_back("hsv_naive", vec_json(oc.hsv_naive));
    j.emplace_back("closed_loop_hsv_naive", vec_json(oc.clhsv_naive));
    const References r = references_of(oc.candidates, cx.criteria.reduction_tol);
    if (r.naive) figures_json(j, "naive_", *r.naive);
    if (r.sampled_full) figures_json(j, "sampled_full_", *r.sampled_full);
    candidates_json(j, oc, cx.criteria);
    j.emplace_back("implementation_s", num(oc.time_s));
    return j;
}

}  // namespace hc::impl
