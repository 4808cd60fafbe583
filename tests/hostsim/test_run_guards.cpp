// The guards hilsim and hostsim put around a run (hostsim/sim/figures.hpp): a scenario at another
// control step than the design's is refused with both steps named; the first record with a
// non-finite state, force or torque is found, whichever field it is in.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "figures.hpp"

using hc::sim::StepRecord;

namespace {

std::vector<StepRecord> records(int n) {
    std::vector<StepRecord> r(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) r[static_cast<size_t>(k)].k = k;
    return r;
}

}  // namespace

TEST(RunGuards, DesignStepMustBeTheScenarios) {
    hc::sim::Scenario sc;
    sc.source_path = "s.toml";
    sc.control_step_s = 0.001;
    EXPECT_NO_THROW(hc::sim::check_design_step(sc, 0.001, "d"));
    EXPECT_NO_THROW(hc::sim::check_design_step(sc, 0.001 * (1 + 0.5e-4), "d"));  // inside 1e-4
    sc.control_step_s = 0.002;
    try {
        hc::sim::check_design_step(sc, 0.001, "lee_yae_example");
        FAIL() << "a 2 ms scenario was accepted for a 1 ms design";
    } catch (const std::runtime_error &e) {
        EXPECT_EQ(std::string(e.what()).rfind("s.toml: [sim] control_step_s = 0.002 s, but design 'lee_yae_example' "
                                              "was designed for ts_s = 0.001 s", 0), 0u) << e.what();
    }
}

TEST(RunGuards, FirstNonFiniteStepWhicheverField) {
    EXPECT_EQ(hc::sim::first_non_finite_step(records(5)), -1);
    EXPECT_EQ(hc::sim::first_non_finite_step({}), -1);
    auto r = records(6);
    r[4].tau_applied_nm[1] = NAN;
    r[5].truth.tip_m[0] = INFINITY;
    EXPECT_EQ(hc::sim::first_non_finite_step(r), 4);
    r = records(6);
    r[2].sensed.f_n[1] = -INFINITY;
    EXPECT_EQ(hc::sim::first_non_finite_step(r), 2);
    r = records(6);
    r[3].truth.qd_rad_s[0] = NAN;
    EXPECT_EQ(hc::sim::first_non_finite_step(r), 3);
}
