// test_emit_pipeline.cpp: the implementation stages end to end on the paper's example at 1 ms
// with one step of delay, against properties that must hold (not against earlier output).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <string>
#include <sstream>
#include <vector>
#include <algorithm>

#include "codegen/emit/emit.hpp"
#include "codegen/emit/implementation.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/sampled_loop.hpp"
#include "codegen/emit/wplane_solver.hpp"
#include "spec.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;

static std::string outdir(const std::string& tag) {
    const char* b = std::getenv("BUILD");
    const std::string d = std::string(b ? b : "build") + "/test-tmp/pipeline_" + tag;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

static impl::WplaneSolver solver() { return impl::make_wplane_solver(1e-6, 1e-3); }

static impl::Inputs paper_inputs(const std::string& spec, const std::string& dir) {
    impl::Inputs in(hc::parse_spec(spec));
    in.out_dir = dir;
    in.version = "test";
    in.solver = solver();
    // the continuous path: H(s) for the same loop without hold and delay
    const impl::WplaneSolution rc = impl::continuous_design(in.loop, in.spec.gamma_rel_tol, in.spec.backoff);
    in.have_continuous = true;
    in.h_continuous = rc.k;
    in.gamma_opt_continuous = rc.gamma_opt;
    return in;
}

class Paper : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new std::string(outdir("paper"));
        oc_ = new impl::Outcome(impl::run_implementation(paper_inputs("tests/codegen/emit_specs/paper_1ms.toml", *dir_)));
    }
    static void TearDownTestSuite() {
        delete oc_;
        delete dir_;
    }
    static impl::Outcome* oc_;
    static std::string* dir_;
};
impl::Outcome* Paper::oc_ = nullptr;
std::string* Paper::dir_ = nullptr;

TEST_F(Paper, EmittedLoopIsStableAndNoBetterThanTheOptimum) {
    const impl::Outcome& oc = *oc_;
    EXPECT_TRUE(oc.emitted.stable);
    EXPECT_LT(oc.emitted.max_abs_pole, 1.0);
    ASSERT_GT(oc.gamma_opt_discrete, 0.0);
    // no compensator beats the sampled-data optimum, and every one is >= |W1f,22(inf)| = 0.1
    // (the ZOH double integrator's zero at z = -1 fixes the force row there)
    EXPECT_GE(oc.emitted.gamma, oc.gamma_opt_discrete * (1 - 1e-4));
    EXPECT_GE(oc.gamma_opt_discrete, 0.1 * (1 - 1e-6));
    // the choice keeps the force-step torque under the spec's limit (150 N m) and is the one the
    // report names; every sampled-path reduction below order 5 by plain truncation is unstable
    // (measured with the state-balanced Riccati equations of codegen/synth/hinf.cpp: bt order 5 is
    // stable, 0..4 are not)
    EXPECT_LE(oc.emitted.step_peak_torque_nm, 150.0);
    EXPECT_TRUE(oc.candidates[oc.chosen].fig.stable);
    for (const auto& c : oc.candidates)
        if (c.path == "sampled" && c.method == "bt" && c.order < 5) { EXPECT_FALSE(c.fig.stable) << "bt order " << c.order; }
    std::cout << "gamma_opt_discrete " << oc.gamma_opt_discrete << ", gamma_emitted " << oc.emitted.gamma
              << ", order " << oc.emitted_order << "/" << oc.full_order << ", method "
              << oc.candidates[oc.chosen].path << "/" << oc.candidates[oc.chosen].method << ", " << oc.realization
              << ", time " << oc.time_s << " s\n";
}

TEST_F(Paper, SampledDcMatchesEq9FromTheEmittedDcGain) {
    // at z = 1 the ZOH loop equals the continuous one at s = 0: S_ff = (I + E Kp^-1 H(1))^-1
    const emit::Coeffs k = emit::read_compensator(*dir_ + "/compensator.c", "paper_1ms");
    const Eigen::Matrix2d h1 = hc::dc_gain(k.h);
    const Eigen::Matrix2d E = Eigen::Matrix2d::Identity() * 1e5, Kp = Eigen::Matrix2d::Identity() * 400.0;
    const Eigen::Matrix2d sff = (Eigen::Matrix2d::Identity() + E * Kp.inverse() * h1).inverse();
    EXPECT_LT((sff - oc_->emitted.sff).norm(), 1e-6 * std::max(1.0, sff.norm())) << sff << "\nvs\n" << oc_->emitted.sff;
    const std::string toml = emit::read_file(*dir_ + "/sampled_dc.toml");
    EXPECT_NE(toml.find("sff22_dc_emitted = "), std::string::npos);
    EXPECT_NE(toml.find("delay_steps = 1"), std::string::npos);
}

