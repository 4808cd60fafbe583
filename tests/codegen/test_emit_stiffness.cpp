// test_emit_stiffness.cpp: the stiffness-range stage end to end on the paper's spec
// (codegen/specs/lee_yae_example.toml, stiffness_range_n_per_m = [1e4, 1e6]). Property: the
// compensator as emitted (float32 numbers re-read from compensator.c) keeps the contact-plant
// loop stable on a grid of 25 stiffness values the test draws itself over the range, with the
// x axis free and stiff; and the check can fail: the unfiltered candidate it rejected is
// unstable at 1e6 N/m (489 bounces in the HIL on that surface). The realization:
// the emitted one is the block-diagonal modal form (the executor's O(nx) update), the loop checks
// give the same figures for both realizations of the same H, and scaled_modal is an exact
// power-of-2 rescaling of modal_form.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <complex>
#include <cstdlib>
#include <string>
#include <vector>

#include "codegen/emit/emit.hpp"
#include "codegen/emit/implementation.hpp"
#include "codegen/emit/wplane_solver.hpp"
#include "codegen/sampled/contact_plant.hpp"
#include "codegen/reduce/reduce.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "spec.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;

class StiffnessRange : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        const char* b = std::getenv("BUILD");
        dir_ = new std::string(std::string(b ? b : "build") + "/test-tmp/stiffness_range");
        std::filesystem::remove_all(*dir_);
        std::filesystem::create_directories(*dir_);
        in_ = new impl::Inputs(hc::parse_spec(spec));
        impl::Inputs& in = *in_;
        in.out_dir = *dir_;
        in.version = "test";
        in.solver = impl::make_wplane_solver(1e-6, 1e-3);
        in.solver_at = [](const StateSpace& pw, double bo, double* used) { return impl::make_wplane_solver(1e-6, bo, used)(pw, 2, 2); };
        const impl::WplaneSolution rc = impl::continuous_design(in.loop, in.spec.gamma_rel_tol, in.spec.backoff);
        in.have_continuous = true;
        in.h_continuous = rc.k;
        in.gamma_opt_continuous = rc.gamma_opt;
        oc_ = new impl::Outcome(impl::run_implementation(in));
    }
    static void TearDownTestSuite() {
        delete oc_;
        delete in_;
        delete dir_;
    }
    static constexpr const char* spec = "codegen/specs/lee_yae_example.toml";
    static std::string* dir_;
    static impl::Inputs* in_;
    static impl::Outcome* oc_;
};
std::string* StiffnessRange::dir_ = nullptr;
impl::Inputs* StiffnessRange::in_ = nullptr;
impl::Outcome* StiffnessRange::oc_ = nullptr;

TEST_F(StiffnessRange, EmittedFloat32CompensatorIsStableOverTheRange) {
    const std::string& dir = *dir_;
    const impl::Inputs& in = *in_;
    const hc::Spec::Implementation& im = in.spec.implementation;
    ASSERT_TRUE(im.has_stiffness_range());
    const impl::Outcome& oc = *oc_;
    const emit::Coeffs back = emit::read_compensator(dir + "/compensator.c", in.spec.name);
    const double lo = im.stiffness_range_n_per_m[0], hi = im.stiffness_range_n_per_m[1];
    for (double ex : {0.0, in.loop.stiffness(0, 0)})
        for (int i = 0; i < 25; ++i) {
            const double k = lo * std::pow(hi / lo, i / 24.0);
            const Eigen::Matrix2d e = Eigen::Vector2d(ex, k).asDiagonal();
            const double m = hc::spectral_radius(sd::closed_loop_contact(in.loop, e, back.h).A);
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
            EXPECT_GT(hc::spectral_radius(sd::closed_loop_contact(in.loop, e, c.h).A), 1.0);
        }
    EXPECT_TRUE(seen);
    // the nominal figures of the emitted design stay those the issue needs
    EXPECT_TRUE(oc.emitted.stable);
    EXPECT_LT(oc.emitted.gamma, 0.15);
    EXPECT_LT(oc.emitted.nyquist_chatter_torque_nm, 0.1 * oc.emitted.step_peak_torque_nm);
}

