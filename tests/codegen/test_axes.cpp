// test_axes.cpp: the implementation stages for m = 1 and m = 3 task axes, from independent truth.
//
// Fixtures (tests/codegen/axes_specs): one_axis_z.toml, the paper's z axis alone on a one-joint
// slider of the paper's z-axis task-space mass (Lambda_zz = 25/24 kg), and three_axes_xyz.toml,
// three copies of that axis on a Cartesian gantry (J = I, Lambda = diag(mx + my + mz, my + mz,
// mz): decoupled). Properties:
//   - J and Lambda of the gantry are those of its link masses (closed form).
//   - A decoupled problem is block diagonal, so its H-infinity norm is the largest of its
//     blocks' norms: the 3-axis sampled loop with diag(H1, H1, H1) has each axis' sensitivities,
//     step and stiffness-sweep poles equal to the one-axis loops', and its weighted gamma is their
//     largest; the continuous and the sampled-data gamma_opt of the 3-axis problem are the largest
//     of its one-axis slices'.
//   - The one-axis spec gives the paper's z-axis S_ff (continuous and sampled): the paper's axes
//     couple only through the rho-weighted torque.
//   - The pipeline emits a verified design for both; the emitted sampled_dc.toml satisfies eq 8's
//     DC closed form per axis, S_ff = (I + E Kp^-1 H(1))^-1, from the re-read coefficients.
//   - The firmware core (HC_AXES 2) refuses to compile a 1- or 3-axis design, with its message;
//     it compiles a 2-axis one.
//   - six_axes_wrist.toml: x, y, z, rx, ry, rz on a gantry with a spherical wrist: J and Lambda
//     against their closed form, a verified design, compiled by the core at HC_AXES = 6.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "codegen/emit/emit.hpp"
#include "codegen/emit/implementation.hpp"
#include "codegen/emit/wplane_solver.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/spawn.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/contact_plant.hpp"
#include "codegen/sampled/loop_from_spec.hpp"
#include "model_matching.hpp"
#include "spec.hpp"

using namespace hc;
using Eigen::MatrixXd;

