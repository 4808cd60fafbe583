// test_select.cpp: the implementation pipeline's choice (codegen/emit/pipeline/select.hpp) on
// hand-made candidates whose figures are chosen to hit one rule each: the ranking by (order,
// gamma), every rejection reason in its order, the fallback tiers, a fixed order, the last
// resort, and the criteria read from a spec. Expected orders and messages are worked out from
// select.hpp's rules, not taken from the code's output.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "codegen/emit/pipeline/select.hpp"
#include "firmware/core/hc_design.h"

using namespace hc;
using impl::Candidate;
using impl::SelectionCriteria;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A stable candidate: torque 10 N m, no Nyquist torque, stable on any range.
Candidate cand(const std::string& path, const std::string& method, int order, double gamma) {
    Candidate c;
    c.path = path;
    c.method = method;
    c.full = method == "full";
    c.order = order;
    c.fig.stable = true;
    c.fig.max_abs_pole = 0.98;
    c.fig.gamma = gamma;
    c.fig.step_peak_torque_nm = 10.0;
    c.fig.nyquist_chatter_torque_nm = 0.0;
    c.stiffness_checked = true;
    c.stiffness_stable = true;
    c.stiffness_worst_max_abs_pole = 0.999;
    return c;
}

Candidate unstable(Candidate c, double max_abs_pole) {
    c.fig.stable = false;
    c.fig.max_abs_pole = max_abs_pole;
    c.fig.gamma = kInf;
    return c;
}

SelectionCriteria criteria() {
    SelectionCriteria cr;
    cr.reduction_tol = 0.02;
    cr.tau_max_nm = 100.0;
    cr.chatter_limit = 0.1;
    cr.fixed_order = -1;
    cr.range_required = false;
    return cr;
}

std::vector<int> ranked_indices(const impl::Selection& s) {
    std::vector<int> v;
    for (const impl::Ranked& r : s.ranked) v.push_back(r.index);
    return v;
}

std::vector<int> tiers(const impl::Selection& s) {
    std::vector<int> v;
    for (const impl::Ranked& r : s.ranked) v.push_back(r.tier);
    return v;
}

}  // namespace

TEST(Select, AdmissibleOnesRankByOrderThenGammaTiesInCandidateOrder) {
    // one path, full order 6 at gamma 1.0; every reduction within 2 % of it
    const std::vector<Candidate> cs = {cand("p", "full", 6, 1.000), cand("p", "bt", 4, 1.015), cand("p", "clbt", 3, 1.019),
                                       cand("p", "bsp", 3, 1.010), cand("p", "clbt", 4, 1.015), cand("p", "bt", 5, 1.001)};
    const impl::Selection s = impl::select(cs, criteria());
    for (const impl::Verdict& v : s.verdicts) EXPECT_TRUE(v.admissible) << v.reason;
    // order 3 (gamma 1.010 before 1.019), order 4 (equal gammas: candidate order 1 then 4), 5, 6
    EXPECT_EQ(ranked_indices(s), (std::vector<int>{3, 2, 1, 4, 5, 0}));
    EXPECT_EQ(tiers(s), std::vector<int>(6, impl::kAdmissible));
    EXPECT_DOUBLE_EQ(s.best_full_gamma, 1.0);
}

