// spec.cpp: TOML spec parsing with toml++; see spec.hpp for the schema and the error format.
#include "spec.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

namespace hc {

bool TransferFunction::is_zero() const {
    for (double c : num)
        if (c != 0.0) return false;
    return true;
}

namespace {

class Reader {
  public:
    Reader(const toml::table& root, std::string path) : root_(root), path_(std::move(path)) {}

    [[noreturn]] void fail(const toml::node* at, const std::string& key, const std::string& what) const {
        std::ostringstream m;
        m << path_ << ":" << (at ? at->source().begin.line : 1) << ": key '" << key << "': " << what;
        throw SpecError(m.str());
    }

    static std::string type_name(const toml::node& n) {
        switch (n.type()) {
            case toml::node_type::table: return "a table";
            case toml::node_type::array: return "an array";
            case toml::node_type::string: return "a string";
            case toml::node_type::integer: return "an integer";
            case toml::node_type::floating_point: return "a number";
            case toml::node_type::boolean: return "a boolean";
            default: return "a date/time";
        }
    }

    const toml::table* table(const std::string& name, bool required) const {
        const toml::node* n = root_.get(name);
        if (!n) {
            if (required) fail(nullptr, name, "missing table [" + name + "]");
            return nullptr;
        }
        if (!n->is_table()) fail(n, name, "expected a table, got " + type_name(*n));
        return n->as_table();
    }

    const toml::node* get(const toml::table* t, const std::string& tname, const std::string& key, bool required,
                          const std::string& expect) const {
        const std::string full = tname.empty() ? key : tname + "." + key;
        const toml::node* n = t ? t->get(key) : nullptr;
        if (!n && required) fail(t, full, "missing, expected " + expect);
        return n;
    }

    double number(const toml::node* n, const std::string& full) const {
        if (!n->is_number()) fail(n, full, "expected a number, got " + type_name(*n));
        const double v = n->value<double>().value();
        if (!std::isfinite(v)) fail(n, full, "expected a finite number, got " + std::to_string(v));
        return v;
    }

    std::vector<double> numbers(const toml::node* n, const std::string& full, int len) const {
        if (!n->is_array()) fail(n, full, "expected an array of numbers, got " + type_name(*n));
        const toml::array& a = *n->as_array();
        if (len >= 0 && static_cast<int>(a.size()) != len)
            fail(n, full, "expected " + std::to_string(len) + " entries (one per axis), got " + std::to_string(a.size()));
        std::vector<double> v;
        for (size_t i = 0; i < a.size(); ++i) v.push_back(number(a.get(i), full + "[" + std::to_string(i) + "]"));
        return v;
    }

    Mat matrix(const toml::node* n, const std::string& full, int dim) const {
        if (!n->is_array()) fail(n, full, "expected an array of " + std::to_string(dim) + " rows, got " + type_name(*n));
        const toml::array& a = *n->as_array();
        if (static_cast<int>(a.size()) != dim)
            fail(n, full, "expected " + std::to_string(dim) + " rows, got " + std::to_string(a.size()));
        Mat M(dim, dim);
        for (int i = 0; i < dim; ++i) {
            const std::vector<double> r = numbers(a.get(static_cast<size_t>(i)), full + "[" + std::to_string(i) + "]", dim);
            for (int j = 0; j < dim; ++j) M(i, j) = r[static_cast<size_t>(j)];
        }
        return M;
    }

    std::string string(const toml::node* n, const std::string& full) const {
        if (!n->is_string()) fail(n, full, "expected a string, got " + type_name(*n));
        return n->value<std::string>().value();
    }