namespace {

const char* kOneAxis = "tests/codegen/axes_specs/one_axis_z.toml";
const char* kThreeAxes = "tests/codegen/axes_specs/three_axes_xyz.toml";
const char* kSixAxes = "tests/codegen/axes_specs/six_axes_wrist.toml";
const char* kPaper = "codegen/specs/lee_yae_example.toml";

std::string tmp_dir(const std::string& name) {
    const char* b = std::getenv("BUILD");
    const std::string d = std::string(b ? b : "build") + "/test-tmp/axes/" + name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

std::string text_of(const std::string& path) {
    std::ifstream f(path);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

// Axis i of a decoupled loop as a one-axis loop (the block of every matrix and weight).
sd::LoopSpec slice(const sd::LoopSpec& s, int i) {
    sd::LoopSpec o = s;
    const size_t k = static_cast<size_t>(i);
    auto one = [&](const MatrixXd& m) { return MatrixXd::Constant(1, 1, m(i, i)); };
    o.axis_names = {s.axis_names[k]};
    o.kp = {s.kp[k]};
    o.kv = {s.kv[k]};
    o.stiffness = one(s.stiffness);
    o.jacobian = one(s.jacobian);
    o.lambda = one(s.lambda);
    o.w2x = one(s.w2x);
    o.w2f = one(s.w2f);
    o.w1x = sd::TfMatrix::diagonal({s.w1x(i, i)});
    o.w1f = sd::TfMatrix::diagonal({s.w1f(i, i)});
    return o;
}

// The one-axis spec with the slider mass set to mass_kg (a URDF written beside it).
Spec one_axis_with_mass(double mass_kg, const std::string& dir) {
    const double i = mass_kg * 0.01 / 6.0;  // 0.1 m cube
    std::ostringstream u;
    u.precision(17);
    u << "<?xml version=\"1.0\"?>\n<robot name=\"slider\">\n  <link name=\"base\"/>\n"
      << "  <joint name=\"qz\" type=\"prismatic\"><parent link=\"base\"/><child link=\"slider\"/>"
      << "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/>"
      << "<limit lower=\"-0.5\" upper=\"0.5\" velocity=\"1\" effort=\"150\"/></joint>\n"
      << "  <link name=\"slider\"><inertial><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><mass value=\"" << mass_kg
      << "\"/><inertia ixx=\"" << i << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << i << "\" iyz=\"0\" izz=\"" << i
      << "\"/></inertial></link>\n"
      << "  <joint name=\"tool\" type=\"fixed\"><parent link=\"slider\"/><child link=\"tool\"/>"
      << "<origin xyz=\"0 0 -0.05\" rpy=\"0 0 0\"/></joint>\n  <link name=\"tool\"/>\n</robot>\n";
    std::ofstream(dir + "/slider.urdf") << u.str();
    std::string t = text_of(kOneAxis);
    const std::string from = "robots/slider_z.urdf";
    t.replace(t.find(from), from.size(), "slider.urdf");
    const std::string path = dir + "/one_axis.toml";
    std::ofstream(path) << t;
    return parse_spec(path);
}

double sampled_gamma_opt(const sd::LoopSpec& s) {
    return impl::make_wplane_solver(1e-6, 1e-3)(hc::to_wplane(sd::generalized_plant(s)), s.axes(), s.axes()).gamma_opt;
}

StateSpace sampled_design(const sd::LoopSpec& s) {
    const impl::WplaneSolution w = impl::make_wplane_solver(1e-6, 1e-3)(hc::to_wplane(sd::generalized_plant(s)), s.axes(), s.axes());
    return hc::from_wplane(w.k, s.ts_s);
}

}  // namespace

TEST(Axes, GantryJacobianAndInertiaAreTheLinkMasses) {
    const Spec s = parse_spec(kThreeAxes);
    ASSERT_EQ(s.n, 3);
    EXPECT_LT((s.jacobian - MatrixXd::Identity(3, 3)).norm(), 1e-12);
    const double mz = 25.0 / 24.0, my = 0.001, mx = 0.001;  // gantry_xyz.urdf
    const Eigen::Vector3d expect(mx + my + mz, my + mz, mz);
    EXPECT_LT((s.lambda - MatrixXd(expect.asDiagonal())).norm(), 1e-12) << s.lambda;
    const Spec o = parse_spec(kOneAxis);
    ASSERT_EQ(o.n, 1);
    EXPECT_NEAR(o.lambda(0, 0), mz, 1e-12);
    EXPECT_NEAR(o.jacobian(0, 0), 1.0, 1e-12);
}

// diag(H1, H1, H1) in the 3-axis loop: every figure per axis is that axis' one-axis loop's.
TEST(Axes, BlockDiagonalLoopIsItsAxesLoops) {
    const sd::LoopSpec s3 = sd::loop_of(parse_spec(kThreeAxes));
    ASSERT_EQ(s3.axes(), 3);
    ASSERT_EQ(sd::force_axes(s3), (std::vector<int>{0, 1, 2}));
    const StateSpace h1 = sampled_design(slice(s3, 2));
    const StateSpace h3 = hc::append(hc::append(h1, h1), h1);
    const sd::LoopFigures f3 = sd::evaluate(s3, h3, 1.0);
    ASSERT_TRUE(f3.stable);
    double gmax = 0.0;
    for (int i = 0; i < 3; ++i) {
        const sd::LoopSpec si = slice(s3, i);
        const sd::LoopFigures fi = sd::evaluate(si, h1, 1.0);
        ASSERT_TRUE(fi.stable);
        gmax = std::max(gmax, fi.gamma);
        EXPECT_NEAR(f3.sff(i, i), fi.sff(0, 0), 1e-9 * std::abs(fi.sff(0, 0))) << "axis " << i;
        EXPECT_NEAR(f3.sxx(i, i), fi.sxx(0, 0), 1e-9) << "axis " << i;
        EXPECT_NEAR(f3.sfx(i, i), fi.sfx(0, 0), 1e-9 * std::abs(fi.sfx(0, 0))) << "axis " << i;
        for (int j = 0; j < 3; ++j) {
            if (j == i) continue;
            EXPECT_LT(std::abs(f3.sff(i, j)) + std::abs(f3.sxx(i, j)), 1e-12) << i << "," << j;
        }
        // the stiffness sweep's poles: the largest of the axes'
        for (double k : {1e4, 1e6}) {
            const double p3 = hc::spectral_radius(sd::closed_loop_contact(s3, sd::surface_stiffness(s3, k, false), h3).A);
            double pm = 0.0;
            for (int a = 0; a < 3; ++a) {
                const sd::LoopSpec sa = slice(s3, a);
                pm = std::max(pm, hc::spectral_radius(sd::closed_loop_contact(sa, sd::surface_stiffness(sa, k, false), h1).A));
            }
            EXPECT_NEAR(p3, pm, 1e-9) << "k " << k;
        }
    }
    // The weighted closed loop is the three axes' loops side by side: its largest singular value
    // on a grid of the unit circle (dense LU at each point, hc::transfer_at) is the axes' largest.
    const StateSpace c3 = sd::closed_loop_weighted(s3, h3);
    double worst = 0.0, peak = 0.0;
    for (int k = 0; k < 400; ++k) {
        const double w = 1e-2 * std::pow((1.0 - 1e-9) * M_PI / s3.ts_s / 1e-2, k / 399.0);
        const std::complex<double> z = std::polar(1.0, w * s3.ts_s);
        auto smax = [](const Eigen::MatrixXcd& g) { return Eigen::JacobiSVD<Eigen::MatrixXcd>(g).singularValues()(0); };
        const double a = smax(hc::transfer_at(c3, z));
        double b = 0.0;
        for (int i = 0; i < 3; ++i) b = std::max(b, smax(hc::transfer_at(sd::closed_loop_weighted(slice(s3, i), h1), z)));
        worst = std::max(worst, std::abs(a - b) / b);
        peak = std::max(peak, a);
    }
    EXPECT_LT(worst, 1e-9);
    // evaluate()'s gamma (hc::hinf_norm) is the axes' largest, and the grid's peak reaches it
    // from below (400 points of a flat peak: 1e-5)
    EXPECT_NEAR(f3.gamma, gmax, 1e-7 * gmax);
    EXPECT_LE(peak, gmax * (1.0 + 1e-9));
    EXPECT_NEAR(peak, gmax, 1e-5 * gmax);
    // the force step is on the last force axis (z): its f_s and the z joint's torque are the z loop's
    const sd::LoopFigures fz = sd::evaluate(slice(s3, 2), h1, 1.0);
    ASSERT_EQ(f3.step_axis, 2);
    const int n = static_cast<int>(f3.step_log.cols());
    double d = 0.0;
    for (int k = 0; k < n; ++k) {
        d = std::max(d, std::abs(f3.step_log(sd::LoopFigures::log_fs(2), k) - fz.step_log(sd::LoopFigures::log_fs(0), k)));
        d = std::max(d, std::abs(f3.step_log(sd::LoopFigures::log_tau(3, 2), k) - fz.step_log(sd::LoopFigures::log_tau(1, 0), k)));
        d = std::max(d, std::abs(f3.step_log(sd::LoopFigures::log_tau(3, 0), k)));  // the x joint stays at rest
    }
    EXPECT_LT(d, 1e-9);
    EXPECT_NEAR(f3.step_peak_torque_nm, fz.step_peak_torque_nm, 1e-9);
}

// gamma_opt of a block-diagonal problem is its blocks' largest, continuous and sampled.
TEST(Axes, GammaOptIsTheLargestAxisGammaOpt) {
    const Spec s3 = parse_spec(kThreeAxes);
    const ContinuousDesign c3 = design_continuous(s3);
    const sd::LoopSpec l3 = sd::loop_of(s3);
    const double g3 = sampled_gamma_opt(l3);
    double cmax = 0.0, smax = 0.0;
    const std::string dir = tmp_dir("slices");
    for (int i = 0; i < 3; ++i) {
        const Spec si = one_axis_with_mass(s3.lambda(i, i), dir);
        cmax = std::max(cmax, design_continuous(si).hinf.gamma_opt);
        smax = std::max(smax, sampled_gamma_opt(slice(l3, i)));
    }
    // both bisections stop within gamma_rel_tol = 1e-6 of their optimum
    EXPECT_NEAR(c3.hinf.gamma_opt, cmax, 3e-6 * cmax);
    EXPECT_NEAR(g3, smax, 3e-6 * smax);
}

// The paper's z axis alone: its S_ff matches the paper's S_ff,22 (continuous at s = 0 and the
// sampled design at z = 1). Measured: 6e-6 (continuous) and 3e-7 (sampled) relative apart; the
// paper's x axis couples to z only through the rho-weighted torque (rho = 1e-6).
TEST(Axes, OneAxisIsThePapersZAxis) {
    const Spec p = parse_spec(kPaper), o = parse_spec(kOneAxis);
    const ContinuousDesign cp = design_continuous(p), co = design_continuous(o);
    const double sp = sensitivities_from_q(p, cp.mm, cp.Q, 0.0).Sff(1, 1).real();
    const double so = sensitivities_from_q(o, co.mm, co.Q, 0.0).Sff(0, 0).real();
    EXPECT_NEAR(so, sp, 1e-4 * sp);
    const sd::LoopSpec lp = sd::loop_of(p), lo = sd::loop_of(o);
    const sd::LoopFigures fp = sd::evaluate(lp, sampled_design(lp), 1.0), fo = sd::evaluate(lo, sampled_design(lo), 1.0);
    ASSERT_TRUE(fp.stable && fo.stable);
    EXPECT_NEAR(fo.sff(0, 0), fp.sff(1, 1), 1e-4 * fp.sff(1, 1));
}

// The force-error low-pass filters the force-controlled axes only: the paper's x passes at every
// frequency, z gets the Butterworth |LP(w_c)| = 1/sqrt(2); the gantry's three axes all filter.
TEST(Axes, ForceLowpassOnTheForceAxes) {
    const double fc = 120.0, ts = 1e-3, wc = 2 * M_PI * fc;
    const std::complex<double> zc = std::polar(1.0, wc * ts);
    const sd::LoopSpec p = sd::paper_loop(ts, 1);
    const StateSpace fp = sd::force_lowpass(p, fc, ts);
    ASSERT_EQ(fp.nu(), 2);
    EXPECT_EQ(fp.nx(), 2);
    const Eigen::MatrixXcd gp = hc::transfer_at(fp, zc);
    EXPECT_NEAR(std::abs(gp(0, 0)), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(gp(1, 1)), 1.0 / std::sqrt(2.0), 1e-9);  // Tustin prewarped at fc
    EXPECT_LT(std::abs(gp(0, 1)) + std::abs(gp(1, 0)), 1e-15);
    const sd::LoopSpec s3 = sd::loop_of(parse_spec(kThreeAxes));
    const StateSpace f3 = sd::force_lowpass(s3, fc, ts);
    ASSERT_EQ(f3.nu(), 3);
    EXPECT_EQ(f3.nx(), 6);
    const Eigen::MatrixXcd g3 = hc::transfer_at(f3, zc);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::abs(g3(i, i)), 1.0 / std::sqrt(2.0), 1e-9) << "axis " << i;
    EXPECT_LT((hc::dc_gain(f3) - MatrixXd::Identity(3, 3)).norm(), 1e-12);
}

namespace {

// The pipeline on a spec, as hinfgen runs it (sampled-data solver, continuous design).
impl::Outcome run_pipeline(const std::string& spec, const std::string& dir, bool plots = true) {
    impl::Inputs in(parse_spec(spec));
    in.out_dir = dir;
    in.plots = plots;
    in.version = "test";
    const int m = in.spec.n;
    in.solver = impl::make_wplane_solver(1e-6, 1e-3);
    in.solver_at = [m](const StateSpace& pw, double bo, double* used) { return impl::make_wplane_solver(1e-6, bo, used)(pw, m, m); };
    const impl::WplaneSolution rc = impl::continuous_design(in.loop, in.spec.gamma_rel_tol, in.spec.backoff);
    in.have_continuous = true;
    in.h_continuous = rc.k;
    in.gamma_opt_continuous = rc.gamma_opt;
    return impl::run_implementation(in);
}

// The numbers of "key = [[...], ...]" in a sampled_dc.toml text, row-major, m x m.
MatrixXd toml_matrix(const std::string& text, const std::string& key, int m) {
    const size_t at = text.find("\n" + key + " = ");
    EXPECT_NE(at, std::string::npos) << key;
    std::string line = text.substr(at + key.size() + 4, text.find('\n', at + 1) - at - key.size() - 4);
    for (char& c : line)
        if (c == '[' || c == ']' || c == ',') c = ' ';
    std::istringstream in(line);
    MatrixXd r(m, m);
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) in >> r(i, j);
    EXPECT_TRUE(in) << key << ": " << line;
    return r;
}

int compile_against_core(const std::string& dir, const std::string& err) {
    const char* cc = std::getenv("HC_TEST_CC");
    return run_process({cc ? cc : "cc", "-std=c99", "-Wall", "-Werror", "-fsyntax-only", "-I", "firmware/core", dir + "/compensator.c"}, "",
                       "", err);
}

}  // namespace

