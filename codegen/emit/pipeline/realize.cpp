// realize.cpp: see realize.hpp.
#include "codegen/emit/pipeline/realize.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>

#include "codegen/emit/antiwindup.hpp"
#include "codegen/emit/pipeline/parallel.hpp"
#include "codegen/emit/pipeline/text.hpp"
#include "codegen/emit/pipeline/verify.hpp"
#include "codegen/reduce/reduce.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/loop_margins.hpp"

namespace hc::impl {

using Eigen::MatrixXd;

namespace {

// Float32 error of a realization: golden input, convolution in double vs float32 recursion.
double float_error(const StateSpace& h, emit::Coeffs* out) {
    const MatrixXd l = emit::antiwindup_gain(h);
    const emit::Coeffs c = emit::round_to_float(h, l);
    const MatrixXd u = emit::golden_input(h.ts, static_cast<int>(h.nu()), 500, 1000);
    // the reference is the double-precision realization before rounding: this measures both the
    // coefficient rounding and the float32 arithmetic of the realization
    const MatrixXd y = emit::convolution_response(h, u);
    const MatrixXd y32 = emit::float32_recursion(c, u);
    const double peak = std::max(y.cwiseAbs().maxCoeff(), 1e-300);
    if (out) *out = c;
    return (y32 - y).cwiseAbs().maxCoeff() / peak;
}

// The loop checks of the float32 numbers r.k of a realization of c (realize.hpp).
void loop_checks(RealizationCheck& r, const Candidate& c, const Inputs& in) {
    r.cl_max_abs_pole = hc::spectral_radius(sd::closed_loop_analysis(in.loop, r.k.h).A);
    if (!(r.cl_max_abs_pole < 1.0)) {
        r.note = "sampled loop unstable with the float32 numbers (max |z| " + g6(r.cl_max_abs_pole) + ")";
        return;
    }
    if (in.spec.implementation.has_stiffness_range() && c.stiffness_stable) {
        const sd::StiffnessCheck sk = range_check(r.k.h, in);
        r.stiffness_worst = sk.worst_max_abs_pole;
        r.stiffness_stable = sk.stable;
        if (!sk.stable) {
            r.note = "unstable on the stiffness range with the float32 numbers (max |z| " + g6(sk.worst_max_abs_pole) +
                     " at " + sd::stiffness_point_text(in.loop, sk.worst_stiffness, sk.worst_ex) + ")";
            return;
        }
    }
    r.ok = true;
}

RealizationCheck check(const Candidate& c, const Inputs& in, const std::function<StateSpace()>& make) {
    RealizationCheck r;
    try {
        const StateSpace h = make();
        if (h.nx() != c.h.nx()) {
            r.note = "order " + std::to_string(h.nx()) + " instead of " + std::to_string(c.h.nx());
            return r;
        }
        r.err = float_error(h, &r.k);
    } catch (const std::exception& e) {  // this realization fails: its reason, the other one is still tried
        r.note = std::string("failed: ") + e.what();
        return r;
    }
    if (!std::isfinite(r.err)) {
        r.note = "non-finite float32 error";
        return r;
    }
    if (!(r.err <= kMaxFloat32RelErr)) {
        r.note = "float32 recursion error " + g6(r.err) + " above " + g6(kMaxFloat32RelErr);
        return r;
    }
    loop_checks(r, c, in);
    return r;
}

StateSpace balanced_of(const StateSpace& h, const sd::LoopSpec& s) {
    return hc::spectral_radius(h.A) < 1.0 ? red::balanced_realization(h) : red::closed_loop_reduction(h, sd::loop_plant(s), static_cast<int>(h.nx()));
}

// The modal and the balanced realization of c checked on two threads (parallel.hpp).
void check_both(const Candidate& c, const Inputs& in, Realization& out) {
    parallel_for(2, [&](size_t i) {
        if (i == 0) out.modal = check(c, in, [&] { return scaled_modal(c.h); });
        else out.balanced = check(c, in, [&] { return balanced_of(c.h, in.loop); });
    });
}

}  // namespace

StateSpace scaled_modal(const StateSpace& h) {
    StateSpace m = red::modal_form(h);
    const Eigen::Index n = m.nx();
    for (Eigen::Index i = 0; i < n;) {
        const Eigen::Index bs = i + 1 < n && (m.A(i, i + 1) != 0.0 || m.A(i + 1, i) != 0.0) ? 2 : 1;
        const double nb = m.B.middleRows(i, bs).norm(), nc = m.C.middleCols(i, bs).norm();
        if (nb > 0 && nc > 0 && std::isfinite(nb / nc)) {
            const double t = std::ldexp(1.0, static_cast<int>(std::lround(0.5 * std::log2(nb / nc))));
            m.B.middleRows(i, bs) /= t;
            m.C.middleCols(i, bs) *= t;
        }
        i += bs;
    }
    return m;
}

Realization realize(const std::vector<Candidate>& cs, const std::vector<Ranked>& ranked, const Inputs& in) {
    Realization out;
    for (const Ranked& rk : ranked) {
        const Candidate& c = cs[rk.index];
        out.pick = rk.index;
        out.ranked = rk;
        if (c.h.nx() == 0) {
            out.coeffs = emit::round_to_float(c.h, MatrixXd::Zero(0, c.h.nu()));
            out.kind = "gain";
            out.passed = true;
            return out;
        }
        check_both(c, in, out);
        if (out.modal.ok || out.balanced.ok) {
            const bool use_modal = out.modal.ok && (!out.balanced.ok || out.modal.err <= kModalErrFactor * out.balanced.err);
            out.kind = use_modal ? "modal" : "balanced";
            out.coeffs = use_modal ? out.modal.k : out.balanced.k;
            out.passed = true;
            return out;
        }
        out.rejected.emplace_back(rk.index, "no float32-rounded realization passes the loop checks (modal: " + out.modal.note +
                                                "; balanced: " + out.balanced.note + ")");
    }
    // nothing survives rounding: the first ranked candidate, refused by the driver unless --force
    const Candidate& f = cs[ranked.front().index];
    out.pick = ranked.front().index;
    out.ranked = ranked.front();
    check_both(f, in, out);
    const bool modal = std::isfinite(out.modal.err);
    out.coeffs = modal ? out.modal.k : emit::round_to_float(f.h, MatrixXd::Zero(f.h.nx(), f.h.nu()));
    out.kind = modal ? "modal" : "as designed";
    return out;
}

}  // namespace hc::impl