TEST(Select, EveryRejectionReasonInItsOrder) {
    SelectionCriteria cr = criteria();
    cr.range_required = true;
    std::vector<Candidate> cs;
    cs.push_back(cand("a", "full", 6, 1.0));                  // 0: the reference, admissible
    Candidate failed = unstable(cand("a", "bt", 2, 1.0), 0.0);
    failed.failure = "failed: balanced truncation: no stable part";
    cs.push_back(failed);                                     // 1: its failure
    cs.push_back(unstable(cand("a", "bt", 1, 1.0), 1.25));    // 2: unstable
    Candidate off = cand("a", "clbt", 3, 1.0);
    off.stiffness_stable = false;
    off.stiffness_worst_max_abs_pole = 1.5;
    off.stiffness_worst_n_per_m = 1e6;
    off.stiffness_worst_ex = 1e5;
    off.stiffness_worst_at = "E_z = 1e+06 N/m, E_x = 100000 N/m";
    cs.push_back(off);                                        // 3: off the stiffness range
    cs.push_back(cand("a", "clbt", 4, 1.03));                 // 4: above its full order by 3 %
    cs.push_back(unstable(cand("b", "full", 5, 1.0), 1.1));   // 5: path b's full order unstable
    cs.push_back(cand("b", "clbt", 4, 1.0));                  // 6: its path's reference is unstable
    cs.push_back(cand("c", "full", 5, 1.5));                  // 7: its own reference, 50 % above a's
    Candidate torque = cand("a", "clbt", 5, 1.0);
    torque.fig.step_peak_torque_nm = 101.0;
    cs.push_back(torque);                                     // 8: torque above tau_max
    Candidate chatter = cand("a", "bsp", 5, 1.0);
    chatter.fig.nyquist_chatter_torque_nm = 1.01;             // above 0.1 x 10 N m
    cs.push_back(chatter);                                    // 9: Nyquist torque
    const impl::Selection s = impl::select(cs, cr);
    const std::vector<std::string> want = {
        "",
        "failed: balanced truncation: no stable part",
        "unstable sampled loop (max |z| 1.25)",
        "unstable on the stiffness range (max |z| 1.5 at E_z = 1e+06 N/m, E_x = 100000 N/m)",
        "gamma above its full order by more than reduction_tol",
        "unstable sampled loop (max |z| 1.1)",
        "its path's full order is unstable: no reference gamma to be within reduction_tol of",
        "gamma above the sampled-data optimum by more than reduction_tol",
        "force-step torque above tau_max",
        "Nyquist torque component above chatter_limit",
    };
    ASSERT_EQ(s.verdicts.size(), want.size());
    for (size_t i = 0; i < want.size(); ++i) {
        EXPECT_EQ(s.verdicts[i].reason, want[i]) << "candidate " << i;
        EXPECT_EQ(s.verdicts[i].admissible, want[i].empty()) << "candidate " << i;
    }
    EXPECT_EQ(s.ranked.front().index, 0);
    EXPECT_EQ(s.ranked.front().tier, impl::kAdmissible);
}

TEST(Select, NoStableFullOrderMeansNoReference) {
    // the only full order is unstable: a stable reduction of another path has nothing to be within tol of
    const std::vector<Candidate> cs = {unstable(cand("a", "full", 6, 1.0), 1.01), cand("b", "clbt", 3, 1.0)};
    const impl::Selection s = impl::select(cs, criteria());
    EXPECT_EQ(s.verdicts[1].reason, "no full-order candidate is stable (on the range): no reference gamma to be within reduction_tol of");
    EXPECT_EQ(s.best_full_gamma, kInf);
    // it is still the first fallback (tier 0: under tau_max, within tol of the best such gamma)
    ASSERT_EQ(s.ranked.size(), 1u);
    EXPECT_EQ(s.ranked[0].index, 1);
    EXPECT_EQ(s.ranked[0].tier, 0);
}

TEST(Select, FallbackTiersAfterTheAdmissibleOnes) {
    SelectionCriteria cr = criteria();
    cr.range_required = true;
    auto chattering = [](Candidate c) {  // fails only the Nyquist criterion
        c.fig.nyquist_chatter_torque_nm = 5.0;
        return c;
    };
    std::vector<Candidate> cs;
    cs.push_back(cand("p", "full", 8, 1.00));                 // 0: admissible
    cs.push_back(chattering(cand("p", "clbt", 3, 1.00)));     // 1: tier 0 (best fallback gamma 1.00)
    cs.push_back(chattering(cand("p", "clbt", 2, 1.015)));    // 2: tier 0, lower order: before 1
    cs.push_back(chattering(cand("p", "bt", 1, 1.019)));      // 3: tier 0 (1.019 <= 1.02), lowest order
    cs.push_back(chattering(cand("p", "bsp", 1, 1.021)));     // 4: tier 1 (above 1.02 x 1.00)
    cs.push_back(chattering(cand("p", "bsp", 2, 1.020001)));  // 5: tier 1, higher order, lower gamma
    Candidate strong = cand("p", "bt", 2, 0.5);               // 6: tier 2 (torque), its gamma does not
    strong.fig.step_peak_torque_nm = 150.0;                   //    set the best fallback gamma
    cs.push_back(strong);
    Candidate off = cand("p", "bt", 3, 0.4);                  // 7: tier 3 (off the range)
    off.stiffness_stable = false;
    cs.push_back(off);
    cs.push_back(unstable(cand("p", "bt", 0, 1.0), 1.2));     // 8: not ranked
    const impl::Selection s = impl::select(cs, cr);
    // tier 0 by order (3, 2, 1), tier 1 by gamma (5 at 1.020001 before 4 at 1.021), then 2, then 3
    EXPECT_EQ(ranked_indices(s), (std::vector<int>{0, 3, 2, 1, 5, 4, 6, 7}));
    EXPECT_EQ(tiers(s), (std::vector<int>{impl::kAdmissible, 0, 0, 0, 1, 1, 2, 3}));
    EXPECT_DOUBLE_EQ(s.best_fallback_gamma, 1.0);
    EXPECT_FALSE(s.verdicts[8].admissible);
}

