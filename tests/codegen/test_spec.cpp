// Tests for codegen/synth/spec: the paper's spec parses to eqs 24-29; one test per error class,
// each asserting file, line, key and expectation in the message.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "spec.hpp"

using namespace hc;
using Eigen::MatrixXd;
using Eigen::MatrixXcd;

namespace {
std::string paper_text() {
    std::ifstream f("codegen/specs/lee_yae_example.toml");
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}
std::string replace(std::string t, const std::string& from, const std::string& to) {
    const size_t p = t.find(from);
    EXPECT_NE(p, std::string::npos) << "test bug: '" << from << "' not in the spec";
    if (p != std::string::npos) t.replace(p, from.size(), to);
    return t;
}
int line_of(const std::string& t, const std::string& what) {
    const size_t p = t.find(what);
    int l = 1;
    for (size_t i = 0; i < p && i < t.size(); ++i) l += t[i] == '\n';
    return l;
}
void expect_error(const std::string& text, const std::string& want) {
    try {
        parse_spec_text(text, "codegen/specs/bad.toml");
        FAIL() << "expected SpecError containing: " << want;
    } catch (const SpecError& e) {
        EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << "expected: " << want << "\n got: " << e.what();
    }
}
}  // namespace

TEST(Spec, PaperExampleIsEqs24To29) {
    Spec s = parse_spec("codegen/specs/lee_yae_example.toml");
    EXPECT_EQ(s.name, "lee_yae_example");
    ASSERT_EQ(s.n, 2);
    EXPECT_EQ(s.stiffness_n_per_m[0], 1e5);
    EXPECT_EQ(s.kv[1], 40.0);
    EXPECT_EQ(s.kp[0], 400.0);
    // eq 29's printed digits, from the robot description at q = (60 deg, -120 deg)
    const double j29[2][2] = {{0.0, 1.7321}, {2.0, 1.0}}, l29[2][2] = {{0.6805, -0.5773}, {-0.5773, 1.0417}};
    for (int i = 0; i < 2; ++i)
        for (int k = 0; k < 2; ++k) {
            EXPECT_NEAR(s.jacobian(i, k), j29[i][k], 5e-5) << i << k;
            EXPECT_NEAR(s.lambda(i, k), l29[i][k], 1e-4) << i << k;  // 0.680556 prints as 0.6805 in the paper
        }
    EXPECT_EQ(s.arm.robot.name, "lee_yae_2link");
    EXPECT_EQ(s.arm.robot.joints.size(), 2u);
    EXPECT_TRUE(s.w1x(1, 1).is_zero());
    EXPECT_EQ(s.w1f(1, 1).num[0], 0.01);
    EXPECT_EQ(s.rho, 1e-6);
    EXPECT_EQ(s.backoff, 1e-3);
    EXPECT_TRUE(s.implementation.present);
    EXPECT_EQ(s.implementation.ts_s, 0.001);
    EXPECT_EQ(s.implementation.tau_max_n_m[1], 150.0);
}

TEST(SpecErrors, MissingFile) {
    try {
        parse_spec("no/such/spec.toml");
        FAIL();
    } catch (const SpecError& e) {
        EXPECT_STREQ(e.what(), "no/such/spec.toml:0: cannot read the spec file: No such file or directory [io]");
        EXPECT_EQ(e.kind, "io");
    }
}

TEST(SpecErrors, Syntax) {
    const std::string t = replace(paper_text(), "kv = [40.0, 40.0]", "kv = [40.0, 40.0");
    // toml++ reports the line where it saw the unexpected token: the next key.
    expect_error(t, "bad.toml:" + std::to_string(line_of(t, "kp = [400.0")) + ": TOML syntax error: Error while parsing array");
}

TEST(SpecErrors, MissingKey) {
    const std::string t = replace(paper_text(), "rho = 1.0e-6", "");
    expect_error(t, "bad.toml:" + std::to_string(line_of(t, "[weights]")) + ": key 'weights.rho': missing, expected a number > 0");
}

TEST(SpecErrors, MissingTable) {
    std::string t = replace(paper_text(), "[target]", "");
    t = replace(t, "kv = [40.0, 40.0]", "");
    t = replace(t, "kp = [400.0, 400.0]", "");
    expect_error(t, "bad.toml:1: key 'target': missing table [target] [missing_key]");
}

TEST(SpecErrors, MisspelledTableIsUnknown) {
    const std::string t = replace(paper_text(), "[target]", "[targets]");
    expect_error(t, "bad.toml:" + std::to_string(line_of(t, "[targets]")) + ": key 'targets': unknown key (known at the top level: name, environment, target, arm, weights, synthesis, implementation, compensator) [unknown_key]");
}

TEST(SpecErrors, WrongType) {
    const std::string t = replace(paper_text(), "rho = 1.0e-6", "rho = \"small\"");
    expect_error(t, "bad.toml:" + std::to_string(line_of(t, "rho = ")) + ": key 'weights.rho': expected a number, got a string");
}

TEST(SpecErrors, WrongLength) {
    const std::string t = replace(paper_text(), "kp = [400.0, 400.0]", "kp = [400.0, 400.0, 1.0]");
    expect_error(t, "bad.toml:" + std::to_string(line_of(t, "kp = ")) + ": key 'target.kp': expected 2 entries (one per axis), got 3");
}

TEST(SpecErrors, OutOfRange) {
    const std::string t = replace(paper_text(), "stiffness_n_per_m = [1.0e5, 1.0e5]", "stiffness_n_per_m = [1.0e5, -1.0]");
    expect_error(t, "key 'environment.stiffness_n_per_m[1]': expected a contact stiffness (soft foam to steel) in [1, 1e+09] N/m, got -1");
}

