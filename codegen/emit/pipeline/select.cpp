// select.cpp: see select.hpp.
#include "codegen/emit/pipeline/select.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "codegen/emit/pipeline/text.hpp"

namespace hc::impl {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool on_range(const Candidate& c, const SelectionCriteria& cr) { return !cr.range_required || c.stiffness_stable; }

const Candidate* reference_of(const std::vector<Candidate>& cs, const std::string& path) { return full_of(cs, path); }

double best_full_gamma(const std::vector<Candidate>& cs, const SelectionCriteria& cr) {
    double best = kInf;
    for (const Candidate& c : cs)
        if (c.full && c.failure.empty() && c.fig.stable && on_range(c, cr)) best = std::min(best, c.fig.gamma);
    return best;
}

// The first criterion c fails, or "" if it meets every one (select.hpp, in this order).
std::string rejection(const Candidate& c, const std::vector<Candidate>& cs, const SelectionCriteria& cr, double best_full) {
    const bool free_order = cr.fixed_order < 0;
    const double tol = cr.reduction_tol;
    const Candidate* f = reference_of(cs, c.path);
    if (!c.failure.empty()) return c.failure;
    if (c.order > cr.max_order)
        return "order " + std::to_string(c.order) + " above the firmware executor's " + std::to_string(cr.max_order) + " (HC_COMP_MAX_NX)";
    if (!c.fig.stable) return "unstable sampled loop (max |z| " + g6(c.fig.max_abs_pole) + ")";
    if (!on_range(c, cr))
        return "unstable on the stiffness range (max |z| " + g6(c.stiffness_worst_max_abs_pole) + " at " +
               c.stiffness_worst_at + ")";
    if (!free_order && c.order != cr.fixed_order) return "order fixed at " + std::to_string(cr.fixed_order);
    if (free_order && f && c.fig.gamma > (1 + tol) * f->fig.gamma) return "gamma above its full order by more than reduction_tol";
    if (free_order && !std::isfinite(best_full))
        return "no full-order candidate is stable (on the range): no reference gamma to be within reduction_tol of";
    if (free_order && f && !std::isfinite(f->fig.gamma))
        return "its path's full order is unstable: no reference gamma to be within reduction_tol of";
    if (free_order && c.fig.gamma > (1 + tol) * best_full) return "gamma above the sampled-data optimum by more than reduction_tol";
    if (c.fig.step_peak_torque_nm > cr.tau_max_nm) return "force-step torque above tau_max";
    if (c.fig.nyquist_chatter_torque_nm > cr.chatter_limit * c.fig.step_peak_torque_nm) return "Nyquist torque component above chatter_limit";
    return "";
}

bool by_order_then_gamma(const Candidate& a, const Candidate& b) {
    return a.order != b.order ? a.order < b.order : a.fig.gamma < b.fig.gamma;
}

// The fallbacks: stable, not admissible, of the fixed order if any; tiered (select.hpp).
std::vector<Ranked> fallbacks(const std::vector<Candidate>& cs, const std::vector<Verdict>& v, const SelectionCriteria& cr,
                              double* best_fallback) {
    std::vector<int> rest;
    for (int i = 0; i < static_cast<int>(cs.size()); ++i)
        if (!v[i].admissible && cs[i].failure.empty() && cs[i].fig.stable && cs[i].order <= cr.max_order &&
            (cr.fixed_order < 0 || cs[i].order == cr.fixed_order))
            rest.push_back(i);
    double best = kInf;
    for (int i : rest)
        if (cs[i].fig.step_peak_torque_nm <= cr.tau_max_nm && on_range(cs[i], cr)) best = std::min(best, cs[i].fig.gamma);
    *best_fallback = best;
    auto tier = [&](int i) {
        const Candidate& c = cs[i];
        if (!on_range(c, cr)) return 3;
        if (c.fig.step_peak_torque_nm > cr.tau_max_nm) return 2;
        return c.fig.gamma <= (1 + cr.reduction_tol) * best ? 0 : 1;
    };
    std::vector<Ranked> out;
    for (int i : rest) out.push_back({i, tier(i)});
    std::stable_sort(out.begin(), out.end(), [&](const Ranked& x, const Ranked& y) {
        const Candidate &a = cs[x.index], &b = cs[y.index];
        if (x.tier != y.tier) return x.tier < y.tier;
        if (x.tier == 0 && a.order != b.order) return a.order < b.order;
        return a.fig.gamma < b.fig.gamma;
    });
    return out;
}

}  // namespace

SelectionCriteria criteria_of(const hc::Spec::Implementation& im) {
    SelectionCriteria cr;
    cr.reduction_tol = im.reduction_tol;
    cr.tau_max_nm = im.tau_max_over_joints_n_m();
    cr.chatter_limit = im.chatter_limit;
    cr.fixed_order = im.order;
    cr.range_required = im.has_stiffness_range();
    return cr;
}

Selection select(const std::vector<Candidate>& cs, const SelectionCriteria& cr) {
    Selection sel;
    sel.best_full_gamma = best_full_gamma(cs, cr);
    for (const Candidate& c : cs) {
        Verdict v;
        v.reason = rejection(c, cs, cr, sel.best_full_gamma);
        v.admissible = v.reason.empty();
        sel.verdicts.push_back(v);
    }
    for (int i = 0; i < static_cast<int>(cs.size()); ++i)
        if (sel.verdicts[i].admissible) sel.ranked.push_back({i, kAdmissible});
    std::stable_sort(sel.ranked.begin(), sel.ranked.end(),
                     [&](const Ranked& x, const Ranked& y) { return by_order_then_gamma(cs[x.index], cs[y.index]); });
    const std::vector<Ranked> fb = fallbacks(cs, sel.verdicts, cr, &sel.best_fallback_gamma);
    sel.ranked.insert(sel.ranked.end(), fb.begin(), fb.end());
    if (sel.ranked.empty())
        for (int i = 0; i < static_cast<int>(cs.size()); ++i)
            if (cs[i].failure.empty() && cs[i].order <= cr.max_order) {
                sel.ranked.push_back({i, kLastResort});
                break;
            }
    return sel;
}

std::string choice_reason(const Selection& sel, const Ranked& r, const std::vector<Candidate>& cs, const SelectionCriteria& cr) {
    const Candidate& c = cs[r.index];
    if (r.tier == kAdmissible)
        return "lowest order (" + std::to_string(c.order) +
               ") among candidates that are stable in the sampled loop (also after float32 rounding), within reduction_tol = " +
               g6(cr.reduction_tol) + " of their path's full-order gamma and of the best full-order gamma (" + g6(sel.best_full_gamma) +
               "), with force-step torque under tau_max and Nyquist torque component under chatter_limit = " + g6(cr.chatter_limit) +
               " of the peak; ties broken by gamma";
    if (r.tier == 3)
        return "no candidate keeps the loop stable on the whole stiffness range; emitting the stable candidate with the lowest gamma "
               "whose float32 realization keeps the nominal loop stable";
    if (r.tier == 0 || r.tier == 1)
        return "no candidate met every criterion (see the notes); relaxing the Nyquist criterion: the lowest order among stable "
               "candidates whose force-step torque stays under tau_max and whose gamma is within reduction_tol of the best such gamma (" +
               g6(sel.best_fallback_gamma) + "), and whose float32 realization keeps the loop stable";
    if (r.tier == 2)
        return "no candidate met every criterion and none keeps the force-step torque under tau_max; emitting the stable candidate "
               "with the lowest gamma whose float32 realization keeps the loop stable";
    return "no candidate has a stable sampled loop";
}

}  // namespace hc::impl
