// spec.hpp: the design spec (TOML), parsed and validated.
//
// Schema (keys and meaning fixed by issue 3; codegen/specs/lee_yae_example.toml is the paper's
// example, eqs 24-29). n = number of Cartesian axes = length of environment.stiffness_n_per_m.
//
//   name = "..."                         [A-Za-z0-9_-]+, names the output folder build/gen/<name>/
//   [environment]  mass_kg, damping_ns_per_m, stiffness_n_per_m: n numbers each (eq 6, diagonal)
//                  mass >= 0, damping >= 0, stiffness > 0
//   [target]       kv, kp: n numbers, > 0 (eq 25: G = s^2 + kv s + kp per axis, stable)
//   [arm]          jacobian, lambda: n x n (eq 29), at the design configuration
//   [weights]      w1x, w1f: n diagonal entries { num = [...], den = [...] } (descending powers
//                  of s; num = [0.0] is a zero entry); each proper and stable (eqs 26)
//                  w2x = "inverse_stiffness" (eq 27: W2x = E^-1, so E W2x = I)
//                  w2f = "zero" (eq 27; see codegen/README.md for why only zero is supported)
//                  rho > 0 (eq 28: W3tau = rho I)
//   [synthesis]    gamma_rel_tol in (0, 0.1], backoff in [0, 1)            (optional, defaults)
//   [implementation]  ts_s > 0, delay_steps >= 0, reduction_tol >= 0, order >= 0 (0: automatic),
//                  (order may also be "auto"), tau_max_nm: n numbers > 0      (optional, defaults)
//                  -- parsed and kept for the implementation stages (branch emit)
//
// Errors: hc::SpecError, what() = "FILE:LINE: key 'table.key': expected ..., got ...".
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "linalg.hpp"

namespace hc {

struct SpecError : std::runtime_error {
    explicit SpecError(const std::string& m) : std::runtime_error(m) {}
};

struct TransferFunction {
    std::vector<double> num, den;  // descending powers of s
    bool is_zero() const;
};

struct Spec {
    std::string path;  // the file it came from (for messages)
    std::string name;
    int n = 0;         // axes
    std::vector<double> mass_kg, damping_ns_per_m, stiffness_n_per_m;
    std::vector<double> kv, kp;
    Mat jacobian, lambda;
    std::vector<TransferFunction> w1x, w1f;
    std::string w2x = "inverse_stiffness";
    std::string w2f = "zero";
    double rho = 0.0;
    double gamma_rel_tol = 1e-6;
    double backoff = 1e-3;
    struct Implementation {
        bool present = false;          // true if the [implementation] table was given
        double ts_s = 0.001;
        int delay_steps = 1;
        double reduction_tol = 0.02;
        int order = 0;                 // 0: chosen by reduction_tol
        std::vector<double> tau_max_nm;  // default 150 N m per joint
    } implementation;
};

Spec parse_spec(const std::string& path);
// Same, from text; `path` is used in messages only.
Spec parse_spec_text(const std::string& text, const std::string& path);

}  // namespace hc