    TransferFunction tf(const toml::node* n, const std::string& full) const {
        if (!n->is_table()) fail(n, full, "expected a table { num = [...], den = [...] }, got " + type_name(*n));
        const toml::table* t = n->as_table();
        TransferFunction f;
        const toml::node* nn = t->get("num");
        const toml::node* nd = t->get("den");
        if (!nn) fail(n, full + ".num", "missing, expected an array of numbers (descending powers of s)");
        if (!nd) fail(n, full + ".den", "missing, expected an array of numbers (descending powers of s)");
        f.num = numbers(nn, full + ".num", -1);
        f.den = numbers(nd, full + ".den", -1);
        if (f.num.empty()) fail(nn, full + ".num", "expected at least one coefficient");
        // Strip leading zeros of the denominator, check properness and stability.
        size_t i = 0;
        while (i < f.den.size() && f.den[i] == 0.0) ++i;
        if (i == f.den.size()) fail(nd, full + ".den", "expected a nonzero denominator");
        f.den.erase(f.den.begin(), f.den.begin() + static_cast<long>(i));
        if (f.is_zero()) return f;
        size_t j = 0;
        while (j < f.num.size() && f.num[j] == 0.0) ++j;
        const size_t num_deg = f.num.size() - j - 1, den_deg = f.den.size() - 1;
        if (num_deg > den_deg)
            fail(n, full, "expected a proper transfer function (numerator degree <= denominator degree), got degrees " +
                              std::to_string(num_deg) + " > " + std::to_string(den_deg));
        if (den_deg > 0) {
            Mat Cm = Mat::Zero(static_cast<long>(den_deg), static_cast<long>(den_deg));
            for (size_t k = 0; k < den_deg; ++k) Cm(0, static_cast<long>(k)) = -f.den[k + 1] / f.den[0];
            for (size_t k = 1; k < den_deg; ++k) Cm(static_cast<long>(k), static_cast<long>(k - 1)) = 1.0;
            Eigen::EigenSolver<Mat> es(Cm, false);
            for (long k = 0; k < es.eigenvalues().size(); ++k) {
                const cplx r = es.eigenvalues()(k);
                if (!(r.real() < 0.0)) {
                    std::ostringstream m;
                    m << "expected a stable weight (all denominator roots in the open left half plane, paper sec IV), "
                         "got a root at "
                      << r.real() << (r.imag() >= 0 ? "+" : "") << r.imag() << "i";
                    fail(nd, full + ".den", m.str());
                }
            }
        }
        return f;
    }

    std::vector<TransferFunction> diag_tfs(const toml::node* n, const std::string& full, int dim) const {
        if (!n->is_array()) fail(n, full, "expected an array of " + std::to_string(dim) + " transfer functions, got " + type_name(*n));
        const toml::array& a = *n->as_array();
        if (static_cast<int>(a.size()) != dim)
            fail(n, full, "expected " + std::to_string(dim) + " entries (one per axis), got " + std::to_string(a.size()));
        std::vector<TransferFunction> v;
        for (size_t i = 0; i < a.size(); ++i) v.push_back(tf(a.get(i), full + "[" + std::to_string(i) + "]"));
        return v;
    }

    void positive(const std::vector<double>& v, const toml::node* n, const std::string& full, bool strict) const {
        for (size_t i = 0; i < v.size(); ++i)
            if (strict ? !(v[i] > 0.0) : !(v[i] >= 0.0))
                fail(n, full + "[" + std::to_string(i) + "]",
                     std::string("expected ") + (strict ? "> 0" : ">= 0") + ", got " + std::to_string(v[i]));
    }

