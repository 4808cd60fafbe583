// emit_stiffness_test.cpp: the stiffness-range stage end to end on the paper's spec
// (codegen/specs/lee_yae_example.toml, stiffness_range_n_per_m = [1e4, 1e6]). Property: the
// compensator as emitted (float32 numbers re-read from compensator.c) keeps the contact-plant
// loop stable on a grid of 25 stiffness values the test draws itself over the range, with the
// x axis free and stiff; and the check can fail: the unfiltered candidate it rejected is
// unstable at 1e6 N/m (the HIL's 489 bounces before this stage).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "codegen/emit/emit.hpp"
#include "codegen/emit/implementation.hpp"
#include "codegen/emit/wplane_solver.hpp"
#include "codegen/sampled/contact_plant.hpp"
#include "codegen/sampled/dsys.hpp"

using namespace hc;

TEST(StiffnessRange, EmittedFloat32CompensatorIsStableOverTheRange) {
    const char* b = std::getenv("BUILD");
    const std::string dir = std::string(b ? b : "build") + "/test-tmp/stiffness_range";
    ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
    const std::string spec = "codegen/specs/lee_yae_example.toml";
    const sd::DesignSpec ds = sd::read_design_spec(spec);
    ASSERT_TRUE(ds.impl.has_stiffness_range());
    impl::Inputs in;
    in.spec_path = spec;
    in.out_dir = dir;
    in.version = "test";
    in.solver = impl::make_wplane_solver(1e-6, 1e-3);
    in.solver_at = [](const StateSpace& pw, double bo, double* used) { return impl::make_wplane_solver(1e-6, bo, used)(pw, 2, 2); };
    const impl::WplaneSolution rc = impl::continuous_design(ds.loop);
    in.have_continuous = true;
    in.h_continuous = rc.k;
    in.gamma_opt_continuous = rc.gamma_opt;
    const impl::Outcome oc = impl::run_implementation(in);
    const emit::Coeffs back = emit::read_compensator(dir + "/compensator.c", ds.impl.name);
    const double lo = ds.impl.stiffness_range[0], hi = ds.impl.stiffness_range[1];
    for (double ex : {0.0, ds.loop.stiffness(0, 0)})
        for (int i = 0; i < 25; ++i) {
            const double k = lo * std::pow(hi / lo, i / 24.0);
            const Eigen::Matrix2d e = Eigen::Vector2d(ex, k).asDiagonal();
            const double m = sd::max_abs_pole(sd::closed_loop_contact(ds.loop, e, back.h).A);
            EXPECT_LT(m, 1.0) << "E_z " << k << " N/m, E_x " << ex << " N/m: max |z| " << m;
        }
    EXPECT_TRUE(oc.emitted_stiffness.stable);
    // the rejected unfiltered design, and the reason recorded for it
    bool seen = false;
    for (const impl::Candidate& c : oc.candidates)
        if (c.path == "sampled_rho100" && c.method == "full") {
            seen = true;
            ASSERT_TRUE(c.stiffness_checked);
            EXPECT_FALSE(c.stiffness_stable);
            EXPECT_FALSE(c.admissible);
            Eigen::Matrix2d e = Eigen::Matrix2d::Zero();
            e(1, 1) = 1e6;
            EXPECT_GT(sd::max_abs_pole(sd::closed_loop_contact(ds.loop, e, c.h).A), 1.0);
        }
    EXPECT_TRUE(seen);
    // the nominal figures of the emitted design stay those the issue needs
    EXPECT_TRUE(oc.emitted.stable);
    EXPECT_LT(oc.emitted.gamma, 0.15);
    EXPECT_LT(oc.emitted.nyquist_chatter_torque_nm, 0.1 * oc.emitted.step_peak_torque_nm);
}