class AxesPipeline : public ::testing::TestWithParam<const char*> {};

TEST_P(AxesPipeline, EmitsAVerifiedDesignTheCoreRefuses) {
    const std::string spec = GetParam();
    const Spec sp = parse_spec(spec);
    const int m = sp.n;
    const std::string dir = tmp_dir(sp.name);
    const impl::Outcome oc = run_pipeline(spec, dir);
    ASSERT_GE(oc.chosen, 0);
    EXPECT_TRUE(oc.emitted.stable);
    EXPECT_LT(oc.emitted.max_abs_pole, 1.0);
    ASSERT_TRUE(oc.have_margins);
    EXPECT_EQ(static_cast<int>(oc.emitted_margins.size()), m);
    // the header carries the design's own axis count; the re-read numbers are m x m
    const std::string h = text_of(dir + "/compensator.h");
    std::string upper = sp.name;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    EXPECT_NE(h.find("#define " + upper + "_AXES " + std::to_string(m) + " "), std::string::npos) << h;
    const emit::Coeffs back = emit::read_compensator(dir + "/compensator.c", sp.name);
    ASSERT_EQ(back.h.nu(), m);
    ASSERT_EQ(back.h.ny(), m);
    // eq 8 at DC, closed form: a = 0 and xd_e = 0 in steady state, so x_e = Kp^-1 y, y = H(1) e,
    // e = E (r - x_e) - fdo: S_ff = (I + E Kp^-1 H(1))^-1, S_fx = -S_ff E
    const sd::LoopSpec& l = sd::loop_of(sp);
    const MatrixXd H1 = hc::dc_gain(back.h);
    const Eigen::VectorXd kp = Eigen::Map<const Eigen::VectorXd>(l.kp.data(), m);
    const MatrixXd sff = (MatrixXd::Identity(m, m) + l.stiffness * kp.cwiseInverse().asDiagonal() * H1).inverse();
    const std::string dc = text_of(dir + "/sampled_dc.toml");
    const MatrixXd sff_file = toml_matrix(dc, "sff", m), sfx_file = toml_matrix(dc, "sfx", m);
    EXPECT_LT((sff_file - sff).cwiseAbs().maxCoeff(), 1e-6) << sff_file << "\n" << sff;
    EXPECT_LT((sfx_file + sff * l.stiffness).cwiseAbs().maxCoeff(), 1e-6 * l.stiffness.maxCoeff());
    for (int i = 0; i < m; ++i) EXPECT_NEAR(sff(i, i), 0.1099, 0.001) << "axis " << i;  // the paper's S_ff,22(1), sampled
    // the firmware core (HC_AXES 2) refuses it at compile time, naming the counts
    const std::string err = dir + "/cc.err";
    EXPECT_NE(compile_against_core(dir, err), 0);
    const std::string msg = text_of(err);
    EXPECT_NE(msg.find("#error \"design " + sp.name + " has " + std::to_string(m) + " task axes (" + upper +
                       "_AXES) but the firmware core is built for HC_AXES"),
              std::string::npos)
        << msg;
}

