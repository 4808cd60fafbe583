// emit.cpp: see emit.hpp.
#include "codegen/emit/pipeline/emit.hpp"

#include <algorithm>

#include "codegen/emit/pipeline/text.hpp"

namespace hc::impl {

namespace {
constexpr const char* kFile = "codegen/emit/pipeline/emit.cpp";
}

double stiffness_max_n_per_m(const hc::Spec& spec) {
    double m = 0.0;
    for (double e : spec.stiffness_n_per_m) m = std::max(m, e);
    if (spec.implementation.has_stiffness_range()) m = std::max(m, spec.implementation.stiffness_range_n_per_m.at(1));
    return m;
}

emit::DesignData design_data(const Inputs& in, const emit::Coeffs& co, const sd::LoopFigures& pre, const EmitFacts& f) {
    const sd::LoopSpec& s = in.loop;
    const hc::Spec& sp = in.spec;
    emit::DesignData dd;
    dd.name = sp.name;
    dd.version = f.version;
    dd.spec_path = sp.path;
    dd.spec_sha256 = sp.text_sha256;
    dd.coeffs = co;
    dd.kp = s.kp;
    dd.kv = s.kv;
    dd.tau_max_nm = sp.implementation.tau_max_n_m;
    dd.stiffness_max_n_per_m = stiffness_max_n_per_m(sp);
    dd.delay_steps = s.delay_steps;
    dd.banner = {"design: " + sp.name + ", kind " + sp.compensator_kind + ", path " + f.path + ", method " + f.method + ", order " +
                     std::to_string(f.emitted_order) + " (full " + std::to_string(f.full_order) + "), realization " + f.realization,
                 "ts " + g6(s.ts_s) + " s, delay " + std::to_string(s.delay_steps) + " step(s)",
                 "gamma: continuous opt " + (f.have_continuous ? g6(f.gamma_opt_continuous) : std::string("n/a")) +
                     ", sampled-data opt " + (f.gamma_opt_discrete > 0 ? g6(f.gamma_opt_discrete) : std::string("n/a")) +
                     ", emitted (float32 in the sampled loop) " + g6(pre.gamma),
                 "sampled loop: max |z| " + g6(pre.max_abs_pole) + ", S_ff,22(1) " + g6(pre.sff(pre.step_axis, pre.step_axis)) + ", S_xx,11(1) " + g6(pre.sxx(0, 0))};
    return dd;
}

Emission emit_design(const std::string& out_dir, const emit::DesignData& dd, const sd::LoopFigures& emitted, const sd::LoopSpec& s) {
    Emission e;
    emit::write_compensator(out_dir, dd);
    e.back = emit::read_compensator(out_dir + "/compensator.c", dd.name);
    const emit::Coeffs& co = dd.coeffs;
    if (e.back.h.A != co.h.A || e.back.h.B != co.h.B || e.back.h.C != co.h.C || e.back.h.D != co.h.D || e.back.l != co.l)
        fail_in(kFile, "re-read coefficients of " + out_dir + "/compensator.c differ from those written");
    e.golden = emit::write_golden(out_dir, dd);
    if (emitted.stable) {
        emit::DcSens dc{emitted.sff, emitted.sfx, emitted.sxx, emitted.sxf, s.ts_s, s.delay_steps, s.axis_names, emitted.step_axis};
        emit::write_sampled_dc(out_dir, dd.name, dc);
    }
    return e;
}

}  // namespace hc::impl
