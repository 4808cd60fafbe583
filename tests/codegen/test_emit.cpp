// test_emit.cpp: generated C, its re-reading, golden vectors, anti-windup, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <sys/stat.h>

#include "codegen/emit/antiwindup.hpp"
#include "codegen/emit/emit.hpp"
#include "codegen/lib/linalg.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/lib/ss_ops.hpp"
#include "codegen/lib/spawn.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;
using hc::emit::MatrixXd;

static std::string tmpdir(const std::string& tag) {
    const char* b = std::getenv("BUILD");
    std::string d = std::string(b ? b : "build") + "/test-tmp/emit_" + tag;
    std::filesystem::create_directories(d);
    return d;
}

// A 3rd-order discrete compensator with an integrator-like pole (near 1) and a fast pole.
static StateSpace test_h() {
    StateSpace h;
    h.ts = 0.001;
    h.A = (MatrixXd(3, 3) << 0.9995, 0.01, 0, 0, 0.8, 0.05, 0, -0.05, -0.6).finished();
    h.B = (MatrixXd(3, 2) << 1e-3, 0, 0, 2e-3, 1e-4, 1e-3).finished();
    h.C = (MatrixXd(2, 3) << 0.3, 0.1, 0, 0.05, 1.2, -0.7).finished();
    h.D = (MatrixXd(2, 2) << 1e-4, 0, 0, 3e-4).finished();
    return h;
}

static emit::DesignData test_design() {
    emit::DesignData d;
    d.name = "unit_test_design";
    d.version = "test";
    d.spec_path = "tests/none.toml";
    d.spec_sha256 = emit::sha256_hex("spec text");
    const StateSpace h = test_h();
    d.coeffs = emit::round_to_float(h, emit::antiwindup_gain(h));
    d.kp = {400, 400};
    d.kv = {40, 40};
    d.tau_max_nm = {150, 150};
    d.banner = {"gamma: example 0.1"};
    return d;
}

