// test_weights.cpp: full (non-diagonal) weights W1x, W1f (eq 26) from the spec to the emitted
// design, against independent truth:
//   - a diagonal weight written as an n x n array parses to the same matrix and gives the same
//     continuous design and byte-identical emitted files (but the banner lines naming the spec);
//   - rotation invariance: with E = k I, the same G on every axis, J = I and Lambda = lambda I,
//     W1x' = R diag(wx) R^T, W1f' = Q diag(wf) R^T for constant orthogonal R, Q is the diagonal
//     problem in rotated coordinates (d = R d', u = R u', z_x = R z_x', z_f = Q z_f' leave every
//     norm alone; W1f' is not symmetric, so a transposed weight would show), so gamma_opt of the
//     continuous synthesis, of the sampled loop's continuous plant and of the sampled-data
//     problem equal the diagonal ones to the bisection tolerance;
//   - a coupled force weight on the paper's arm gives another gamma_opt and a design the tool
//     verifies, whose sigma_max(W1f S_ff) (S_ff from H by eq 9, the weight evaluated here) stays
//     below gamma_achieved;
//   - the matrix conditions of the schema: a square nonzero block, W(0) invertible, invariant
//     zeros in the open left half plane (invariant_zeros against a closed-form determinant).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "codegen/emit/emit.hpp"
#include "codegen/emit/implementation.hpp"
#include "codegen/emit/wplane_solver.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/sampled/loop_from_spec.hpp"
#include "hinfgen/synthesis_stage.hpp"
#include "model_matching.hpp"
#include "report.hpp"
#include "spec.hpp"

using namespace hc;
using Eigen::MatrixXd;