INSTANTIATE_TEST_SUITE_P(OneAndThree, AxesPipeline, ::testing::Values(kOneAxis, kThreeAxes));

// The same check passes a design of the core's own axis count (2): the refusal above is the
// axis count, not the build.
TEST(AxesAbi, TheCoreCompilesATwoAxisDesign) {
    const std::string dir = tmp_dir("two_axes");
    emit::DesignData d;
    d.name = "two_axes";
    d.version = "test";
    d.spec_path = "none";
    d.spec_sha256 = "0";
    StateSpace h;
    h.ts = 0.001;
    h.A = MatrixXd::Identity(1, 1) * 0.5;
    h.B = MatrixXd::Ones(1, 2);
    h.C = MatrixXd::Ones(2, 1);
    h.D = MatrixXd::Zero(2, 2);
    d.coeffs = emit::round_to_float(h, MatrixXd::Zero(1, 2));
    d.kp = {400.0, 400.0};
    d.kv = {40.0, 40.0};
    d.tau_max_nm = {150.0, 150.0};
    d.stiffness_max_n_per_m = 1e5;
    emit::write_compensator(dir, d);
    EXPECT_EQ(compile_against_core(dir, dir + "/cc.err"), 0) << text_of(dir + "/cc.err");
}

// Six task axes, three of them rotational (rx, ry, rz: the angular rows of KDL's Jacobian), on
// the gantry with a spherical wrist (axes_specs/robots/gantry_wrist6.urdf). Closed form at q:
// the wrist joint axes in the root frame are z4 = e_z, z5 = Rz(q4) e_y, z6 = Rz(q4) Ry(q5) e_x;
// the tool point is the wrist centre, so J = diag(I3, [z4 z5 z6]); every wrist body has its
// centre of mass there and an isotropic inertia i_k, so M = diag(m_x.., m_y.., m_z.., M_w) with
// M_w(a, b) = (sum over k >= max(a, b) of i_k) z_a . z_b, and Lambda = (J M^-1 J^T)^-1.
TEST(SixAxes, JacobianAndLambdaOfTheWristAgainstTheirClosedForm) {
    const Spec sp = parse_spec(kSixAxes);
    ASSERT_EQ(sp.n, 6);
    const double q4 = 0.3, q5 = 0.4;
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(q4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d Ry = Eigen::AngleAxisd(q5, Eigen::Vector3d::UnitY()).toRotationMatrix();
    Eigen::Matrix3d Z;
    Z.col(0) = Eigen::Vector3d::UnitZ();
    Z.col(1) = Rz * Eigen::Vector3d::UnitY();
    Z.col(2) = Rz * Ry * Eigen::Vector3d::UnitX();
    MatrixXd J = MatrixXd::Zero(6, 6);
    J.topLeftCorner(3, 3).setIdentity();
    J.bottomRightCorner(3, 3) = Z;
    // masses (kg) of carriage_x, carriage_y, slider, wrist_1, wrist_2, flange; wrist spheres r = 0.05 m
    const double m[6] = {2.0, 1.5, 1.0, 0.5, 0.4, 0.3};
    double i[3];
    for (int k = 0; k < 3; ++k) i[k] = 0.4 * m[3 + k] * 0.05 * 0.05;
    MatrixXd M = MatrixXd::Zero(6, 6);
    for (int a = 0; a < 3; ++a)
        for (int k = a; k < 6; ++k) M(a, a) += m[k];
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            double s = 0.0;
            for (int k = std::max(a, b); k < 3; ++k) s += i[k];
            M(3 + a, 3 + b) = s * Z.col(a).dot(Z.col(b));
        }
    const MatrixXd L = (J * M.inverse() * J.transpose()).inverse();
    EXPECT_LT((sp.jacobian - J).cwiseAbs().maxCoeff(), 1e-12) << sp.jacobian;
    EXPECT_LT((sp.lambda - L).cwiseAbs().maxCoeff(), 1e-9 * L.cwiseAbs().maxCoeff()) << sp.lambda << "\n" << L;
    // the wrist's task-space inertia is a rotational one (kg m^2), coupled between rx, ry, rz
    EXPECT_LT(L.bottomRightCorner(3, 3).cwiseAbs().maxCoeff(), 5e-3);
    EXPECT_GT(std::abs(L(3, 4)), 1e-6);
}