TEST(Emit, Sha256KnownVectors) {
    EXPECT_EQ(emit::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(emit::sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(emit::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Emit, FloatLiteralsRoundTripExactly) {
    std::mt19937 rng(7);
    for (int i = 0; i < 20000; ++i) {
        uint32_t bits = rng();
        float v;
        std::memcpy(&v, &bits, sizeof v);
        if (!std::isfinite(v)) continue;
        const std::string s = emit::c_float(v);
        ASSERT_EQ(s.back(), 'f');
        const float back = std::strtof(s.c_str(), nullptr);
        uint32_t b2;
        std::memcpy(&b2, &back, sizeof b2);
        ASSERT_EQ(bits, b2) << s;
    }
    EXPECT_EQ(emit::c_float(1.0f), "1.0f");
    EXPECT_EQ(emit::c_float(-2.0f), "-2.0f");
}

TEST(Emit, WrittenCoefficientsReadBackBitExact) {
    const std::string dir = tmpdir("roundtrip");
    const emit::DesignData d = test_design();
    emit::write_compensator(dir, d);
    const emit::Coeffs k = emit::read_compensator(dir + "/compensator.c", d.name);
    EXPECT_EQ(k.h.A, d.coeffs.h.A);
    EXPECT_EQ(k.h.B, d.coeffs.h.B);
    EXPECT_EQ(k.h.C, d.coeffs.h.C);
    EXPECT_EQ(k.h.D, d.coeffs.h.D);
    EXPECT_EQ(k.l, d.coeffs.l);
    EXPECT_EQ(k.h.ts, static_cast<double>(0.001f));
}

TEST(Emit, SameInputGivesByteIdenticalFiles) {
    const std::string a = tmpdir("det_a"), b = tmpdir("det_b");
    emit::write_compensator(a, test_design());
    emit::write_golden(a, test_design());
    emit::write_compensator(b, test_design());
    emit::write_golden(b, test_design());
    for (const char* f : {"/compensator.h", "/compensator.c", "/compensator_golden.h", "/compensator_golden.c"})
        EXPECT_EQ(emit::read_file(a + f), emit::read_file(b + f)) << f;
    const std::string h = emit::read_file(a + "/compensator.h");
    EXPECT_NE(h.find("#define UNIT_TEST_DESIGN_NX 3"), std::string::npos);
    EXPECT_NE(h.find(emit::sha256_hex("spec text")), std::string::npos);
}

TEST(Emit, GeneratedCCompilesAgainstTheAbiAndChecksIt) {
    const std::string dir = tmpdir("compile");
    emit::write_compensator(dir, test_design());
    emit::write_golden(dir, test_design());
    const std::vector<std::string> cc = {"gcc", "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror",
                                         "-Wdouble-promotion", "-Ifirmware/core", "-c"};
    auto compile = [&](std::vector<std::string> args, const std::string& err) {
        args.insert(args.begin(), cc.begin(), cc.end());
        return hc::run_process(args, "", "", err);
    };
    EXPECT_EQ(compile({dir + "/compensator.c", "-o", dir + "/c.o"}, ""), 0);
    EXPECT_EQ(compile({dir + "/compensator_golden.c", "-o", dir + "/g.o"}, ""), 0);
    // an executor built for another ABI must refuse the data
    emit::write_file(dir + "/abi2.c",
                     "#include \"hc_design.h\"\n#undef HC_DESIGN_ABI\n#define HC_DESIGN_ABI 3\n#include \"compensator.h\"\n");
    EXPECT_NE(compile({"-I" + dir, dir + "/abi2.c", "-o", dir + "/abi2.o"}, dir + "/abi2.err"), 0);
    EXPECT_NE(emit::read_file(dir + "/abi2.err").find("regenerate"), std::string::npos);
}

TEST(Emit, ConvolutionAndRecursionAgreeAndFloat32IsClose) {
    const emit::Coeffs c = test_design().coeffs;
    const MatrixXd u = emit::golden_input(0.001, 2, 200, 400);
    const MatrixXd yc = emit::convolution_response(c.h, u);
    const MatrixXd yr = hc::simulate(c.h, u);  // double recursion, an independent route
    EXPECT_LT((yc - yr).cwiseAbs().maxCoeff(), 1e-12 * yc.cwiseAbs().maxCoeff());
    const emit::GoldenStats g = emit::golden_stats(c, u, yc);
    EXPECT_LT(g.rel_err, 1e-4);
    EXPECT_GT(g.snr_db, 80.0);
    EXPECT_DOUBLE_EQ(g.tol_rel, std::max(10 * g.rel_err, 1e-6));  // the stated rule (emit.cpp)
}

TEST(Emit, RefusesBadNamesAndOrders) {
    emit::DesignData d = test_design();
    d.name = "Bad-Name";
    try {
        emit::write_compensator(tmpdir("bad"), d);
        FAIL() << "expected a throw";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("C identifier"), std::string::npos) << e.what();
    }
}

TEST(Emit, ConstantGainBecomesOneInertState) {
    const StateSpace g = hc::gain(MatrixXd::Identity(2, 2) * 4e-3, 0.001);
    const emit::Coeffs c = emit::round_to_float(g, MatrixXd::Zero(0, 2));
    ASSERT_EQ(c.h.nx(), 1);
    EXPECT_EQ(c.h.A(0, 0), 0.0);
    EXPECT_EQ(c.h.B.norm(), 0.0);
    EXPECT_EQ(c.h.C.norm(), 0.0);
    EXPECT_EQ(c.h.D(0, 0), static_cast<double>(4e-3f));
}

TEST(AntiWindup, GainStabilizesObserverForm) {
    const StateSpace h = test_h();
    const MatrixXd l = emit::antiwindup_gain(h);
    EXPECT_LT(hc::spectral_radius(h.A - l * h.C), 1.0);
}

TEST(AntiWindup, NoEffectUnsaturatedBoundedStateWhenSaturated) {
    StateSpace h = test_h();
    h.A(0, 0) = 1.0;  // a pure integrator: the case that winds up
    const MatrixXd l = emit::antiwindup_gain(h);
    const MatrixXd zero = MatrixXd::Zero(3, 2);
    MatrixXd e = MatrixXd::Zero(2, 4000);
    e.leftCols(2000).setConstant(5.0);  // long demand, then released
    // unsaturated: identical outputs with and without L
    const MatrixXd a = emit::simulate_clipped(h, l, e, 1e9), b = emit::simulate_clipped(h, zero, e, 1e9);
    EXPECT_LT((a.topRows(2) - b.topRows(2)).cwiseAbs().maxCoeff(), 1e-12);
    // saturated at 0.05: without L the integrator state keeps growing; with L it stays bounded
    const double ymax = 0.05;
    const MatrixXd w = emit::simulate_clipped(h, zero, e, ymax), aw = emit::simulate_clipped(h, l, e, ymax);
    EXPECT_GT(w(2, 1999), 5.0 * aw(2, 1999)) << "without L " << w(2, 1999) << ", with L " << aw(2, 1999);
    // and after release, the loop with L leaves saturation sooner
    auto first_unsat = [&](const MatrixXd& m) {
        for (int k = 2000; k < 4000; ++k)
            if (std::abs(m(0, k)) < ymax * 0.999 && std::abs(m(1, k)) < ymax * 0.999) return k;
        return 4000;
    };
    EXPECT_LT(first_unsat(aw), first_unsat(w));
}
