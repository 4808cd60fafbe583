// emit.cpp: see emit.hpp.
#include "codegen/emit/emit.hpp"
#include "codegen/lib/spawn.hpp"
#include "codegen/synth/spec.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hc::emit {

namespace {

[[noreturn]] void fail(const std::string& what) {
    throw std::runtime_error("codegen/emit/emit.cpp: " + what);
}

std::string upper(const std::string& s) {
    std::string u = s;
    for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return u;
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

// One matrix as a row-major float array, one row per line with a comment.
void array_text(std::ostringstream& o, const std::string& ident, const std::string& size_expr,
                const MatrixXd& m, const std::string& what) {
    o << "/* " << what << ", " << m.rows() << " x " << m.cols() << ", row-major */\n";
    o << "static const float " << ident << "[" << size_expr << "] = {\n";
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        o << "   ";
        for (Eigen::Index c = 0; c < m.cols(); ++c) o << " " << c_float(static_cast<float>(m(r, c))) << ",";
        o << "  /* row " << r << " */\n";
    }
    o << "};\n";
}

// The golden banner's description of golden_input for m axes.
std::string golden_inputs_text(int m) {
    if (m == 2)
        return " * Inputs: e = f_s - f_d (N) per step: a step of (2, -10) N for 1000 steps, then a linear\n"
               " * chirp from 0.5 Hz to 0.4/ts Hz (5 N on x, 8 N on z) for 2000 steps, from zero state.\n";
    return " * Inputs: e = f_s - f_d (N) per step, " + std::to_string(m) + " axes: a step of 2 N on every axis but the last\n"
           " * and -10 N on the last for 1000 steps, then a linear chirp from 0.5 Hz to 0.4/ts Hz (5 N sine on\n"
           " * every axis but the last, 8 N cosine on the last) for 2000 steps, from zero state.\n";
}

}  // namespace

std::string read_file(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) fail(path + ": cannot open for reading");
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

void write_file(const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (!f) fail(path + ": cannot open for writing");
    f << text;
    f.close();
    if (!f) fail(path + ": write failed");
}