TEST_F(Paper, ReportHasTheIssueFields) {
    for (const char* key : {"ts_s", "delay_steps", "gamma_opt_discrete", "gamma_emitted", "emitted_max_abs_pole",
                            "emitted_order", "full_order", "reduction_method", "sff22_dc_emitted", "sxx11_dc_emitted",
                            "step_peak_torque_nm", "step_settling_s", "nyquist_chatter", "naive_gamma",
                            "naive_step_peak_torque_nm", "naive_nyquist_chatter", "candidates", "loop_z_gain_margin_db",
                            "loop_z_phase_crossover_rad_s", "loop_z_phase_margin_deg", "loop_z_gain_crossover_rad_s",
                            "loop_x_gain_margin_db", "loop_x_phase_margin_deg"}) {
        bool found = false;
        for (const auto& kv : oc_->json) found = found || kv.first == key;
        EXPECT_TRUE(found) << key;
    }
    for (const char* f : {"/compensator.h", "/compensator.c", "/compensator_golden.h", "/compensator_golden.c",
                          "/sampled_dc.toml", "/impl_bode_compensator.png", "/impl_bode_loop.png", "/impl_sensitivity.png",
                          "/impl_force_step.png"})
        EXPECT_NO_THROW(emit::read_file(*dir_ + f)) << f;
}

// The Nyquist chatter figure recomputed from the data file a user has, impl_force_step.dat
// (t, f_s, tau per joint of the chosen design, 6 digits, the first second of the step), by
// codegen/sampled/README.md's definition written out here: the largest amplitude of the (-1)^k
// component over Hann windows of M = max(16, 0.02 s / Ts) samples, |sum_j w_j (-1)^j x_(k+j)| /
// sum_j w_j with w_j = 0.5 - 0.5 cos(2 pi (j + 0.5) / M). The second difference / 4 of the same
// samples is an order of magnitude larger (the step itself): it is not the figure.
TEST_F(Paper, NyquistTorqueFigureIsRecomputedFromTheStepDataFile) {
    std::istringstream in(emit::read_file(*dir_ + "/impl_force_step.dat"));
    std::vector<std::vector<double>> tau(2);
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream l(line);
        double t, fs, t1, t2;
        ASSERT_TRUE(static_cast<bool>(l >> t >> fs >> t1 >> t2)) << line;
        tau[0].push_back(t1);
        tau[1].push_back(t2);
    }
    const double ts = oc_->candidates.at(static_cast<size_t>(oc_->chosen)).h.ts;
    const int M = std::max(16, static_cast<int>(std::lround(0.02 / ts)));
    std::vector<double> w(static_cast<size_t>(M));
    double wsum = 0.0;
    for (int j = 0; j < M; ++j) wsum += (w[static_cast<size_t>(j)] = 0.5 - 0.5 * std::cos(2 * M_PI * (j + 0.5) / M));
    double hann = 0.0, second_difference = 0.0;
    for (const std::vector<double>& x : tau) {
        ASSERT_GT(x.size(), static_cast<size_t>(M));
        for (size_t k = 0; k + static_cast<size_t>(M) <= x.size(); ++k) {
            double acc = 0.0;
            for (int j = 0; j < M; ++j) acc += (j % 2 ? -1.0 : 1.0) * w[static_cast<size_t>(j)] * x[k + static_cast<size_t>(j)];
            hann = std::max(hann, std::abs(acc) / wsum);
        }
        for (size_t k = 2; k < x.size(); ++k) second_difference = std::max(second_difference, std::abs(x[k] - 2 * x[k - 1] + x[k - 2]) / 4);
    }
    const double reported = oc_->candidates.at(static_cast<size_t>(oc_->chosen)).fig.nyquist_chatter_torque_nm;
    EXPECT_NEAR(hann, reported, 1e-4 + 1e-5 * reported);  // the file's 6 digits
    EXPECT_GT(second_difference, 5.0 * reported);
}

TEST_F(Paper, SameSpecGivesByteIdenticalC) {
    const std::string d2 = outdir("paper_again");
    impl::run_implementation(paper_inputs("tests/codegen/emit_specs/paper_1ms.toml", d2));
    for (const char* f : {"/compensator.h", "/compensator.c", "/compensator_golden.h", "/compensator_golden.c", "/sampled_dc.toml"})
        EXPECT_EQ(emit::read_file(*dir_ + f), emit::read_file(d2 + f)) << f;
}

