// Tests for the spec's validation (codegen/synth/spec.hpp): every file under
// tests/codegen/bad_specs/ is rejected with the error its header announces (kind, key, text) at the
// line marked "#<-"; the issue's error classes each have a file; the project's own specs pass; and
// the sampling criteria (ts_too_coarse) sit exactly where their closed forms put them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "spec.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;
namespace fs = std::filesystem;

namespace {

struct Expect {
    std::string path, kind, key, text, stage;
    int line = 0;  // the line holding "#<-"
};

std::string read(const std::string& p) {
    std::ifstream f(p);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

Expect header(const std::string& path) {
    Expect e;
    e.path = path;
    std::istringstream in(read(path));
    std::string l;
    for (int n = 1; std::getline(in, l); ++n) {
        auto field = [&](const std::string& name, std::string& out) {
            const std::string tag = "# expect-" + name + ": ";
            if (l.rfind(tag, 0) == 0) out = l.substr(tag.size());
        };
        field("kind", e.kind);
        field("key", e.key);
        field("text", e.text);
        field("stage", e.stage);
        if (l.find("#<-") != std::string::npos) e.line = n;
    }
    return e;
}

std::vector<std::string> bad_specs() {
    std::vector<std::string> v;
    for (const auto& f : fs::directory_iterator("tests/codegen/bad_specs"))
        if (f.path().extension() == ".toml") v.push_back(f.path().string());
    std::sort(v.begin(), v.end());
    return v;
}

std::string paper_text() { return read("codegen/specs/lee_yae_example.toml"); }

std::string set_line(std::string t, const std::string& key, const std::string& line) {
    const size_t p = t.find("\n" + key + " = ");
    EXPECT_NE(p, std::string::npos) << "test bug: no '" << key << " = ' line";
    if (p == std::string::npos) return t;
    const size_t e = t.find('\n', p + 1);
    return t.replace(p + 1, e - p - 1, line);
}

}  // namespace

TEST(BadSpecs, EachFileGivesItsNamedError) {
    const auto files = bad_specs();
    ASSERT_GE(files.size(), 20u) << "tests/codegen/bad_specs/ should hold the bad-spec cases";
    for (const std::string& f : files) {
        const Expect e = header(f);
        SCOPED_TRACE(f);
        ASSERT_FALSE(e.kind.empty()) << "no '# expect-kind:' line";
        ASSERT_GT(e.line, 0) << "no line marked #<-";
        const std::string where = f + ":" + std::to_string(e.line) + ": ";
        const std::string head = e.kind == "syntax" ? where + "TOML syntax error" : where + "key '" + e.key + "': ";
        try {
            const Spec s = parse_spec(f);
            if (e.stage != "implementation") {
                ADD_FAILURE() << "accepted; expected [" << e.kind << "] " << head << e.text;
                continue;
            }
            check_implementation_scope(s);
            ADD_FAILURE() << "accepted by check_implementation_scope; expected [" << e.kind << "] " << head;
        } catch (const SpecError& err) {
            const std::string got = err.what();
            EXPECT_EQ(err.kind, e.kind) << "got: " << got;
            EXPECT_EQ(got.rfind(head, 0), 0u) << "expected the message to start with: " << head << "\n got: " << got;
            EXPECT_NE(got.find(e.text), std::string::npos) << "expected the text: " << e.text << "\n got: " << got;
            const std::string tail = " [" + e.kind + "]";
            EXPECT_TRUE(got.size() > tail.size() && got.compare(got.size() - tail.size(), tail.size(), tail) == 0)
                << "expected the message to end with" << tail << "\n got: " << got;
            if (e.stage == "implementation") {
                EXPECT_NO_THROW(parse_spec(f)) << "an implementation-scope case must be a valid spec";
            }
        }
    }
}

TEST(BadSpecs, EveryErrorClassOfTheIssueHasAFile) {
    std::set<std::string> kinds;
    for (const std::string& f : bad_specs()) kinds.insert(header(f).kind);
    for (const char* k : {"missing_key", "unknown_key", "wrong_dimension", "wrong_type", "non_finite", "unstable_weight",
                          "nonminimum_phase_weight", "singular_weight", "improper_weight", "unstable_G", "d12_rank_deficient",
                          "ts_too_coarse", "unsupported", "syntax", "zero_weight", "renamed_key", "bad_name", "removed_key",
                          "singular_jacobian", "robot_syntax", "tool_link", "joint_type", "joint_limits", "no_inertia",
                          "bad_mass", "inertia_not_pd", "io"})
        EXPECT_TRUE(kinds.count(k)) << "no bad spec of kind " << k;
}

TEST(BadSpecs, TheProjectSpecsPass) {
    for (const auto& f : fs::directory_iterator("codegen/specs")) {
        if (f.path().extension() != ".toml") continue;
        SCOPED_TRACE(f.path().string());
        EXPECT_NO_THROW(check_implementation_scope(parse_spec(f.path().string())));
    }
    EXPECT_NO_THROW(check_implementation_scope(parse_spec("tests/codegen/emit_specs/paper_1ms.toml")));
}

// The contact mode of a 2x2 Lambda with E = k I, in closed form: omega_E^2 = k / lambda_min(Lambda),
// lambda_min = (tr - sqrt(tr^2 - 4 det)) / 2. The check must pass just below pi/omega_E and fail
// just above.
TEST(BadSpecs, ContactModeBoundaryIsNyquist) {
    // Lambda of the paper's arm at (60 deg, -120 deg) in closed form: J = [0 sqrt3; 2 1],
    // M = [25/6 1/12; 1/12 13/12], (J M^-1 J^T)^-1 = [49/72 -1/sqrt3; -1/sqrt3 25/24] (eq 29: 0.6805, -0.5773, 1.0417)
    const double l11 = 49.0 / 72.0, l12 = -1.0 / std::sqrt(3.0), l22 = 25.0 / 24.0, k = 1e5;
    const double tr = l11 + l22, det = l11 * l22 - l12 * l12;
    const double lmin = 0.5 * (tr - std::sqrt(tr * tr - 4.0 * det));
    const double w = std::sqrt(k / lmin), ts_max = M_PI / w;
    EXPECT_NEAR(w, 624.77, 0.01);  // sqrt(1e5 / 0.25619)
    auto with_ts = [&](double ts) {
        std::ostringstream l;
        l.precision(17);
        l << "ts_s = " << ts;
        // the spec's 120 Hz force-error low-pass would be above these Ts' Nyquist frequency (its
        // own error); this test is about the contact mode, so the filter goes to 1 Hz
        return set_line(set_line(paper_text(), "force_lowpass_hz", "force_lowpass_hz = [1.0]"), "ts_s", l.str());
    };
    EXPECT_NO_THROW(parse_spec_text(with_ts(0.999 * ts_max), "codegen/specs/x.toml"));
    try {
        parse_spec_text(with_ts(1.001 * ts_max), "codegen/specs/x.toml");
        FAIL() << "ts_s = " << 1.001 * ts_max << " accepted; the contact mode is " << w << " rad/s";
    } catch (const SpecError& e) {
        EXPECT_EQ(e.kind, "ts_too_coarse") << e.what();
        EXPECT_NE(std::string(e.what()).find("too coarse for the environment"), std::string::npos) << e.what();
    }
}

// Without delay the sampled PD loop (hold, unit double integrator) has the characteristic
// polynomial z^2 - (2 - T kv - T^2 kp / 2) z + (1 - T kv + T^2 kp / 2); Jury's test gives
// stability iff T kp / 2 < kv < 2 / T. With kv = 40, kp = 400 the bound is T < 0.05 s.
TEST(BadSpecs, SampledTargetBoundaryIsJury) {
    std::string t = set_line(paper_text(), "stiffness_n_per_m", "stiffness_n_per_m = [100.0, 100.0]");
    t = set_line(t, "force_lowpass_hz", "force_lowpass_hz = [1.0]");  // below Nyquist at 0.05 s
    t = set_line(t, "delay_steps", "delay_steps = 0");
    EXPECT_NO_THROW(parse_spec_text(set_line(t, "ts_s", "ts_s = 0.0495"), "codegen/specs/x.toml"));
    try {
        parse_spec_text(set_line(t, "ts_s", "ts_s = 0.0505"), "codegen/specs/x.toml");
        FAIL() << "ts_s = 0.0505 s accepted; kv T = 2.02 > 2";
    } catch (const SpecError& e) {
        EXPECT_EQ(e.kind, "ts_too_coarse") << e.what();
        EXPECT_NE(std::string(e.what()).find("too coarse for the target dynamics of axis 0"), std::string::npos) << e.what();
    }
}
