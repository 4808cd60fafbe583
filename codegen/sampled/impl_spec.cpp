// impl_spec.cpp: see impl_spec.hpp.
#include "codegen/sampled/impl_spec.hpp"

#include <cmath>
#include <stdexcept>

#include "toml_checked.hpp"  // toml++ with its internal checks as exceptions
#include "toml_precheck.hpp"
#include "spec.hpp"  // read_spec_file: the one way to read a spec file

namespace hc::sd {

namespace {

struct Ctx {
    std::string path;
    [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& what) const {
        std::string where = path;
        if (n && n->source().begin.line > 0) where += ":" + std::to_string(n->source().begin.line);
        throw std::runtime_error(where + ": key '" + key + "': " + what);
    }
};

const toml::node* get(const toml::table& t, const std::string& dotted) {
    const toml::node* n = &t;
    size_t p = 0;
    while (n) {
        const size_t q = dotted.find('.', p);
        const std::string part = dotted.substr(p, q == std::string::npos ? std::string::npos : q - p);
        const toml::table* tt = n->as_table();
        n = tt ? tt->get(part) : nullptr;
        if (q == std::string::npos) break;
        p = q + 1;
    }
    return n;
}

double num(const Ctx& c, const toml::node* n, const std::string& key) {
    if (auto v = n->value<double>()) {
        if (!std::isfinite(*v)) c.fail(n, key, "expected a finite number");
        return *v;
    }
    c.fail(n, key, "expected a number");
}

double req_num(const Ctx& c, const toml::table& t, const std::string& key) {
    const toml::node* n = get(t, key);
    if (!n) c.fail(nullptr, key, "missing (expected a number)");
    return num(c, n, key);
}

std::array<double, 2> pair(const Ctx& c, const toml::node* n, const std::string& key) {
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a || a->size() != 2) c.fail(n, key, "expected an array of 2 numbers (axes x, z)");
    return {num(c, a->get(0), key), num(c, a->get(1), key)};
}

Eigen::Matrix2d mat2(const Ctx& c, const toml::node* n, const std::string& key) {
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a || a->size() != 2) c.fail(n, key, "expected a 2 x 2 array of arrays");
    Eigen::Matrix2d m;
    for (int i = 0; i < 2; ++i) {
        const auto r = pair(c, a->get(i), key);
        m(i, 0) = r[0];
        m(i, 1) = r[1];
    }
    return m;
}

std::vector<double> poly(const Ctx& c, const toml::node* n, const std::string& key) {
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a || a->empty()) c.fail(n, key, "expected a non-empty array of coefficients");
    std::vector<double> v;
    for (size_t i = 0; i < a->size(); ++i) v.push_back(num(c, a->get(i), key));
    return v;
}

std::array<Tf, 2> tf_pair(const Ctx& c, const toml::table& t, const std::string& key) {
    const toml::node* n = get(t, key);
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a || a->size() != 2) c.fail(n, key, "expected 2 transfer functions { num = [..], den = [..] }");
    std::array<Tf, 2> w;
    for (int i = 0; i < 2; ++i) {
        const toml::table* e = a->get(i)->as_table();
        if (!e) c.fail(a->get(i), key, "expected a table { num = [..], den = [..] }");
        w[i].num = poly(c, e->get("num"), key + ".num");
        w[i].den = poly(c, e->get("den"), key + ".den");
        bool den_zero = true;
        for (double v : w[i].den) den_zero = den_zero && v == 0.0;
        if (den_zero) c.fail(e->get("den"), key + ".den", "denominator is zero");
        if (w[i].num.size() > w[i].den.size()) c.fail(e->get("num"), key, "improper weight (num degree > den degree)");
        // stable weights only (eq 26: stable, proper, minimum phase); degree <= 2 checked by roots
        if (w[i].den.size() == 2 && !w[i].is_zero() && w[i].den[1] / w[i].den[0] <= 0.0)
            c.fail(e->get("den"), key + ".den", "unstable or marginal weight pole");
    }
    return w;
}

}  // namespace

DesignSpec read_design_spec(const std::string& path) { return read_design_spec_text(read_spec_file(path), path); }