  private:
    const toml::table& root_;
    std::string path_;
};

Spec parse_root(const toml::table& root, const std::string& path) {
    Reader r(root, path);
    Spec s;
    s.path = path;
    const toml::node* nn = r.get(&root, "", "name", true, "a string");
    s.name = r.string(nn, "name");
    if (s.name.empty()) r.fail(nn, "name", "expected a non-empty name of letters, digits, '_' or '-'");
    for (char c : s.name)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
            r.fail(nn, "name", "expected letters, digits, '_' or '-' only (it names a folder), got \"" + s.name + "\"");

    const toml::table* env = r.table("environment", true);
    const toml::node* nk = r.get(env, "environment", "stiffness_n_per_m", true, "an array of numbers, one per axis");
    s.stiffness_n_per_m = r.numbers(nk, "environment.stiffness_n_per_m", -1);
    s.n = static_cast<int>(s.stiffness_n_per_m.size());
    if (s.n < 1) r.fail(nk, "environment.stiffness_n_per_m", "expected at least one axis, got 0 entries");
    r.positive(s.stiffness_n_per_m, nk, "environment.stiffness_n_per_m", true);
    const std::string per_axis = "an array of " + std::to_string(s.n) + " numbers";
    const toml::node* nm = r.get(env, "environment", "mass_kg", true, per_axis);
    s.mass_kg = r.numbers(nm, "environment.mass_kg", s.n);
    r.positive(s.mass_kg, nm, "environment.mass_kg", false);
    const toml::node* nc = r.get(env, "environment", "damping_ns_per_m", true, per_axis);
    s.damping_ns_per_m = r.numbers(nc, "environment.damping_ns_per_m", s.n);
    r.positive(s.damping_ns_per_m, nc, "environment.damping_ns_per_m", false);

    const toml::table* tg = r.table("target", true);
    const toml::node* nkv = r.get(tg, "target", "kv", true, per_axis);
    s.kv = r.numbers(nkv, "target.kv", s.n);
    r.positive(s.kv, nkv, "target.kv", true);
    const toml::node* nkp = r.get(tg, "target", "kp", true, per_axis);
    s.kp = r.numbers(nkp, "target.kp", s.n);
    r.positive(s.kp, nkp, "target.kp", true);

    const toml::table* arm = r.table("arm", true);
    const std::string sq = "a " + std::to_string(s.n) + "x" + std::to_string(s.n) + " array of arrays";
    const toml::node* nj = r.get(arm, "arm", "jacobian", true, sq);
    s.jacobian = r.matrix(nj, "arm.jacobian", s.n);
    if (std::abs(s.jacobian.determinant()) < 1e-9 * std::pow(std::max(1e-300, s.jacobian.norm()), s.n))
        r.fail(nj, "arm.jacobian", "expected a nonsingular Jacobian (the design configuration is singular)");
    const toml::node* nl = r.get(arm, "arm", "lambda", true, sq);
    s.lambda = r.matrix(nl, "arm.lambda", s.n);
    {
        if ((s.lambda - s.lambda.transpose()).norm() > 1e-3 * s.lambda.norm())
            r.fail(nl, "arm.lambda", "expected a symmetric matrix (Lambda = J^-T M J^-1, eq 20)");
        Eigen::SelfAdjointEigenSolver<Mat> es(0.5 * (s.lambda + s.lambda.transpose()));
        if (!(es.eigenvalues().minCoeff() > 0.0))
            r.fail(nl, "arm.lambda", "expected a positive definite matrix (Lambda = J^-T M J^-1, eq 20)");
    }

    const toml::table* w = r.table("weights", true);
    const std::string tfs = "an array of " + std::to_string(s.n) + " tables { num = [...], den = [...] }";
    s.w1x = r.diag_tfs(r.get(w, "weights", "w1x", true, tfs), "weights.w1x", s.n);
    s.w1f = r.diag_tfs(r.get(w, "weights", "w1f", true, tfs), "weights.w1f", s.n);
    const toml::node* n2x = r.get(w, "weights", "w2x", true, "\"inverse_stiffness\"");
    s.w2x = r.string(n2x, "weights.w2x");
    if (s.w2x != "inverse_stiffness")
        r.fail(n2x, "weights.w2x", "expected \"inverse_stiffness\" (eq 27: W2x = E^-1), got \"" + s.w2x + "\"");
    const toml::node* n2f = r.get(w, "weights", "w2f", true, "\"zero\"");
    s.w2f = r.string(n2f, "weights.w2f");
    if (s.w2f != "zero")
        r.fail(n2f, "weights.w2f",
               "expected \"zero\" (eq 27; with W2f != 0 eq 21 has the repeated block Q2n = diag(Q, Q), which is not a "
               "standard problem), got \"" + s.w2f + "\"");
    const toml::node* nr = r.get(w, "weights", "rho", true, "a number > 0");
    s.rho = r.number(nr, "weights.rho");
    if (!(s.rho > 0.0)) r.fail(nr, "weights.rho", "expected > 0 (eq 28; rho = 0 makes D12 rank deficient), got " + std::to_string(s.rho));

    if (const toml::table* sy = r.table("synthesis", false)) {
        if (const toml::node* n = r.get(sy, "synthesis", "gamma_rel_tol", false, "")) {
            s.gamma_rel_tol = r.number(n, "synthesis.gamma_rel_tol");
            if (!(s.gamma_rel_tol > 0.0 && s.gamma_rel_tol <= 0.1))
                r.fail(n, "synthesis.gamma_rel_tol", "expected a number in (0, 0.1], got " + std::to_string(s.gamma_rel_tol));
        }
        if (const toml::node* n = r.get(sy, "synthesis", "backoff", false, "")) {
            s.backoff = r.number(n, "synthesis.backoff");
            if (!(s.backoff >= 0.0 && s.backoff < 1.0))
                r.fail(n, "synthesis.backoff", "expected a number in [0, 1), got " + std::to_string(s.backoff));
        }
    }
    s.implementation.tau_max_nm.assign(static_cast<size_t>(s.n), 150.0);
    if (const toml::table* im = r.table("implementation", false)) {
        s.implementation.present = true;
        if (const toml::node* n = r.get(im, "implementation", "ts_s", false, "")) {
            s.implementation.ts_s = r.number(n, "implementation.ts_s");
            if (!(s.implementation.ts_s > 0.0)) r.fail(n, "implementation.ts_s", "expected > 0, got " + std::to_string(s.implementation.ts_s));
        }
        auto integer = [&](const char* key, int& out) {
            const std::string full = std::string("implementation.") + key;
            if (const toml::node* n = r.get(im, "implementation", key, false, "")) {
                if (!n->is_integer()) r.fail(n, full, "expected an integer >= 0, got " + Reader::type_name(*n));
                const int64_t v = n->value<int64_t>().value();
                if (v < 0 || v > 1000) r.fail(n, full, "expected an integer in [0, 1000], got " + std::to_string(v));
                out = static_cast<int>(v);
            }
        };
        integer("delay_steps", s.implementation.delay_steps);
        // order: an integer >= 0 or "auto" (= 0, chosen by reduction_tol), as the emit stage writes it.
        if (const toml::node* n = r.get(im, "implementation", "order", false, "")) {
            if (n->is_string()) {
                if (r.string(n, "implementation.order") != "auto")
                    r.fail(n, "implementation.order", "expected an integer >= 0 or \"auto\", got \"" + r.string(n, "implementation.order") + "\"");
            } else {
                integer("order", s.implementation.order);
            }
        }
        if (const toml::node* n = r.get(im, "implementation", "reduction_tol", false, "")) {
            s.implementation.reduction_tol = r.number(n, "implementation.reduction_tol");
            if (!(s.implementation.reduction_tol >= 0.0))
                r.fail(n, "implementation.reduction_tol", "expected >= 0, got " + std::to_string(s.implementation.reduction_tol));
        }
        if (const toml::node* n = r.get(im, "implementation", "tau_max_nm", false, "")) {
            s.implementation.tau_max_nm = r.numbers(n, "implementation.tau_max_nm", s.n);
            r.positive(s.implementation.tau_max_nm, n, "implementation.tau_max_nm", true);
        }
    }
    return s;
}

}  // namespace

Spec parse_spec_text(const std::string& text, const std::string& path) {
    toml::table root;
    try {
        root = toml::parse(text, path);
    } catch (const toml::parse_error& e) {
        std::ostringstream m;
        m << path << ":" << e.source().begin.line << ": TOML syntax error: " << e.description();
        throw SpecError(m.str());
    }
    return parse_root(root, path);
}

Spec parse_spec(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw SpecError(path + ":0: cannot open the spec file");
    std::ostringstream ss;
    ss << f.rdbuf();
    return parse_spec_text(ss.str(), path);
}

}  // namespace hc