// The pipeline emits a verified 6-axis design, with a 6-axis loop and per-axis keys named by
// task_axes; the firmware core refuses it as built (HC_AXES 2) and compiles it at HC_AXES = 6.
TEST(SixAxes, EmitsAVerifiedDesignTheCoreCompilesAtSixAxes) {
    const Spec sp = parse_spec(kSixAxes);
    const std::string dir = tmp_dir(sp.name);
    const impl::Outcome oc = run_pipeline(kSixAxes, dir, false);  // the figures: 1- and 3-axis cases
    ASSERT_GE(oc.chosen, 0) << oc.reason;
    EXPECT_TRUE(oc.emitted.stable);
    ASSERT_TRUE(oc.have_margins);
    EXPECT_EQ(static_cast<int>(oc.emitted_margins.size()), 6);
    EXPECT_LE(oc.emitted_order, 16);
    const emit::Coeffs back = emit::read_compensator(dir + "/compensator.c", sp.name);
    ASSERT_EQ(back.h.nu(), 6);
    // eq 8 at DC from the re-read numbers, as for 1 and 3 axes
    const sd::LoopSpec& l = sd::loop_of(sp);
    const MatrixXd H1 = hc::dc_gain(back.h);
    const Eigen::VectorXd kp = Eigen::Map<const Eigen::VectorXd>(l.kp.data(), 6);
    const MatrixXd sff = (MatrixXd::Identity(6, 6) + l.stiffness * kp.cwiseInverse().asDiagonal() * H1).inverse();
    EXPECT_LT((toml_matrix(text_of(dir + "/sampled_dc.toml"), "sff", 6) - sff).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_NE(compile_against_core(dir, dir + "/cc2.err"), 0);
    const char* cc = std::getenv("HC_TEST_CC");
    EXPECT_EQ(run_process({cc ? cc : "cc", "-std=c99", "-Wall", "-Werror", "-fsyntax-only", "-DHC_AXES=6", "-I", "firmware/core",
                           dir + "/compensator.c"},
                          "", "", dir + "/cc6.err"),
              0)
        << text_of(dir + "/cc6.err");
}

TEST(SixAxes, StiffnessPointsAreNamedByTheTaskAxes) {
    EXPECT_EQ(sd::stiffness_point_text(sd::paper_loop(), 1e6, 0.0), "E_z = 1e+06 N/m, E_x = 0 N/m");
    EXPECT_EQ(sd::stiffness_point_text(sd::loop_of(parse_spec(kThreeAxes)), 2e5, 0.0), "E_x = E_y = E_z = 200000 N/m");
    EXPECT_EQ(sd::stiffness_point_text(sd::loop_of(parse_spec(kOneAxis)), 1e4, 0.0), "E_z = 10000 N/m");
}