void check_name(const std::string& name) {
    bool ok = !name.empty() && (std::islower(static_cast<unsigned char>(name[0])) || name[0] == '_');
    for (char c : name)
        ok = ok && (std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_');
    if (!ok) fail("design name '" + name + "' is not a lower-case C identifier ([a-z_][a-z0-9_]*)");
}

std::string c_float(float v) {
    if (!std::isfinite(v)) fail("non-finite coefficient");
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
    std::string s = buf;
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s + "f";
}

Coeffs round_to_float(const StateSpace& h, const MatrixXd& l) {
    const Eigen::Index axes = h.nu();
    if (axes < 1 || axes > 6 || h.ny() != axes)
        fail("compensator must be m x m with 1 <= m <= 6, got " + std::to_string(h.ny()) + " x " + std::to_string(axes));
    if (l.rows() != h.nx() || (h.nx() > 0 && l.cols() != axes)) fail("anti-windup gain L must be nx x " + std::to_string(axes));
    auto rf = [](const MatrixXd& m) { return m.cast<float>().cast<double>().eval(); };
    Coeffs c;
    c.h.ts = static_cast<double>(static_cast<float>(h.ts));
    if (h.nx() == 0) {  // one inert state: A = 0, B = 0, C = 0, L = 0
        c.h.A = MatrixXd::Zero(1, 1);
        c.h.B = MatrixXd::Zero(1, axes);
        c.h.C = MatrixXd::Zero(axes, 1);
        c.h.D = rf(h.D);
        c.l = MatrixXd::Zero(1, axes);
        return c;
    }
    c.h.A = rf(h.A);
    c.h.B = rf(h.B);
    c.h.C = rf(h.C);
    c.h.D = rf(h.D);
    c.l = rf(l);
    for (const MatrixXd* m : {&c.h.A, &c.h.B, &c.h.C, &c.h.D, &c.l})
        if (!m->allFinite()) fail("coefficient not representable as a finite float32");
    return c;
}

void write_compensator(const std::string& dir, const DesignData& d) {
    check_name(d.name);
    const Coeffs& k = d.coeffs;
    const std::string N = upper(d.name), n = d.name;
    const int nx = static_cast<int>(k.h.nx()), m = static_cast<int>(k.h.nu());
    if (static_cast<int>(d.kp.size()) != m || static_cast<int>(d.kv.size()) != m || static_cast<int>(d.tau_max_nm.size()) != m)
        fail("kp, kv and tau_max_nm must have one entry per axis (" + std::to_string(m) + ")");
    if (nx < 1 || nx > kMaxCompensatorOrder)
        fail("compensator order " + std::to_string(nx) + " outside 1.." + std::to_string(kMaxCompensatorOrder) + " (HC_COMP_MAX_NX)");
    std::ostringstream ban;
    ban << " * GENERATED by " << d.tool << " " << d.version << " (codegen/emit). Do not edit: `make gen` rebuilds it.\n"
        << " * spec:   " << printable(d.spec_path) << "\n"
        << " * sha256: " << d.spec_sha256 << "\n";
    for (const auto& b : d.banner) ban << " * " << b << "\n";
    std::ostringstream h;
    h << "/* compensator.h: data of the force compensator H for design " << n << ".\n" << ban.str()
      << " *\n * Executor contract (firmware/core/hc_design.h): e = f_s - f_d (N), y = C x + D e (m/s^2),\n"
      << " * x <- A x + B e + L (y_applied - y); u = J^-1 [xdd_d + Kv xd_e + Kp x_e - y - Jdot qdot] (eq 4).\n */\n"
      << "#ifndef " << N << "_COMPENSATOR_H\n#define " << N << "_COMPENSATOR_H\n\n"
      << "#include \"hc_design.h\"\n\n"
      << "#if HC_DESIGN_ABI != " << kAbi << "\n#error \"" << n << " compensator.h was generated for HC_DESIGN_ABI "
      << kAbi << ": regenerate it with make gen\"\n#endif\n\n"
      << "#define " << N << "_AXES " << m << "  /* task axes = compensator inputs = outputs = joints */\n"
      << "#define " << N << "_NX " << nx << "\n"
      << "#define " << N << "_NU " << m << "\n#define " << N << "_NY " << m << "\n"
      << "#define " << N << "_TS_S " << c_float(static_cast<float>(k.h.ts)) << "\n"
      << "#define " << N << "_DELAY_STEPS " << d.delay_steps << "\n\n"
      << "extern const hc_design " << n << "_design;\n\n#endif\n";
    std::ostringstream c;
    c << "/* compensator.c: coefficients of the force compensator H for design " << n << ".\n" << ban.str() << " */\n"
      << "#include \"compensator.h\"\n\n"
      << "#if " << N << "_AXES != HC_AXES\n#error \"design " << n << " has " << m << " task axes (" << N
      << "_AXES) but the firmware core is built for HC_AXES (firmware/core/hc_design.h): a design runs only on a core of its "
      << "own axis count\"\n#endif\n\n";
    const std::string ax = N + "_AXES";
    array_text(c, n + "_a", N + "_NX * " + N + "_NX", k.h.A, "A");
    array_text(c, n + "_b", N + "_NX * " + ax, k.h.B, "B");
    array_text(c, n + "_c", ax + " * " + N + "_NX", k.h.C, "C");
    array_text(c, n + "_d", ax + " * " + ax, k.h.D, "D");
    array_text(c, n + "_l", N + "_NX * " + ax, k.l, "L (anti-windup, back-calculation)");
    auto pair = [](const std::vector<double>& v) {
        std::string t = "{";
        for (size_t i = 0; i < v.size(); ++i) t += (i ? ", " : "") + c_float(static_cast<float>(v[i]));
        return t + "}";
    };
    c << "\nconst hc_design " << n << "_design = {\n"
      << "    .abi = HC_DESIGN_ABI,\n"
      << "    .name = \"" << n << "\",\n"
      << "    .ts_s = " << N << "_TS_S,\n"
      << "    .delay_steps = " << N << "_DELAY_STEPS,\n"
      << "    .nx = " << N << "_NX,\n"
      << "    .a = " << n << "_a,\n    .b = " << n << "_b,\n    .c = " << n << "_c,\n"
      << "    .d = " << n << "_d,\n    .l = " << n << "_l,\n"
      << "    .kp_per_s2 = " << pair(d.kp) << ",\n"
      << "    .kv_per_s = " << pair(d.kv) << ",\n"
      << "    .tau_max_nm = " << pair(d.tau_max_nm) << ",\n"
      << "    .stiffness_max_n_per_m = " << c_float(static_cast<float>(d.stiffness_max_n_per_m)) << ",\n};\n";
    write_file(dir + "/compensator.h", h.str());
    write_file(dir + "/compensator.c", c.str());
}

Coeffs read_compensator(const std::string& c_path, const std::string& name) {
    const std::string text = read_file(c_path);
    auto array = [&](const std::string& suffix) {
        const std::string key = "static const float " + name + "_" + suffix + "[";
        const size_t at = text.find(key);
        if (at == std::string::npos) fail(c_path + ": array " + name + "_" + suffix + " not found");
        const size_t open = text.find('{', at), close = text.find("};", at);
        if (open == std::string::npos || close == std::string::npos) fail(c_path + ": array " + suffix + " not closed");
        std::vector<double> v;
        std::string body = text.substr(open + 1, close - open - 1);
        // drop comments
        for (size_t p; (p = body.find("/*")) != std::string::npos;) {
            const size_t q = body.find("*/", p);
            body.erase(p, q == std::string::npos ? std::string::npos : q + 2 - p);
        }
        std::istringstream in(body);
        std::string tok;
        while (std::getline(in, tok, ',')) {
            size_t b = tok.find_first_not_of(" \t\n");
            if (b == std::string::npos) continue;
            tok = tok.substr(b, tok.find_last_not_of(" \t\n") - b + 1);
            if (tok.empty() || tok.back() != 'f') fail(c_path + ": " + suffix + ": '" + tok + "' is not a float literal");
            char* end = nullptr;
            const float f = std::strtof(tok.c_str(), &end);
            if (end != tok.c_str() + tok.size() - 1) fail(c_path + ": " + suffix + ": cannot parse '" + tok + "'");
            v.push_back(static_cast<double>(f));
        }
        return v;
    };
    auto macro = [&](const std::string& m) {
        const std::string h = read_file(c_path.substr(0, c_path.size() - 1) + "h");
        const std::string key = "#define " + upper(name) + "_" + m + " ";
        const size_t at = h.find(key);
        if (at == std::string::npos) fail(c_path + ": macro " + key + "missing in compensator.h");
        return std::strtod(h.c_str() + at + key.size(), nullptr);
    };
    const int nx = static_cast<int>(macro("NX")), axes = static_cast<int>(macro("AXES"));
    if (axes < 1 || axes > 6) fail(c_path + ": " + upper(name) + "_AXES = " + std::to_string(axes) + " outside 1..6");
    const double ts = static_cast<double>(static_cast<float>(macro("TS_S")));
    auto mat = [&](const std::vector<double>& v, int r, int c, const char* what) {
        if (static_cast<int>(v.size()) != r * c) fail(c_path + ": array " + what + " has " + std::to_string(v.size()) + " numbers, expected " + std::to_string(r * c));
        MatrixXd m(r, c);
        for (int i = 0; i < r; ++i)
            for (int j = 0; j < c; ++j) m(i, j) = v[i * c + j];
        return m;
    };
    Coeffs k;
    k.h.ts = ts;
    k.h.A = mat(array("a"), nx, nx, "a");
    k.h.B = mat(array("b"), nx, axes, "b");
    k.h.C = mat(array("c"), axes, nx, "c");
    k.h.D = mat(array("d"), axes, axes, "d");
    k.l = mat(array("l"), nx, axes, "l");
    return k;
}

MatrixXd golden_input(double ts, int axes, int n_step, int n_chirp) {
    if (axes < 1 || axes > 6) fail("golden_input: axes must be in 1..6");
    // per axis: the last one like the paper's z (step -10 N, chirp 8 cos), the others like its x
    // (step 2 N, chirp 5 sin)
    const int last = axes - 1;
    MatrixXd u(axes, n_step + n_chirp);
    for (int k = 0; k < n_step; ++k)
        for (int i = 0; i < axes; ++i) u(i, k) = i == last ? -10.0 : 2.0;  // a force-error step, N
    // linear chirp from 0.5 Hz to 0.4 / ts Hz, 5 N amplitude (x) and 8 N (z, phase shifted)
    const double f0 = 0.5, f1 = 0.4 / ts, dur = n_chirp * ts;
    for (int k = 0; k < n_chirp; ++k) {
        const double t = k * ts;
        const double ph = 2 * M_PI * (f0 * t + 0.5 * (f1 - f0) / dur * t * t);
        for (int i = 0; i < axes; ++i) u(i, n_step + k) = i == last ? 8.0 * std::cos(ph) : 5.0 * std::sin(ph);
    }
    return u.cast<float>().cast<double>();  // the inputs are float32 in the firmware
}

MatrixXd convolution_response(const StateSpace& h, const MatrixXd& u) {
    const int n = static_cast<int>(u.cols());
    const Eigen::Index ny = h.ny(), nu = h.nu();
    // Markov parameters h_0 = D, h_j = C A^(j-1) B, column-major, one ny x nu block per j
    std::vector<double> mk(static_cast<size_t>(n * ny * nu));
    MatrixXd ab = h.B;
    for (int j = 0; j < n; ++j) {
        const MatrixXd m = j == 0 ? h.D : MatrixXd(h.C * ab);
        if (j > 0) ab = h.A * ab;
        std::copy(m.data(), m.data() + ny * nu, mk.begin() + static_cast<long>(j * ny * nu));
    }
    // y_k = sum_{j=0..k} h_j u_{k-j}. Each term h_j u_{k-j} is summed over its columns first and
    // then added to y_k, j ascending: the order Eigen's y.col(k) += mk[j] * u.col(k - j) uses,
    // so the result is bit-identical to that form (measured on the three specs' golden files),
    // with plain loops instead of a dynamic-size product per term (about 7x faster).
    MatrixXd y = MatrixXd::Zero(ny, n);
    const double* ud = u.data();
    if (ny == 2 && nu == 2) {  // the compensator's case, unrolled
        for (int k = 0; k < n; ++k) {
            double y0 = 0, y1 = 0;
            const double* m = mk.data();
            const double* uc = ud + 2L * k;
            for (int j = 0; j <= k; ++j, m += 4, uc -= 2) {
                y0 += m[0] * uc[0] + m[2] * uc[1];
                y1 += m[1] * uc[0] + m[3] * uc[1];
            }
            y(0, k) = y0;
            y(1, k) = y1;
        }
        return y;
    }
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j <= k; ++j) {
            const double* m = &mk[static_cast<size_t>(j * ny * nu)];
            const double* uc = ud + static_cast<long>(k - j) * nu;
            for (Eigen::Index i = 0; i < ny; ++i) {
                double t = 0;
                for (Eigen::Index l = 0; l < nu; ++l) t += m[i + l * ny] * uc[l];
                y(i, k) += t;
            }
        }
    }
    return y;
}