namespace {

const char* kPaper = "codegen/specs/lee_yae_example.toml";
const char* kThreeAxes = "tests/codegen/axes_specs/three_axes_xyz.toml";

std::string tmp_dir(const std::string& name) {
    const char* b = std::getenv("BUILD");
    const std::string d = std::string(b ? b : "build") + "/test-tmp/weights/" + name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}


// t with the line "key = ..." replaced by "key = value".
std::string set_line(std::string t, const std::string& key, const std::string& value) {
    const size_t p = t.find("\n" + key + " = ");
    EXPECT_NE(p, std::string::npos) << key;
    const size_t e = t.find('\n', p + 1);
    return t.replace(p + 1, e - p - 1, key + " = " + value);
}

// The spec text with its urdf made absolute, so that a copy in another folder finds it.
std::string relocated(const std::string& spec_path) {
    const Spec s = parse_spec(spec_path);
    return set_line(emit::read_file(spec_path), "urdf", "\"" + std::filesystem::absolute(s.arm.urdf).string() + "\"");
}

std::string write_spec(const std::string& dir, const std::string& name, const std::string& text) {
    const std::string p = dir + "/" + name + ".toml";
    std::ofstream(p) << text;
    std::filesystem::create_directories(dir + "/" + name);
    return p;
}

std::string num_text(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

struct Poly {
    std::vector<double> c;  // descending powers
};
Poly mul(const Poly& a, const Poly& b) {
    Poly r{std::vector<double>(a.c.size() + b.c.size() - 1, 0.0)};
    for (size_t i = 0; i < a.c.size(); ++i)
        for (size_t j = 0; j < b.c.size(); ++j) r.c[i + j] += a.c[i] * b.c[j];
    return r;
}
Poly add(const Poly& a, const Poly& b) {
    Poly r{std::vector<double>(std::max(a.c.size(), b.c.size()), 0.0)};
    for (size_t i = 0; i < a.c.size(); ++i) r.c[r.c.size() - a.c.size() + i] += a.c[i];
    for (size_t i = 0; i < b.c.size(); ++i) r.c[r.c.size() - b.c.size() + i] += b.c[i];
    return r;
}
Poly scaled(const Poly& a, double k) {
    Poly r = a;
    for (double& v : r.c) v *= k;
    return r;
}

std::string tf_text(const Poly& n, const Poly& d) {
    auto arr = [](const Poly& p) {
        std::string t = "[";
        for (size_t i = 0; i < p.c.size(); ++i) t += (i ? ", " : "") + num_text(p.c[i]);
        return t + "]";
    };
    bool zero = true;
    for (double v : n.c) zero = zero && v == 0.0;
    return zero ? "{ num = [0.0], den = [1.0] }" : "{ num = " + arr(n) + ", den = " + arr(d) + " }";
}

// The n x n weight Ro diag(w) Ri^T as spec text: entry (i, j) = sum_k Ro_ik Ri_jk n_k / d_k over
// the common denominator prod_k d_k.
std::string rotated_text(const MatrixXd& Ro, const MatrixXd& Ri, const std::vector<std::pair<Poly, Poly>>& w) {
    const int n = static_cast<int>(w.size());
    Poly den{{1.0}};
    for (const auto& e : w) den = mul(den, e.second);
    std::string t = "[";
    for (int i = 0; i < n; ++i) {
        t += (i ? ", [" : " [");
        for (int j = 0; j < n; ++j) {
            Poly num{{0.0}};
            for (int k = 0; k < n; ++k) {
                Poly others{{1.0}};
                for (int l = 0; l < n; ++l)
                    if (l != k) others = mul(others, w[static_cast<size_t>(l)].second);
                const double c = Ro(i, k) * Ri(j, k);
                if (c != 0.0) num = add(num, scaled(mul(w[static_cast<size_t>(k)].first, others), c));
            }
            t += (j ? ", " : " ") + tf_text(num, den);
        }
        t += " ]";
    }
    return t + " ]";
}

std::string diag_text(const std::vector<std::pair<Poly, Poly>>& w) {
    std::string t = "[";
    for (size_t k = 0; k < w.size(); ++k) t += (k ? ", " : " ") + tf_text(w[k].first, w[k].second);
    return t + " ]";
}

impl::Outcome run_pipeline(const Spec& spec, const std::string& dir) {
    impl::Inputs in(spec);
    in.out_dir = dir;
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

// A file's text without the banner lines that name the spec file or its hash.
std::string without_spec_lines(const std::string& path) {
    std::istringstream in(emit::read_file(path));
    std::string l, out;
    while (std::getline(in, l))
        if (l.find("sha256") == std::string::npos && l.find(".toml") == std::string::npos) out += l + "\n";
    return out;
}

// gamma_opt of the sampled-data problem (the w-plane plant of the sampled loop, codegen/emit).
double sampled_gamma_opt(const sd::LoopSpec& l) {
    return impl::make_wplane_solver(1e-6, 1e-3)(hc::to_wplane(sd::generalized_plant(l)), l.axes(), l.axes()).gamma_opt;
}

}  // namespace

TEST(FullWeights, ADiagonalWeightInFullFormEmitsTheSameBytes) {
    const std::string dir = tmp_dir("diag_as_full");
    const std::string base = relocated(kPaper);
    const std::string w = "{ num = [1.0, 1.0], den = [10.0, 1.0] }", f = "{ num = [0.01, 1.0], den = [0.1, 1.0] }",
                      z = "{ num = [0.0], den = [1.0] }";
    const std::string full = set_line(set_line(base, "w1x", "[ [ " + w + ", " + z + " ], [ " + z + ", " + z + " ] ]"), "w1f",
                                      "[ [ " + z + ", " + z + " ], [ " + z + ", " + f + " ] ]");
    const Spec a = parse_spec(write_spec(dir, "diagonal", base)), b = parse_spec(write_spec(dir, "full", full));
    EXPECT_FALSE(a.w1x.full_form);
    EXPECT_TRUE(b.w1x.full_form && b.w1f.full_form);
    for (const auto& p : {std::make_pair(&a.w1x, &b.w1x), std::make_pair(&a.w1f, &b.w1f)}) {
        ASSERT_EQ(p.first->n, 2);
        for (size_t k = 0; k < 4; ++k) {
            EXPECT_EQ(p.first->entries[k].num, p.second->entries[k].num) << k;
            EXPECT_EQ(p.first->entries[k].den, p.second->entries[k].den) << k;
        }
    }
    const ContinuousDesign ca = design_continuous(a), cb = design_continuous(b);
    EXPECT_EQ(ca.hinf.gamma_opt, cb.hinf.gamma_opt);
    EXPECT_EQ(ca.H.A, cb.H.A);
    EXPECT_EQ(ca.H.D, cb.H.D);
    ASSERT_GE(run_pipeline(a, dir + "/diagonal").chosen, 0);
    ASSERT_GE(run_pipeline(b, dir + "/full").chosen, 0);
    for (const char* file : {"compensator.c", "compensator.h", "compensator_golden.c", "compensator_golden.h", "sampled_dc.toml"}) {
        const std::string ta = without_spec_lines(dir + "/diagonal/" + file), tb = without_spec_lines(dir + "/full/" + file);
        EXPECT_GT(ta.size(), 100u) << file;
        EXPECT_EQ(ta, tb) << file;
    }
}

TEST(FullWeights, RotatedWeightsGiveTheDiagonalGamma) {
    const std::string dir = tmp_dir("rotated");
    // three different first-order weights per block, as on three distinct axes
    const std::vector<std::pair<Poly, Poly>> wx = {{Poly{{3e3, 3e3}}, Poly{{10.0, 1.0}}},
                                                   {Poly{{1e3, 4e3}}, Poly{{4.0, 1.0}}},
                                                   {Poly{{4e3, 1e3}}, Poly{{20.0, 1.0}}}};
    // force weights of small |W(inf)| and large position weights: see the checks below
    const std::vector<std::pair<Poly, Poly>> wf = {{Poly{{1e-4, 1.0}}, Poly{{0.1, 1.0}}},
                                                   {Poly{{1e-4, 0.8}}, Poly{{0.05, 1.0}}},
                                                   {Poly{{1e-4, 1.2}}, Poly{{0.2, 1.0}}}};
    const MatrixXd R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 2.0).normalized()).toRotationMatrix();
    const MatrixXd Q = Eigen::AngleAxisd(-1.1, Eigen::Vector3d(3.0, -1.0, 0.5).normalized()).toRotationMatrix();
    for (const MatrixXd* o : {&R, &Q}) ASSERT_LT((*o * o->transpose() - MatrixXd::Identity(3, 3)).norm(), 1e-15);
    const std::string base = set_line(relocated(kThreeAxes), "rho", "1.0e-4");
    const std::string td = set_line(set_line(base, "w1x", diag_text(wx)), "w1f", diag_text(wf));
    const std::string tr = set_line(set_line(base, "w1x", rotated_text(R, R, wx)), "w1f", rotated_text(Q, R, wf));
    Spec d = parse_spec(write_spec(dir, "diagonal", td)), r = parse_spec(write_spec(dir, "rotated", tr));
    ASSERT_TRUE(r.w1f.full_form);
    ASSERT_FALSE(r.w1f.is_diagonal());
    // the gantry's J = I; an isotropic Lambda makes the torque term rotation invariant too
    for (Spec* s : {&d, &r}) s->lambda = MatrixXd::Identity(3, 3) * 1.5;
    const double tol = 3.0 * d.gamma_rel_tol;
    const ContinuousDesign cd = design_continuous(d), cr = design_continuous(r);
    EXPECT_NEAR(cr.hinf.gamma_opt / cd.hinf.gamma_opt, 1.0, tol) << cd.hinf.gamma_opt << " " << cr.hinf.gamma_opt;
    // the problem is not the bound |W1f(inf)| (invariant under a rotation of either side) and the
    // position weight is active (gamma 0.040 for 0.0098 without it: measured), so a weight used
    // transposed gives another gamma (1 + 5.6e-4: measured with the entries read as (j, i))
    EXPECT_GT(cd.hinf.gamma_opt, 5.0 * cd.hinf.gamma_lower_bound);
    // the full weight's minimal realization has the diagonal one's order: 3 + 3 states of W1
    EXPECT_EQ(cr.mm.P.nx(), cd.mm.P.nx());
    // the same through the sampled loop (codegen/sampled): its continuous plant and the sampled-data problem
    const sd::LoopSpec ld = sd::loop_of(d), lr = sd::loop_of(r);
    const double gcd = impl::continuous_design(ld, 1e-6, 1e-3).gamma_opt, gcr = impl::continuous_design(lr, 1e-6, 1e-3).gamma_opt;
    EXPECT_NEAR(gcr / gcd, 1.0, 3e-6) << gcd << " " << gcr;
    EXPECT_NEAR(gcd / cd.hinf.gamma_opt, 1.0, 1e-4);  // two derivations of the same continuous problem
    const double gsd = sampled_gamma_opt(ld), gsr = sampled_gamma_opt(lr);
    EXPECT_NEAR(gsr / gsd, 1.0, 1e-5) << gsd << " " << gsr;
    EXPECT_EQ(sd::force_axes(lr), (std::vector<int>{0, 1, 2}));
}