// 1x1 / 2x2 diagonal blocks of a block-diagonal A, as firmware/core/hc_comp.c finds them
// (a 2x2 block where a(i, i+1) or a(i+1, i) is non-zero); empty if A has entries outside them.
static std::vector<int> blocks_of(const Eigen::MatrixXd& a) {
    std::vector<int> bs;
    const int n = static_cast<int>(a.rows());
    for (int i = 0; i < n;) {
        const int two = i + 1 < n && (a(i, i + 1) != 0.0 || a(i + 1, i) != 0.0) ? 2 : 1;
        for (int r = i; r < i + two; ++r)
            for (int j = 0; j < n; ++j)
                if ((j < i || j >= i + two) && a(r, j) != 0.0) return {};
        bs.push_back(two);
        i += two;
    }
    return bs;
}

TEST_F(StiffnessRange, EmitsTheBlockDiagonalModalFormWhenItPassesTheChecks) {
    const impl::Outcome& oc = *oc_;
    const emit::Coeffs back = emit::read_compensator(*dir_ + "/compensator.c", in_->spec.name);
    // the emitted A is what the executor's O(nx) update needs
    EXPECT_EQ(oc.realization, "modal");
    EXPECT_FALSE(blocks_of(back.h.A).empty()) << "emitted A is not block-diagonal:\n" << back.h.A;
    // the rule: it passes the loop checks and its error is within kModalErrFactor of balanced
    EXPECT_TRUE(oc.modal_check.ok) << oc.modal_check.note;
    EXPECT_LE(oc.modal_check.err, impl::kModalErrFactor * oc.balanced_check.err);
    EXPECT_TRUE(oc.modal_check.k.h.A == back.h.A && oc.modal_check.k.h.B == back.h.B && oc.modal_check.k.h.C == back.h.C);
}

TEST_F(StiffnessRange, LoopChecksAgreeAcrossRealizationsOfOneCompensator) {
    // the modal and balanced float32 realizations and the designed one (double) are the same H
    // up to float32 rounding (relative error < 1e-5): the loop checks must say the same of them
    const impl::Outcome& oc = *oc_;
    const impl::Candidate& c = oc.candidates[oc.chosen];
    ASSERT_TRUE(c.stiffness_checked);
    ASSERT_LT(oc.modal_check.err, 1e-5);
    ASSERT_LT(oc.balanced_check.err, 1e-5);
    EXPECT_NEAR(oc.modal_check.stiffness_worst, c.stiffness_worst_max_abs_pole, 2e-5);
    EXPECT_NEAR(oc.balanced_check.stiffness_worst, c.stiffness_worst_max_abs_pole, 2e-5);
    EXPECT_NEAR(oc.modal_check.cl_max_abs_pole, c.fig.max_abs_pole, 1e-4);
    EXPECT_NEAR(oc.balanced_check.cl_max_abs_pole, c.fig.max_abs_pole, 1e-4);
}

// The candidates' range check stops at the first unstable point (sd::stiffness_screen). Against
// the full check of every grid point, on every candidate of the paper's spec: the same verdict;
// a stable one is the full check bit for bit; an unstable one names a point the full check
// also finds unstable, with the same max |z|; and the stop saves points (the check can fail).
TEST_F(StiffnessRange, ScreenOfEveryCandidateAgreesWithTheFullCheck) {
    int stopped_early = 0, compared = 0;
    for (const impl::Candidate& c : oc_->candidates) {
        if (!c.stiffness_checked) continue;
        const sd::StiffnessCheck full = sd::stiffness_check(in_->range, c.h), scr = sd::stiffness_screen(in_->range, c.h);
        ++compared;
        ASSERT_EQ(full.stable, scr.stable) << c.path << "/" << c.method << "/" << c.order;
        EXPECT_EQ(c.stiffness_stable, full.stable);
        EXPECT_EQ(c.stiffness_points_checked, scr.points_checked);
        if (full.stable) {
            EXPECT_EQ(scr.points_checked, 2 * static_cast<int>(in_->range.ks.size()));
            EXPECT_EQ(scr.worst_max_abs_pole, full.worst_max_abs_pole);
            EXPECT_EQ(scr.worst_stiffness, full.worst_stiffness);
            EXPECT_EQ(scr.worst_ex, full.worst_ex);
            continue;
        }
        EXPECT_GE(scr.worst_max_abs_pole, 1.0);
        EXPECT_LE(scr.worst_max_abs_pole, full.worst_max_abs_pole);
        bool found = false;
        for (size_t i = 0; i < in_->range.ks.size(); ++i)
            for (const sd::StiffnessPoint& p : {full.x_free[i], full.x_spec[i]})
                found = found || (p.stiffness_n_per_m == scr.worst_stiffness && p.max_abs_pole == scr.worst_max_abs_pole);
        EXPECT_TRUE(found) << c.path << "/" << c.method << "/" << c.order << ": no such unstable point in the full check";
        stopped_early += scr.points_checked < full.points_checked;
    }
    EXPECT_GT(compared, 20);
    EXPECT_GT(stopped_early, 10);
}