TEST(Pipeline, ConstantBaselineRunsTheSameVerification) {
    const std::string d = outdir("baseline");
    impl::Inputs in(hc::parse_spec("codegen/specs/impedance_baseline.toml"));
    in.out_dir = d;
    const impl::Outcome oc = impl::run_implementation(in);
    ASSERT_TRUE(oc.emitted.stable);
    // eq 9 at DC with H = h: S_ff = kp / (kp + h k_E)
    const double h = static_cast<double>(4.1633e-3f);
    EXPECT_NEAR(oc.emitted.sff(1, 1), 400.0 / (400.0 + h * 1e5), 1e-9);
    EXPECT_EQ(oc.emitted_order, 0);
    // the gain is what Hogan-style damping 0.7 gives
    EXPECT_NEAR(impl::impedance_gain(400, 40, 1e5, 0.7), 4.1633e-3, 1e-7);
}

TEST(Pipeline, RefusesUnstableUnlessForced) {
    const std::string d = outdir("unstable");
    const std::string spec = d + "/unstable.toml";
    std::string text = emit::read_file("codegen/specs/impedance_baseline.toml");
    auto sub = [&](const std::string& a, const std::string& b) { text.replace(text.find(a), a.size(), b); };
    sub("name = \"impedance_baseline\"", "name = \"too_stiff\"");
    sub("gain_m_per_s2_per_n = [4.1633e-3, 4.1633e-3]", "gain_m_per_s2_per_n = [1.0, 1.0]");
    // the copy lives elsewhere: its robot description by an absolute path
    sub("urdf = \"../robots/", "urdf = \"" + std::filesystem::absolute("codegen/robots").string() + "/");
    emit::write_file(spec, text);
    impl::Inputs in(hc::parse_spec(spec));
    in.out_dir = d;
    try {
        impl::run_implementation(in);
        FAIL() << "expected a refusal";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("refusing to emit"), std::string::npos) << e.what();
    }
    in.force = true;
    const impl::Outcome oc = impl::run_implementation(in);
    EXPECT_FALSE(oc.emitted.stable);
    EXPECT_NO_THROW(emit::read_file(d + "/compensator.c"));
}

// A design whose solver throws is a candidate with the solver's message as its reason (counted in
// report.json), not dropped: the rho x100 design and the low-pass one of the shipped spec, with a
// solver that refuses every design after the first (the spec's own, which defines the optimum).
TEST(Pipeline, FailedDesignsStayCandidatesWithTheirReason) {
    impl::Inputs in = paper_inputs("codegen/specs/lee_yae_example.toml", outdir("failed_designs"));
    const impl::WplaneSolver real = solver();
    // by the plant, not by the order of the calls: the rho x100 designs run on another thread
    const StateSpace own = hc::to_wplane(sd::generalized_plant(in.loop));
    in.solver = [&](const StateSpace& pw, int nmeas, int ncon) {
        if (pw.A == own.A && pw.B == own.B && pw.C == own.C && pw.D == own.D) return real(pw, nmeas, ncon);
        throw std::runtime_error("test: the solver refuses this design");
    };
    in.solver_at = [](const StateSpace&, double, double*) -> impl::WplaneSolution {
        throw std::runtime_error("test: the solver refuses every design at a given backoff");
    };
    in.force = true;  // without the low-pass designs nothing is stable on the spec's stiffness range
    const impl::Outcome oc = impl::run_implementation(in);
    int failed = 0;
    bool rho100 = false, lowpass = false, rung = false;
    for (const impl::Candidate& c : oc.candidates) {
        if (c.failure.empty()) continue;
        ++failed;
        EXPECT_FALSE(c.admissible);
        EXPECT_EQ(c.rank, 0);
        EXPECT_EQ(c.note, c.failure);
        if (c.path == "sampled_rho100") {
            rho100 = true;
            EXPECT_EQ(c.failure, "failed: design (rho x100): test: the solver refuses this design");
        }
        if (c.path == "sampled_rho100_b0.01_lp120hz") {
            lowpass = true;
            EXPECT_EQ(c.failure, "failed: design (rho x100, backoff 0.01, low-pass 120 Hz): test: the solver refuses every design at a given backoff");
        }
        if (c.path.rfind("sampled_b", 0) == 0) {  // the rung above the backoff "sampled" settled on
            rung = true;
            EXPECT_EQ(c.failure.rfind("failed: design (backoff ", 0), 0u) << c.failure;
            EXPECT_NE(c.failure.find("): test: the solver refuses every design at a given backoff"), std::string::npos) << c.failure;
        }
    }
    EXPECT_TRUE(rho100);
    EXPECT_TRUE(lowpass);
    EXPECT_TRUE(rung);
    EXPECT_EQ(failed, 3);  // rho x100, its low-pass design, the sampled design's next backoff rung
    EXPECT_TRUE(oc.candidates[oc.chosen].failure.empty());
    EXPECT_EQ(oc.candidates[oc.chosen].rank, 1);
    bool counted = false;
    for (const auto& kv : oc.json)
        if (kv.first == "candidates_failed") counted = kv.second == "3";
    EXPECT_TRUE(counted);
}