MatrixXd float32_recursion(const Coeffs& c, const MatrixXd& u) {
    const Eigen::MatrixXf A = c.h.A.cast<float>(), B = c.h.B.cast<float>(), C = c.h.C.cast<float>(), D = c.h.D.cast<float>();
    const int nx = static_cast<int>(A.rows()), m = static_cast<int>(D.cols()), ny = static_cast<int>(D.rows());
    if (u.rows() != m) fail("float32_recursion: input has " + std::to_string(u.rows()) + " rows, H has " + std::to_string(m) + " inputs");
    std::vector<float> x(nx, 0.0f), xn(nx), e(m);
    MatrixXd y(ny, u.cols());
    // the input term of row i: sum over inputs in index order, then added (the executor's order)
    auto input_term = [&](const Eigen::MatrixXf& M, int i) {
        float t = M(i, 0) * e[0];
        for (int l = 1; l < m; ++l) t += M(i, l) * e[l];
        return t;
    };
    for (Eigen::Index k = 0; k < u.cols(); ++k) {
        for (int l = 0; l < m; ++l) e[l] = static_cast<float>(u(l, k));
        for (int i = 0; i < ny; ++i) {
            float s = 0.0f;
            for (int j = 0; j < nx; ++j) s += C(i, j) * x[j];
            s += input_term(D, i);
            y(i, k) = static_cast<double>(s);
        }
        for (int i = 0; i < nx; ++i) {
            float s = 0.0f;
            for (int j = 0; j < nx; ++j) s += A(i, j) * x[j];
            s += input_term(B, i);
            xn[i] = s;
        }
        x = xn;
    }
    return y;
}