TEST(FullWeights, ACoupledForceWeightGivesAnotherVerifiedDesign) {
    const std::string dir = tmp_dir("coupled");
    const std::string z = "{ num = [0.0], den = [1.0] }";
    // W1f = w [0.2 0; 0.3 1] with the paper's w = (0.01 s + 1)/(0.1 s + 1): the x force error
    // weighed too, and coupled into z (without the paper's stiffness range: this design holds
    // 1e4 .. 1e5 N/m but not the 1e6 N/m of the range, which the pipeline then rightly refuses)
    const std::string t = set_line(set_line(relocated(kPaper), "stiffness_range_n_per_m", "[1.0e4, 1.0e5]"), "w1f",
                                   "[ [ { num = [0.002, 0.2], den = [0.1, 1.0] }, " + z +
                                       " ], [ { num = [0.003, 0.3], den = [0.1, 1.0] }, { num = [0.01, 1.0], den = [0.1, 1.0] } ] ]");
    const Spec p = parse_spec(kPaper), c = parse_spec(write_spec(dir, "coupled", t));
    ASSERT_FALSE(c.w1f.is_diagonal());
    const ContinuousDesign dp = design_continuous(p), dc = design_continuous(c);
    EXPECT_GT(std::abs(dc.hinf.gamma_opt / dp.hinf.gamma_opt - 1.0), 1e-3) << dp.hinf.gamma_opt << " " << dc.hinf.gamma_opt;
    Report rep;
    EXPECT_NO_THROW(check_and_report_synthesis(c, dc, dir, rep, false));
    // independent: sigma_max(W1f S_ff) with S_ff from H (eq 9) and W1f evaluated here
    double peak = 0.0;
    const SensitivityResponse from_h(c, dc.mm, dc.H, true);
    for (double lw = -3.0; lw <= 6.0; lw += 0.01) {
        const double w = std::pow(10.0, lw);
        const std::complex<double> s(0.0, w), wz = (0.01 * s + 1.0) / (0.1 * s + 1.0);
        Eigen::MatrixXcd W(2, 2);
        W << 0.2 * wz, 0.0, 0.3 * wz, wz;
        peak = std::max(peak, sigma_max(W * from_h.at(w).Sff));
    }
    EXPECT_LE(peak, dc.hinf.gamma_achieved * (1.0 + 1e-4));
    EXPECT_GT(peak, 0.5 * dc.hinf.gamma_achieved);  // the force block is the active one
    const impl::Outcome oc = run_pipeline(c, dir + "/coupled");
    ASSERT_GE(oc.chosen, 0) << oc.reason;
    EXPECT_TRUE(oc.emitted.stable);
    EXPECT_EQ(sd::force_axes(sd::loop_of(c)), (std::vector<int>{0, 1}));
}

TEST(FullWeights, InvariantZerosOfATwoByTwoWeight) {
    // W = [a b; b a], a = 1/(s+1), b = 2/(s+3): det W = -(3s + 5)(s - 1) / ((s+1)^2 (s+3)^2)
    const StateSpace g = tf_matrix_ss(2, 2, {{1.0}, {2.0}, {2.0}, {1.0}}, {{1.0, 1.0}, {1.0, 3.0}, {1.0, 3.0}, {1.0, 1.0}});
    EXPECT_EQ(g.nx(), 4);  // minimal: McMillan degree of W
    const CVec z = invariant_zeros(g);
    ASSERT_EQ(z.size(), 2);
    std::vector<double> re = {z(0).real(), z(1).real()};
    std::sort(re.begin(), re.end());
    EXPECT_NEAR(re[0], -5.0 / 3.0, 1e-9);
    EXPECT_NEAR(re[1], 1.0, 1e-9);
    EXPECT_LT(std::abs(z(0).imag()) + std::abs(z(1).imag()), 1e-9);
}
