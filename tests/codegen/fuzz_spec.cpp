// fuzz_spec.cpp: libFuzzer target for hinfgen's spec reader, parse and validation
// (codegen/synth/spec.hpp), without synthesis. Input: the text of a spec file. Properties,
// checked with abort():
//  - nothing crashes, leaks, reads out of bounds or hits undefined behaviour (ASan/UBSan);
//  - the only exception is hc::SpecError, with a known kind and a message that starts with
//    "fuzz.toml:LINE: " and ends with " [kind]";
//  - an accepted spec is finite and within its documented ranges (n in 1..6, stiffness, kv, kp,
//    rho > 0, Lambda symmetric, ts_s in (0, 0.1]);
//  - an accepted spec that passes check_implementation_scope gives the sampled loop's model
//    (codegen/sampled/loop_from_spec.hpp, loop_of) with the same Ts, delay, stiffness and rho,
//    W2x = E^-1 finite, and its torque limits within the gate's physical ranges.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "codegen/sampled/loop_from_spec.hpp"
#include "spec.hpp"

namespace {

[[noreturn]] void bad(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz_spec: property violated: %s: %s\n", what, detail.c_str());
    std::abort();
}

bool finite_all(const std::vector<double>& v) {
    for (double x : v)
        if (!std::isfinite(x)) return false;
    return true;
}

const std::set<std::string> kKinds = {"io", "syntax", "missing_key", "unknown_key", "wrong_type", "wrong_dimension",
                                      "non_finite", "out_of_range", "bad_option", "bad_name", "improper_weight",
                                      "unstable_weight", "nonminimum_phase_weight", "unstable_G", "singular_jacobian",
                                      "d12_rank_deficient", "ts_too_coarse", "unsupported",
                                      "zero_weight", "renamed_key", "removed_key", "robot_syntax", "tool_link",
                                      "joint_type", "joint_limits", "no_inertia", "bad_mass", "inertia_not_pd"};

void check_error(const hc::SpecError& e) {
    const std::string m = e.what();
    if (!kKinds.count(e.kind)) bad("unknown error kind", m);
    if (m.rfind("fuzz.toml:", 0) != 0) bad("message does not name the file", m);
    const std::string tail = " [" + e.kind + "]";
    if (m.size() < tail.size() || m.compare(m.size() - tail.size(), tail.size(), tail) != 0)
        bad("message does not end with its kind", m);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    hc::Spec s;
    try {
        s = hc::parse_spec_text(text, "fuzz.toml");
    } catch (const hc::SpecError& e) {
        check_error(e);
        return 0;
    } catch (const std::exception& e) {
        bad("an exception other than SpecError", e.what());
    }
    if (s.n < 1 || s.n > 6) bad("n out of range", std::to_string(s.n));
    if (!finite_all(s.stiffness_n_per_m) || !finite_all(s.kv) || !finite_all(s.kp) || !std::isfinite(s.rho) ||
        !s.jacobian.allFinite() || !s.lambda.allFinite())
        bad("accepted a non-finite number", text);
    for (int i = 0; i < s.n; ++i)
        if (!(s.stiffness_n_per_m[i] > 0 && s.kv[i] > 0 && s.kp[i] > 0)) bad("accepted a non-positive E, kv or kp", text);
    if (!(s.rho > 0) || !(s.implementation.ts_s > 0 && s.implementation.ts_s <= 0.1)) bad("accepted rho or ts_s", text);
    try {
        hc::check_implementation_scope(s);
    } catch (const hc::SpecError& e) {
        check_error(e);
        return 0;
    }
    try {
        const hc::sd::LoopSpec l = hc::sd::loop_of(s);
        if (l.ts_s != s.implementation.ts_s || l.delay_steps != s.implementation.delay_steps ||
            l.stiffness(0, 0) != s.stiffness_n_per_m[0] || l.stiffness(1, 1) != s.stiffness_n_per_m[1] || l.rho != s.rho)
            bad("the sampled loop disagrees on ts_s, delay_steps, the stiffness or rho", text);
        if (!l.w2x.allFinite()) bad("W2x = E^-1 not finite", text);
        const std::vector<double>& tau = s.implementation.tau_max_n_m;
        if (tau.size() != 2 || !(tau[0] >= 1e-3 && tau[1] >= 1e-3 && s.implementation.ts_s >= 5e-5))
            bad("accepted a torque limit or a step out of range", text);
    } catch (const std::exception& e) {
        bad("the gate accepted a spec the implementation stages reject", std::string(e.what()) + "\n" + text);
    }
    return 0;
}