GoldenStats golden_stats(const Coeffs& c, const MatrixXd& u, const MatrixXd& y) {
    const MatrixXd y32 = float32_recursion(c, u);
    GoldenStats g;
    g.n = static_cast<int>(u.cols());
    const double peak = y.cwiseAbs().maxCoeff();
    const double err = (y32 - y).cwiseAbs().maxCoeff();
    g.rel_err = peak > 0 ? err / peak : err;
    const double es = (y32 - y).squaredNorm(), ss = y.squaredNorm();
    g.snr_db = es > 0 ? 10 * std::log10(ss / es) : 200.0;
    // recommended: ten times the measured error (float32 recursions of other operation orders,
    // e.g. fused multiply-add on the Cortex-M4F, differ by a few ulps per step), at least 1e-6
    g.tol_rel = std::max(10 * g.rel_err, 1e-6);
    g.tol_snr_db = std::min(g.snr_db - 20.0, 120.0);
    return g;
}

GoldenStats write_golden(const std::string& dir, const DesignData& d) {
    check_name(d.name);
    const std::string N = upper(d.name), n = d.name;
    const int m = static_cast<int>(d.coeffs.h.nu());
    const MatrixXd u = golden_input(d.coeffs.h.ts, m);
    const MatrixXd y = convolution_response(d.coeffs.h, u);
    const GoldenStats g = golden_stats(d.coeffs, u, y);
    std::ostringstream ban;
    ban << " * GENERATED by " << d.tool << " " << d.version << " (codegen/emit). Do not edit: `make gen` rebuilds it.\n"
        << " * spec:   " << printable(d.spec_path) << "\n * sha256: " << d.spec_sha256 << "\n"
        << golden_inputs_text(m)
        << " * Outputs: y = H e (m/s^2) of the emitted float coefficients taken as exact, computed in\n"
        << " * double precision by impulse-response convolution (Markov parameters), not by the recursion;\n"
        << " * no saturation, so L plays no part.\n"
        << " * Measured float32 recursion (y = C x + D e; x = A x + B e, sums in index order) against these:\n"
        << " *   max |error| / max |y| = " << fmt("%.3g", g.rel_err) << ", SNR = " << fmt("%.1f", g.snr_db) << " dB.\n"
        << " * Recommended comparison tolerance: max |error| / max |y| <= " << fmt("%.3g", g.tol_rel)
        << " and SNR >= " << fmt("%.1f", g.tol_snr_db) << " dB.\n";
    std::ostringstream h;
    h << "/* compensator_golden.h: golden vectors of design " << n << ".\n" << ban.str() << " */\n"
      << "#ifndef " << N << "_COMPENSATOR_GOLDEN_H\n#define " << N << "_COMPENSATOR_GOLDEN_H\n\n"
      << "#define " << N << "_GOLDEN_N " << g.n << "\n"
      << "#define " << N << "_GOLDEN_TOL_REL " << fmt("%.3g", g.tol_rel) << "\n"
      << "#define " << N << "_GOLDEN_TOL_SNR_DB " << fmt("%.1f", g.tol_snr_db) << "\n\n"
      << "extern const float " << n << "_golden_in[" << N << "_GOLDEN_N][" << m << "];\n"
      << "extern const double " << n << "_golden_out[" << N << "_GOLDEN_N][" << m << "];\n\n#endif\n";
    std::ostringstream c;
    c << "/* compensator_golden.c: golden vectors of design " << n << " (see the header). */\n"
      << "#include \"compensator_golden.h\"\n\n"
      << "const float " << n << "_golden_in[" << N << "_GOLDEN_N][" << m << "] = {\n";
    for (int k = 0; k < g.n; ++k) {
        c << "    {";
        for (int i = 0; i < m; ++i) c << (i ? ", " : "") << c_float(static_cast<float>(u(i, k)));
        c << "},\n";
    }
    c << "};\n\nconst double " << n << "_golden_out[" << N << "_GOLDEN_N][" << m << "] = {\n";
    for (int k = 0; k < g.n; ++k) {
        c << "    {";
        for (int i = 0; i < m; ++i) c << (i ? ", " : "") << fmt("%.17g", y(i, k));
        c << "},\n";
    }
    c << "};\n";
    write_file(dir + "/compensator_golden.h", h.str());
    write_file(dir + "/compensator_golden.c", c.str());
    return g;
}