DesignSpec read_design_spec_text(const std::string& text, const std::string& path) {
    Ctx c{path};
    toml::table t;
    try {
        const hc::TomlPrecheckError pe = hc::toml_precheck(text);
        if (pe.failed) throw std::runtime_error(path + ":" + std::to_string(pe.line) + ": TOML parse error: " + pe.message);
        t = toml::parse(text, path);
    } catch (const toml::parse_error& e) {
        throw std::runtime_error(path + ":" + std::to_string(e.source().begin.line) + ": TOML parse error: " +
                                 std::string(e.description()));
    } catch (const hc::TomlInternalError& e) {
        throw std::runtime_error(path + ": TOML parse error: " + e.what());
    }
    DesignSpec d;
    LoopSpec& s = d.loop;
    ImplSpec& im = d.impl;
    const toml::node* nn = get(t, "name");
    if (!nn || !nn->value<std::string>()) c.fail(nn, "name", "missing or not a string");
    im.name = *nn->value<std::string>();
    // [implementation]
    if (const toml::node* n = get(t, "implementation.ts_s")) im.ts_s = num(c, n, "implementation.ts_s");
    if (!(im.ts_s > 0.0 && im.ts_s <= 0.1)) c.fail(get(t, "implementation.ts_s"), "implementation.ts_s", "expected 0 < ts_s <= 0.1 s");
    if (const toml::node* n = get(t, "implementation.delay_steps")) {
        auto v = n->value<int64_t>();
        if (!v || *v < 0 || *v > 20 || !n->is_integer()) c.fail(n, "implementation.delay_steps", "expected an integer in 0..20");
        im.delay_steps = static_cast<int>(*v);
    }
    if (const toml::node* n = get(t, "implementation.reduction_tol")) {
        im.reduction_tol = num(c, n, "implementation.reduction_tol");
        if (!(im.reduction_tol >= 0.0 && im.reduction_tol < 10.0)) c.fail(n, "implementation.reduction_tol", "expected 0 <= tol < 10");
    }
    if (const toml::node* n = get(t, "implementation.order")) {
        if (n->is_string()) {
            if (*n->value<std::string>() != "auto") c.fail(n, "implementation.order", "expected \"auto\" or an integer 0..16");
        } else if (n->is_integer()) {
            const int64_t v = *n->value<int64_t>();
            if (v < 0 || v > 16) c.fail(n, "implementation.order", "expected \"auto\" or an integer 0..16");
            im.order = static_cast<int>(v);
        } else {
            c.fail(n, "implementation.order", "expected \"auto\" or an integer 0..16");
        }
    }
    if (const toml::node* n = get(t, "implementation.tau_max_nm")) {
        im.tau_max_nm = pair(c, n, "implementation.tau_max_nm");
        if (!(im.tau_max_nm[0] > 0 && im.tau_max_nm[1] > 0)) c.fail(n, "implementation.tau_max_nm", "expected positive limits");
    }
    if (const toml::node* n = get(t, "implementation.prewarp_rad_s")) {
        im.prewarp_rad_s = num(c, n, "implementation.prewarp_rad_s");
        if (im.prewarp_rad_s < 0 || im.prewarp_rad_s * im.ts_s >= M_PI) c.fail(n, "implementation.prewarp_rad_s", "expected 0 <= w < pi/ts_s");
    }
    if (const toml::node* n = get(t, "implementation.chatter_limit")) {
        im.chatter_limit = num(c, n, "implementation.chatter_limit");
        if (!(im.chatter_limit > 0)) c.fail(n, "implementation.chatter_limit", "expected a positive ratio");
    }
    if (const toml::node* n = get(t, "implementation.stiffness_range_n_per_m")) {
        const auto r = pair(c, n, "implementation.stiffness_range_n_per_m");
        if (!(r[0] > 0 && r[1] >= r[0] && r[1] <= 1e9))
            c.fail(n, "implementation.stiffness_range_n_per_m", "expected [lo, hi] with 0 < lo <= hi <= 1e9 N/m");
        im.stiffness_range = r;
    }
    if (const toml::node* n = get(t, "implementation.stiffness_grid_points")) {
        auto v = n->value<int64_t>();
        if (!v || !n->is_integer() || *v < 2 || *v > 64)
            c.fail(n, "implementation.stiffness_grid_points", "expected an integer in 2..64");
        im.stiffness_grid_points = static_cast<int>(*v);
    }
    if (const toml::node* n = get(t, "implementation.force_lowpass_hz")) {
        const toml::array* a = n->as_array();
        if (!a || a->size() > 8) c.fail(n, "implementation.force_lowpass_hz", "expected an array of at most 8 frequencies");
        for (size_t i = 0; i < a->size(); ++i) {
            const double f = num(c, a->get(i), "implementation.force_lowpass_hz");
            if (!(f > 0 && f < 0.5 / im.ts_s))
                c.fail(a->get(i), "implementation.force_lowpass_hz", "expected 0 < f < 1/(2 ts_s) (below Nyquist)");
            im.force_lowpass_hz.push_back(f);
        }
    }
    if (const toml::node* n = get(t, "implementation.force_lowpass_backoff")) {
        im.force_lowpass_backoff = num(c, n, "implementation.force_lowpass_backoff");
        if (!(im.force_lowpass_backoff > 0 && im.force_lowpass_backoff <= 0.05))
            c.fail(n, "implementation.force_lowpass_backoff", "expected 0 < backoff <= 0.05");
    }
    // [compensator]
    if (const toml::node* n = get(t, "compensator.kind")) {
        if (!n->value<std::string>() || (*n->value<std::string>() != "hinf" && *n->value<std::string>() != "constant"))
            c.fail(n, "compensator.kind", "expected \"hinf\" or \"constant\"");
        im.kind = *n->value<std::string>();
    }
    if (im.kind == "constant") {
        const toml::node* n = get(t, "compensator.gain_m_per_s2_per_n");
        if (!n) c.fail(nullptr, "compensator.gain_m_per_s2_per_n", "missing (required for kind = \"constant\")");
        im.gain = pair(c, n, "compensator.gain_m_per_s2_per_n");
    }
    // the loop
    s.ts_s = im.ts_s;
    s.delay_steps = im.delay_steps;
    s.prewarp_rad_s = im.prewarp_rad_s;
    for (const char* k : {"environment.mass_kg", "environment.damping_ns_per_m"}) {
        const toml::node* n = get(t, k);
        if (n) {
            const auto v = pair(c, n, k);
            if (v[0] != 0.0 || v[1] != 0.0)
                c.fail(n, k, "the sampled loop models a stiffness-only environment (eq 24): expected [0.0, 0.0]");
        }
    }
    const auto kst = pair(c, get(t, "environment.stiffness_n_per_m"), "environment.stiffness_n_per_m");
    if (!(kst[0] > 0 && kst[1] > 0)) c.fail(get(t, "environment.stiffness_n_per_m"), "environment.stiffness_n_per_m", "expected positive stiffness");
    s.stiffness = Eigen::Vector2d(kst[0], kst[1]).asDiagonal();
    s.kv = pair(c, get(t, "target.kv"), "target.kv");
    s.kp = pair(c, get(t, "target.kp"), "target.kp");
    for (int i = 0; i < 2; ++i)
        if (!(s.kp[i] > 0 && s.kv[i] > 0)) c.fail(get(t, "target.kp"), "target.kp/kv", "expected positive gains (G(s) stable, eq 25)");
    s.jacobian = mat2(c, get(t, "arm.jacobian"), "arm.jacobian");
    s.lambda = mat2(c, get(t, "arm.lambda"), "arm.lambda");
    if (std::abs(s.jacobian.determinant()) < 1e-9) c.fail(get(t, "arm.jacobian"), "arm.jacobian", "singular Jacobian");
    if (im.kind == "hinf" || get(t, "weights")) {
        s.w1x = tf_pair(c, t, "weights.w1x");
        s.w1f = tf_pair(c, t, "weights.w1f");
        const toml::node* w2x = get(t, "weights.w2x");
        if (!w2x || (w2x->is_string() && *w2x->value<std::string>() == "inverse_stiffness"))
            s.w2x = s.stiffness.inverse();
        else if (w2x->is_array())
            s.w2x = Eigen::Vector2d(pair(c, w2x, "weights.w2x")[0], pair(c, w2x, "weights.w2x")[1]).asDiagonal();
        else
            c.fail(w2x, "weights.w2x", "expected \"inverse_stiffness\" or [d_x, d_z]");
        const toml::node* w2f = get(t, "weights.w2f");
        if (!w2f || (w2f->is_string() && *w2f->value<std::string>() == "zero"))
            s.w2f.setZero();
        else if (w2f->is_array())
            s.w2f = Eigen::Vector2d(pair(c, w2f, "weights.w2f")[0], pair(c, w2f, "weights.w2f")[1]).asDiagonal();
        else
            c.fail(w2f, "weights.w2f", "expected \"zero\" or [d_x, d_z]");
        s.rho = req_num(c, t, "weights.rho");
        if (!(s.rho > 0)) c.fail(get(t, "weights.rho"), "weights.rho", "expected rho > 0 (D12 full rank)");
    }
    return d;
}

}  // namespace hc::sd