TEST(Select, TierOneAndTwoSortByGammaOnly) {
    auto chattering = [](Candidate c) {
        c.fig.nyquist_chatter_torque_nm = 5.0;
        return c;
    };
    std::vector<Candidate> cs;
    cs.push_back(chattering(cand("p", "full", 8, 1.0)));      // 0: tier 0, sets the best fallback gamma
    cs.push_back(chattering(cand("p", "bt", 1, 1.3)));        // 1: tier 1
    cs.push_back(chattering(cand("p", "bt", 6, 1.1)));        // 2: tier 1, lower gamma, higher order: first
    Candidate t2a = cand("p", "bsp", 1, 0.9), t2b = cand("p", "bsp", 7, 0.8);
    t2a.fig.step_peak_torque_nm = t2b.fig.step_peak_torque_nm = 200.0;
    cs.push_back(t2a);                                        // 3: tier 2
    cs.push_back(t2b);                                        // 4: tier 2, lower gamma: first
    const impl::Selection s = impl::select(cs, criteria());
    // 1 and 2 are above their full order (1.0) by more than 2 %: rejected, still stable fallbacks
    EXPECT_EQ(ranked_indices(s), (std::vector<int>{0, 2, 1, 4, 3}));
    EXPECT_EQ(tiers(s), (std::vector<int>{0, 1, 1, 2, 2}));
}

TEST(Select, FixedOrderRanksOnlyThatOrder) {
    SelectionCriteria cr = criteria();
    cr.fixed_order = 4;
    std::vector<Candidate> cs = {cand("p", "full", 8, 1.0), cand("p", "bt", 4, 1.5), cand("p", "clbt", 4, 1.2),
                                 cand("p", "clbt", 3, 1.0)};
    Candidate heavy = cand("p", "bsp", 4, 1.1);
    heavy.fig.step_peak_torque_nm = 120.0;
    cs.push_back(heavy);
    const impl::Selection s = impl::select(cs, cr);
    EXPECT_EQ(s.verdicts[0].reason, "order fixed at 4");
    EXPECT_EQ(s.verdicts[3].reason, "order fixed at 4");
    // with the order fixed, reduction_tol is not applied: gamma 1.5 is admissible
    EXPECT_TRUE(s.verdicts[1].admissible) << s.verdicts[1].reason;
    EXPECT_TRUE(s.verdicts[2].admissible) << s.verdicts[2].reason;
    EXPECT_EQ(s.verdicts[4].reason, "force-step torque above tau_max");
    // the admissible ones by gamma (same order), then the one fallback of order 4 (tier 2)
    EXPECT_EQ(ranked_indices(s), (std::vector<int>{2, 1, 4}));
    EXPECT_EQ(tiers(s), (std::vector<int>{impl::kAdmissible, impl::kAdmissible, 2}));
}