void write_sampled_dc(const std::string& dir, const std::string& name, const DcSens& s) {
    const Eigen::Index m = s.sff.rows();
    auto mat = [](const Eigen::MatrixXd& x) {  // row-major: one inner array per row
        std::string t = "[";
        for (Eigen::Index r = 0; r < x.rows(); ++r) {
            t += r ? ", [" : "[";
            for (Eigen::Index c = 0; c < x.cols(); ++c) t += (c ? ", " : "") + fmt("%.17g", x(r, c));
            t += "]";
        }
        return t + "]";
    };
    for (const auto* x : {&s.sff, &s.sfx, &s.sxx, &s.sxf})
        if (x->rows() != m || x->cols() != m) fail("sampled_dc: sensitivities must all be m x m");
    if (static_cast<Eigen::Index>(s.axis_names.size()) != m || s.step_axis < 0 || s.step_axis >= m)
        fail("sampled_dc: one axis name per axis and a step axis among them");
    for (const auto* x : {&s.sff, &s.sfx, &s.sxx, &s.sxf})
        if (!x->allFinite()) fail("sampled_dc: non-finite sensitivity (unstable loop?)");
    std::string names;
    for (size_t i = 0; i < s.axis_names.size(); ++i) names += (i ? ", " : "") + s.axis_names[i];
    std::ostringstream o;
    o << "# sampled_dc.toml: DC sensitivities (z = 1) of the sampled loop with the emitted compensator of\n"
      << "# design " << name << ", computed from the float32 coefficients as emitted. GENERATED by hinfgen.\n"
      << "# Prediction (eq 8): f_e = f_d - f_s = sfx (x_d - x_o) + sff (f_d - f_o);\n"
      << "#                    x_e = x_d - x   = sxx (x_d - x_o) + sxf (f_d - f_o).\n"
      << "# Units: sff, sxx 1; sfx N/m; sxf m/N. Rows/columns: axes " << names << ".\n"
      << "name = \"" << name << "\"\n"
      << "ts_s = " << fmt("%.17g", s.ts_s) << "\n"
      << "delay_steps = " << s.delay_steps << "\n"
      << "sff = " << mat(s.sff) << "\n"
      << "sfx = " << mat(s.sfx) << "\n"
      << "sxx = " << mat(s.sxx) << "\n"
      << "sxf = " << mat(s.sxf) << "\n"
      << "sff22_dc_emitted = " << fmt("%.17g", s.sff(s.step_axis, s.step_axis)) << "\n"
      << "sxx11_dc_emitted = " << fmt("%.17g", s.sxx(0, 0)) << "\n";
    write_file(dir + "/sampled_dc.toml", o.str());
}

}  // namespace hc::emit