TEST_F(StiffnessRange, ScaledModalIsAPowerOfTwoRescalingOfTheModalForm) {
    const StateSpace& h = oc_->candidates[oc_->chosen].h;
    const StateSpace m = red::modal_form(h), s = impl::scaled_modal(h);
    ASSERT_EQ(s.nx(), h.nx());
    EXPECT_TRUE(s.A == m.A) << "A changed";
    EXPECT_TRUE(s.D == h.D);
    const std::vector<int> bs = blocks_of(s.A);
    ASSERT_FALSE(bs.empty());
    int i = 0;
    for (int b : bs) {
        // one power of 2 per block, |B_i| / |C_i| in [1/2, 2]
        const double t = s.C(0, i) / m.C(0, i), lt = std::log2(std::fabs(t));
        EXPECT_EQ(lt, std::round(lt)) << "block at " << i << ": scale " << t;
        const double r = s.B.middleRows(i, b).norm() / s.C.middleCols(i, b).norm();
        EXPECT_GE(r, 0.5 * (1 - 1e-12)) << "block at " << i;
        EXPECT_LE(r, 2.0 * (1 + 1e-12)) << "block at " << i;
        i += b;
    }
    // the same transfer function as the designed realization
    for (int k = 0; k <= 50; ++k) {
        const std::complex<double> z = std::polar(1.0, M_PI * k / 50.0);
        const Eigen::MatrixXcd gh = hc::transfer_at(h, z), gs = hc::transfer_at(s, z);
        EXPECT_LT((gs - gh).norm(), 1e-9 * gh.norm()) << "theta " << M_PI * k / 50.0;
    }
    // float32: the recursion of the scaled numbers gives the unscaled modal form's outputs bit
    // for bit (a power of 2 moves exponents only)
    const Eigen::MatrixXd u = emit::golden_input(h.ts, 2, 200, 400);
    const Eigen::MatrixXd l = Eigen::MatrixXd::Zero(h.nx(), 2);
    const Eigen::MatrixXd ys = emit::float32_recursion(emit::round_to_float(s, l), u);
    const Eigen::MatrixXd ym = emit::float32_recursion(emit::round_to_float(m, l), u);
    EXPECT_TRUE(ys == ym) << "max difference " << (ys - ym).cwiseAbs().maxCoeff();
}

// A realization whose float32 arithmetic is far off is never emitted, even when the loop checks
// (run in double on the rounded numbers) pass: the emitted compensator's float32 error and golden
// vectors are within the bound. With the Riccati equations solved on the state-balanced plant
// (codegen/synth/hinf.cpp) this fixture's candidates no longer include the order-11 lp120hz one
// whose modal recursion was 2.3e-2 off, so whether a candidate is refused for it is printed, not
// asserted.
TEST(Float32Bound, RefusesARealizationWhoseFloat32RecursionIsFarOff) {
    const char* b = std::getenv("BUILD");
    const std::string dir = std::string(b ? b : "build") + "/test-tmp/float32_bound";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string spec = "tests/codegen/emit_specs/high_dc_second_order.toml";
    impl::Inputs in(hc::parse_spec(spec));
    in.out_dir = dir;
    in.version = "test";
    in.solver = impl::make_wplane_solver(1e-6, 1e-3);
    in.solver_at = [](const StateSpace& pw, double bo, double* used) { return impl::make_wplane_solver(1e-6, bo, used)(pw, 2, 2); };
    const impl::Outcome oc = impl::run_implementation(in);
    bool refused = false;
    for (const impl::Candidate& c : oc.candidates)
        if (c.note.find("float32 recursion error") != std::string::npos) refused = true;
    std::cout << "a candidate refused for its float32 error: " << (refused ? "yes" : "no") << "\n";
    EXPECT_LE(oc.golden_rel_err, impl::kMaxFloat32RelErr);
    const double e = oc.realization == "modal" ? oc.modal_check.err : oc.balanced_check.err;
    EXPECT_LE(e, impl::kMaxFloat32RelErr) << oc.realization;
    EXPECT_TRUE(oc.emitted.stable);
}