// The firmware executor runs at most HC_COMP_MAX_NX = 16 states (firmware/core/hc_design.h): a
// larger order is rejected with that reason, is no fallback and no last resort; the full order
// above it still serves as its path's gamma reference.
TEST(Select, OrdersAboveTheExecutorsLimitAreNeverRanked) {
    EXPECT_EQ(criteria().max_order, HC_COMP_MAX_NX);
    std::vector<Candidate> cs = {cand("p", "full", 24, 1.0), cand("p", "clbt", 17, 1.0), cand("p", "clbt", 16, 1.01),
                                 cand("p", "clbt", 12, 1.5)};
    const impl::Selection s = impl::select(cs, criteria());
    EXPECT_EQ(s.verdicts[0].reason, "order 24 above the firmware executor's 16 (HC_COMP_MAX_NX)");
    EXPECT_EQ(s.verdicts[1].reason, "order 17 above the firmware executor's 16 (HC_COMP_MAX_NX)");
    EXPECT_TRUE(s.verdicts[2].admissible) << s.verdicts[2].reason;  // within 2 % of the order-24 reference
    EXPECT_EQ(s.verdicts[3].reason, "gamma above its full order by more than reduction_tol");
    EXPECT_EQ(ranked_indices(s), (std::vector<int>{2, 3}));  // 3 as a fallback; never 0 or 1
    const impl::Selection only_big = impl::select({unstable(cand("q", "full", 20, 1.0), 1.2)}, criteria());
    EXPECT_TRUE(only_big.ranked.empty());
}

TEST(Select, NothingStableLeavesTheFirstBuiltCandidateAsLastResort) {
    Candidate failed = unstable(cand("p", "full", 6, 1.0), 0.0);
    failed.failure = "failed: design: no verified central controller";
    const std::vector<Candidate> cs = {failed, unstable(cand("q", "full", 6, 1.0), 1.3), unstable(cand("q", "bt", 2, 1.0), 1.4)};
    const impl::Selection s = impl::select(cs, criteria());
    ASSERT_EQ(s.ranked.size(), 1u);
    EXPECT_EQ(s.ranked[0].index, 1);
    EXPECT_EQ(s.ranked[0].tier, impl::kLastResort);
    EXPECT_EQ(impl::choice_reason(s, s.ranked[0], cs, criteria()), "no candidate has a stable sampled loop");
    // nothing built at all: nothing ranked (the driver refuses with every failure)
    EXPECT_TRUE(impl::select({failed}, criteria()).ranked.empty());
}

TEST(Select, ChoiceReasonNamesTheTier) {
    auto chattering = [](Candidate c) {
        c.fig.nyquist_chatter_torque_nm = 5.0;
        return c;
    };
    const std::vector<Candidate> cs = {chattering(cand("p", "full", 8, 1.0))};
    const impl::Selection s = impl::select(cs, criteria());
    ASSERT_EQ(s.ranked.size(), 1u);
    const std::string r = impl::choice_reason(s, s.ranked[0], cs, criteria());
    EXPECT_NE(r.find("relaxing the Nyquist criterion"), std::string::npos) << r;
    EXPECT_NE(r.find("(1)"), std::string::npos) << r;  // the best such gamma
    const std::vector<Candidate> ok = {cand("p", "full", 8, 1.0)};
    const impl::Selection s2 = impl::select(ok, criteria());
    EXPECT_EQ(impl::choice_reason(s2, s2.ranked[0], ok, criteria()).rfind("lowest order (8)", 0), 0u);
}

TEST(Select, CriteriaComeFromTheSpec) {
    hc::Spec::Implementation im;
    im.reduction_tol = 0.05;
    im.tau_max_n_m = {120.0, 150.0};
    im.chatter_limit = 0.2;
    im.order = 5;
    im.stiffness_range_n_per_m = {1e4, 1e6};
    const SelectionCriteria cr = impl::criteria_of(im);
    EXPECT_EQ(cr.reduction_tol, 0.05);
    EXPECT_EQ(cr.tau_max_nm, 150.0);  // the larger joint limit, as the force-step torque is the max over joints
    EXPECT_EQ(cr.chatter_limit, 0.2);
    EXPECT_EQ(cr.fixed_order, 5);
    EXPECT_TRUE(cr.range_required);
    im.stiffness_range_n_per_m.clear();  // not set in the spec
    im.order = -1;
    EXPECT_FALSE(impl::criteria_of(im).range_required);
    EXPECT_EQ(impl::criteria_of(im).fixed_order, -1);
}
