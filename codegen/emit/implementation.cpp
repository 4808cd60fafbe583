// implementation.cpp: see implementation.hpp. The driver: each stage's output is the next one's
// input (codegen/emit/pipeline/).
#include "codegen/emit/implementation.hpp"

#include <algorithm>
#include <chrono>

#include "codegen/emit/pipeline/candidates.hpp"
#include "codegen/emit/pipeline/emit.hpp"
#include "codegen/emit/pipeline/parallel.hpp"
#include "codegen/emit/pipeline/plots.hpp"
#include "codegen/emit/pipeline/reduce.hpp"
#include "codegen/emit/pipeline/report.hpp"
#include "codegen/emit/pipeline/select.hpp"
#include "codegen/emit/pipeline/text.hpp"
#include "codegen/emit/pipeline/verify.hpp"

namespace hc::impl {

namespace {

constexpr const char* kFile = "codegen/emit/implementation.cpp";
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Stage 2 over every design, in order; the Hankel values of the two reference paths into oc.
// The designs are reduced on two threads (parallel.hpp).
std::vector<Candidate> reduce_all(const Designs& designs, const Inputs& in, Outcome& oc) {
    std::vector<Reduced> rs(designs.list.size());
    parallel_for(rs.size(), [&](size_t i) { rs[i] = reduce(designs.list[i], in); });
    std::vector<Candidate> out;
    for (size_t i = 0; i < rs.size(); ++i) {
        const Design& d = designs.list[i];
        Reduced& r = rs[i];
        if (d.path == kPathSampled) oc.hsv_sampled = r.hsv.hsv, oc.clhsv_sampled = r.hsv.clhsv;
        if (d.path == kPathContinuous) oc.hsv_naive = r.hsv.hsv, oc.clhsv_naive = r.hsv.clhsv;
        out.insert(out.end(), r.candidates.begin(), r.candidates.end());
    }
    return out;
}

// The verdicts of selection and realization into the candidates: admissible, note, rank (the
// selection's order without the candidates no realization of which passes; the emitted one 1).
void apply_verdicts(std::vector<Candidate>& cs, const Selection& sel, const Realization& re) {
    for (size_t i = 0; i < cs.size(); ++i) {
        cs[i].admissible = sel.verdicts[i].admissible;
        cs[i].note = sel.verdicts[i].reason;
    }
    for (const auto& [i, why] : re.rejected) {
        cs[static_cast<size_t>(i)].admissible = false;
        cs[static_cast<size_t>(i)].note = why;
    }
    int rank = 0;
    if (!re.passed) cs[static_cast<size_t>(re.pick)].rank = ++rank;
    else
        for (const Ranked& r : sel.ranked)
            if (std::none_of(re.rejected.begin(), re.rejected.end(), [&](const auto& x) { return x.first == r.index; }))
                cs[static_cast<size_t>(r.index)].rank = ++rank;
}

// Not meeting what the spec asks is an error unless the caller asked to emit anyway.
void refuse_fallback(const std::string& name, const Outcome& oc, const SelectionCriteria& cr) {
    const Candidate& ch = oc.candidates[oc.chosen];
    fail_in(kFile, "refusing to emit " + name + ": no candidate meets every criterion of the spec (" + oc.reason +
                       "); the best fallback, " + ch.path + "/" + ch.method + " order " + std::to_string(ch.order) + ": gamma " +
                       g6(ch.fig.gamma) + " against the sampled-data optimum " + g6(oc.gamma_opt_discrete) + " (reduction_tol " +
                       g6(cr.reduction_tol) + "), force-step peak torque " + g6(ch.fig.step_peak_torque_nm) + " N m (tau_max " +
                       g6(cr.tau_max_nm) + "), Nyquist torque " + g6(ch.fig.nyquist_chatter_torque_nm) + " N m, its note: " +
                       (ch.note.empty() ? std::string("-") : ch.note) +
                       "; every candidate is in report.md's table of the --force run; rerun with --force to emit it anyway");
}

// Stages 1-5: the candidates with their figures and verdicts, the chosen one and its numbers.
Realization choose(const Inputs& in, Outcome& oc, StageTimes& st) {
    const Designs designs = design_candidates(in);
    st.sampled_synthesis_s = designs.synthesis_s;
    oc.gamma_opt_discrete = designs.gamma_opt_discrete;
    oc.sampled_backoff = designs.sampled_backoff;
    auto t = Clock::now();
    std::vector<Candidate> cs = reduce_all(designs, in, oc);
    st.reduction_s += since(t);
    t = Clock::now();
    oc.candidates = measure(std::move(cs), in);
    const SelectionCriteria cr = criteria_of(in.spec.implementation);
    const Selection sel = select(oc.candidates, cr);
    if (sel.ranked.empty()) {
        std::string why;
        for (const Candidate& c : oc.candidates) why += "; " + c.path + "/" + c.method + ": " + c.failure;
        fail_in(kFile, "no candidate of " + in.spec.name + " could be built" + why);
    }
    Realization re = realize(oc.candidates, sel.ranked, in);
    st.verification_s += since(t);
    apply_verdicts(oc.candidates, sel, re);
    oc.chosen = re.pick;
    oc.reason = re.passed ? choice_reason(sel, re.ranked, oc.candidates, cr)
                          : "no ranked candidate has a float32 realization that passes the loop checks (see the notes); the first "
                            "ranked one, " + re.kind;
    oc.realization = re.kind;
    oc.modal_check = re.modal;
    oc.balanced_check = re.balanced;
    oc.float_err_modal = re.kind == "gain" ? 0.0 : re.modal.err;
    oc.float_err_balanced = re.kind == "gain" ? 0.0 : re.balanced.err;
    if (!(re.passed && re.ranked.tier == kAdmissible) && !in.force) refuse_fallback(in.spec.name, oc, cr);
    return re;
}

EmitFacts facts_of(const Inputs& in, const Outcome& oc) {
    const Candidate& ch = oc.candidates[oc.chosen];
    return {in.version, ch.path, ch.method, oc.realization, oc.emitted_order, oc.full_order,
            in.have_continuous, in.gamma_opt_continuous, oc.gamma_opt_discrete};
}

}  // namespace

double impedance_gain(double kp, double kv, double stiffness, double zeta) {
    if (!(zeta > 0 && stiffness > 0)) fail_in(kFile, "impedance_gain: zeta and stiffness must be > 0");
    const double wn = kv / (2 * zeta);
    return std::max(0.0, (wn * wn - kp) / stiffness);
}

Outcome run_implementation(const Inputs& in) {
    const auto t0 = Clock::now();
    Outcome oc;
    const hc::Spec& spec = in.spec;
    emit::check_name(spec.name);
    StageTimes st;
    const Realization re = choose(in, oc, st);
    const Candidate& ch = oc.candidates[oc.chosen];
    // verification before writing, from the float32 numbers
    auto t = Clock::now();
    const sd::LoopFigures pre = sd::evaluate(in.loop, re.coeffs.h, 2.0);
    st.verification_s += since(t);
    if (!pre.stable && !in.force)
        fail_in(kFile, "refusing to emit " + spec.name + ": the sampled loop with the float32 coefficients is unstable (max |z| = " +
                           g6(pre.max_abs_pole) + "); rerun with --force to emit anyway");
    t = Clock::now();
    const References refs = references_of(oc.candidates, spec.implementation.reduction_tol);
    oc.emitted_order = ch.h.nx() == 0 ? 0 : static_cast<int>(re.coeffs.h.nx());
    oc.full_order = refs.sampled_full ? refs.sampled_full->order : (refs.naive_full ? refs.naive_full->order : 0);
    const Emission em = emit_design(in.out_dir, design_data(in, re.coeffs, pre, facts_of(in, oc)), pre, in.loop);
    // em.back is bit for bit re.coeffs (checked) and evaluate is a function of its inputs: the
    // figures of the re-read numbers are pre's
    oc.emitted = pre;
    oc.golden_rel_err = em.golden.rel_err;
    oc.golden_snr_db = em.golden.snr_db;
    oc.golden_tol_rel = em.golden.tol_rel;
    oc.golden_tol_snr_db = em.golden.tol_snr_db;
    st.emission_s += since(t);
    t = Clock::now();
    const EmittedChecks ec = verify_emitted(em.back.h, oc.emitted, in);
    oc.emitted_stiffness = ec.stiffness;
    oc.emitted_margins = ec.margins;
    oc.have_margins = ec.have_margins;
    st.verification_s += since(t);
    t = Clock::now();
    if (oc.emitted.stable && in.plots) {
        Candidate em_c = ch;
        em_c.fig = oc.emitted;
        em_c.order = oc.emitted_order;
        write_plots(in.out_dir, in, em_c, em.back.h, refs.sampled_full, refs.naive, oc.emitted.gamma, oc.emitted_margins);
    }
    st.plots_s += since(t);
    oc.time_s = since(t0);
    oc.stage_s = {{"sampled_synthesis_s", st.sampled_synthesis_s}, {"reduction_s", st.reduction_s},
                  {"verification_s", st.verification_s}, {"emission_s", st.emission_s}, {"plots_s", st.plots_s}};
    const ReportContext cx{spec, criteria_of(spec.implementation), in.have_continuous, in.gamma_opt_continuous};
    oc.json = report_json(oc, cx);
    oc.markdown = report_markdown(oc, cx);
    return oc;
}

}  // namespace hc::impl