TEST(SpecErrors, UnstableWeight) {
    const std::string t = replace(paper_text(), "den = [10.0, 1.0]", "den = [10.0, -1.0]");
    expect_error(t, "bad.toml:" + std::to_string(line_of(t, "den = [10.0, -1.0]")) +
                        ": key 'weights.w1x[0].den': expected a stable weight (all denominator roots in the open left half plane");
}

TEST(SpecErrors, ImproperWeight) {
    const std::string t = replace(paper_text(), "num = [0.01, 1.0], den = [0.1, 1.0]", "num = [1.0, 0.01, 1.0], den = [0.1, 1.0]");
    expect_error(t, "key 'weights.w1f[1]': expected a proper transfer function (numerator degree <= denominator degree), got degrees 2 > 1");
}

TEST(SpecErrors, UnknownOption) {
    const std::string t = replace(paper_text(), "w2f = \"zero\"", "w2f = \"unit\"");
    expect_error(t, "key 'weights.w2f': expected \"zero\"");
}

TEST(SpecErrors, SingularJacobian) {
    // q2 = 0: the arm stretched out, J singular
    const std::string t = replace(paper_text(), "design_q_rad = [1.0471975511965976, -2.0943951023931953]",
                                  "design_q_rad = [1.0471975511965976, 0.0]");
    expect_error(t, "key 'arm.design_q_rad': codegen/robots/lee_yae_2link.urdf: chain 'base' .. 'tool': the design configuration is singular");
}

TEST(SpecErrors, BadName) {
    const std::string t = replace(paper_text(), "name = \"lee_yae_example\"", "name = \"../evil\"");
    expect_error(t, "bad.toml:" + std::to_string(line_of(t, "name = ")) + ": key 'name': expected a lower-case C identifier");
}

TEST(Spec, OrderAutoAccepted) {
    // The default spec says order = "auto" (-1 in hc::Spec: chosen by the implementation stages).
    const std::string t = paper_text();
    EXPECT_NE(t.find("order = \"auto\""), std::string::npos) << "the default spec should say order = \"auto\"";
    EXPECT_EQ(parse_spec_text(t, "codegen/specs/x.toml").implementation.order, -1);
    EXPECT_EQ(parse_spec_text(replace(t, "order = \"auto\"", "order = 3"), "codegen/specs/x.toml").implementation.order, 3);
    expect_error(replace(paper_text(), "order = \"auto\"", "order = \"big\""), "key 'implementation.order': expected an integer in [0, 16] or \"auto\", got \"big\" [bad_option]");
}

// Found by tests/codegen/fuzz_spec.cpp: toml++ 3.3 aborts on an assertion for a NUL after '[' (it
// crashed hinfgen) and reaches __builtin_unreachable for U+023C where it looks for whitespace.
// Both are now syntax errors naming the line and column, before toml++ sees the text.
TEST(SpecErrors, ControlAndNonAsciiBytesAreSyntaxErrors) {
    expect_error(std::string("name = \"x\"\n[\0", 13), "bad.toml:2: TOML syntax error: byte 0x00 at column 2: spec files are ASCII text");
    expect_error("name\xc8\xbc = \"x\"\n", "bad.toml:1: TOML syntax error: byte 0xC8 at column 5");
    expect_error("name = \"x\"\x7f\n", "bad.toml:1: TOML syntax error: byte 0x7F at column 11");
    EXPECT_EQ(parse_spec_text(paper_text() + "\t\r\n", "codegen/specs/x.toml").name, "lee_yae_example");  // tab, CR are fine
}

// The schema is the parser's list of keys: every key of every shipped spec is in it, every row
// states its range and meaning, and an old key name is refused with its new name.
TEST(Schema, ListsEveryKeyTheShippedSpecsUse) {
    std::set<std::string> keys;
    for (const SchemaKey& e : spec_schema()) {
        EXPECT_TRUE(keys.insert(e.key).second) << "twice in the schema: " << e.key;
        EXPECT_FALSE(e.range.empty() || e.doc.empty() || e.type.empty() || e.dflt.empty()) << e.key;
    }
    for (const char* f : {"codegen/specs/lee_yae_example.toml", "codegen/specs/lee_yae_high_dc.toml",
                          "codegen/specs/impedance_baseline.toml"}) {
        std::ifstream in(f);
        std::string line, table;
        while (std::getline(in, line)) {
            if (line.empty() || line[0] == '#') continue;
            if (line[0] == '[') {
                table = line.substr(1, line.find(']') - 1);
                continue;
            }
            const size_t eq = line.find(" = ");
            if (eq == std::string::npos) continue;
            const std::string key = (table.empty() ? "" : table + ".") + line.substr(0, line.find_first_of(" =\t"));
            EXPECT_TRUE(keys.count(key)) << f << ": " << key << " is not in the schema";
        }
    }
    const std::string table = schema_table();
    EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), static_cast<long>(keys.size()) + 2);
}

TEST(Schema, AnOldKeyNameNamesTheNewOne) {
    expect_error(replace(paper_text(), "tau_max_n_m = ", "tau_max_nm = "),
                 "key 'implementation.tau_max_nm': renamed: write 'implementation.tau_max_n_m'");
    expect_error(replace(paper_text(), "damping_n_s_per_m = ", "damping_ns_per_m = "),
                 "key 'environment.damping_ns_per_m': renamed: write 'environment.damping_n_s_per_m'");
}
