// dsys.cpp: see dsys.hpp.
#include "codegen/sampled/dsys.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <unsupported/Eigen/KroneckerProduct>

namespace hc::sd {

namespace {

[[noreturn]] void fail(const char* where, const std::string& what) {
    throw std::runtime_error(std::string("codegen/sampled/dsys.cpp: ") + where + ": " + what);
}

void check_shapes(const StateSpace& g, const char* where) {
    if (g.A.rows() != g.A.cols() || g.B.rows() != g.A.rows() || g.C.cols() != g.A.rows() ||
        g.D.rows() != g.C.rows() || g.D.cols() != g.B.cols())
        fail(where, "inconsistent state-space dimensions");
}

// Bilinear change of variable with gain k between s-like and z-like planes.
// forward (c -> d): s = k (z - 1)/(z + 1).
StateSpace bilinear_forward(const StateSpace& c, double k, double ts) {
    const auto n = c.nx();
    StateSpace d;
    d.ts = ts;
    if (n == 0) {
        d.A = MatrixXd::Zero(0, 0);
        d.B = MatrixXd::Zero(0, c.nu());
        d.C = MatrixXd::Zero(c.ny(), 0);
        d.D = c.D;
        return d;
    }
    const MatrixXd I = MatrixXd::Identity(n, n);
    Eigen::PartialPivLU<MatrixXd> lu(k * I - c.A);
    if (std::abs(lu.determinant()) == 0.0 || !std::isfinite(lu.determinant()))
        fail("bilinear", "pole at s = k: kI - A is singular");
    const MatrixXd inv = lu.inverse();
    const double r = std::sqrt(2.0 * k);
    d.A = inv * (k * I + c.A);
    d.B = r * inv * c.B;
    d.C = r * c.C * inv;
    d.D = c.D + c.C * inv * c.B;
    return d;
}

// inverse (d -> c): s = k (z - 1)/(z + 1)  <=>  z = (k + s)/(k - s).
StateSpace bilinear_inverse(const StateSpace& d, double k) {
    const auto n = d.nx();
    StateSpace c;
    c.ts = 0.0;
    if (n == 0) {
        c.A = MatrixXd::Zero(0, 0);
        c.B = MatrixXd::Zero(0, d.nu());
        c.C = MatrixXd::Zero(d.ny(), 0);
        c.D = d.D;
        return c;
    }
    const MatrixXd I = MatrixXd::Identity(n, n);
    Eigen::PartialPivLU<MatrixXd> lu(d.A + I);
    if (std::abs(lu.determinant()) < 1e-300)
        fail("from discrete", "pole at z = -1: A + I is singular");
    const MatrixXd inv = lu.inverse();
    const double r = std::sqrt(2.0 * k);
    c.A = k * inv * (d.A - I);
    c.B = r * inv * d.B;
    c.C = r * d.C * inv;
    c.D = d.D - d.C * inv * d.B;
    return c;
}

double sigma_max_at(const StateSpace& g, double theta) {
    const MatrixXcd h = eval(g, std::polar(1.0, theta));
    if (h.size() == 0) return 0.0;
    Eigen::JacobiSVD<MatrixXcd> svd(h);
    return svd.singularValues()(0);
}

}  // namespace

StateSpace tf_to_ss(const std::vector<double>& num_in, const std::vector<double>& den_in) {
    auto strip = [](std::vector<double> v) {
        while (v.size() > 1 && v.front() == 0.0) v.erase(v.begin());
        return v;
    };
    std::vector<double> num = strip(num_in), den = strip(den_in);
    if (den.empty() || (den.size() == 1 && den[0] == 0.0)) fail("tf_to_ss", "zero denominator");
    if (num.empty()) num = {0.0};
    if (num.size() > den.size()) fail("tf_to_ss", "improper transfer function (num degree > den degree)");
    const double a0 = den[0];
    for (double& v : den) v /= a0;
    for (double& v : num) v /= a0;
    const int n = static_cast<int>(den.size()) - 1;
    std::vector<double> b(n + 1, 0.0);  // num padded to degree n
    std::copy(num.begin(), num.end(), b.begin() + (n + 1 - static_cast<int>(num.size())));
    StateSpace g;
    g.A = MatrixXd::Zero(n, n);
    g.B = MatrixXd::Zero(n, 1);
    g.C = MatrixXd::Zero(1, n);
    g.D = MatrixXd::Constant(1, 1, b[0]);
    // observer canonical form: A first column -a_i, superdiagonal ones, C = e1'.
    for (int i = 0; i < n; ++i) {
        g.A(i, 0) = -den[i + 1];
        if (i + 1 < n) g.A(i, i + 1) = 1.0;
        g.B(i, 0) = b[i + 1] - den[i + 1] * b[0];
    }
    if (n > 0) g.C(0, 0) = 1.0;
    return g;
}

StateSpace tustin(const StateSpace& c, double ts, double prewarp_rad_s) {
    check_shapes(c, "tustin");
    if (c.is_discrete()) fail("tustin", "system is already discrete");
    if (!(ts > 0.0)) fail("tustin", "ts must be > 0");
    double k = 2.0 / ts;
    if (prewarp_rad_s > 0.0) {
        if (prewarp_rad_s * ts / 2.0 >= M_PI / 2.0) fail("tustin", "prewarp frequency at or above Nyquist");
        k = prewarp_rad_s / std::tan(prewarp_rad_s * ts / 2.0);
    }
    return bilinear_forward(c, k, ts);
}

StateSpace to_wplane(const StateSpace& d) {
    check_shapes(d, "to_wplane");
    if (!d.is_discrete()) fail("to_wplane", "system is not discrete");
    return bilinear_inverse(d, 1.0);
}

StateSpace from_wplane(const StateSpace& c, double ts) {
    check_shapes(c, "from_wplane");
    if (!(ts > 0.0)) fail("from_wplane", "ts must be > 0");
    return bilinear_forward(c, 1.0, ts);
}

MatrixXcd eval(const StateSpace& g, std::complex<double> p) {
    const auto n = g.nx();
    MatrixXcd h = g.D.cast<std::complex<double>>();
    if (n == 0) return h;
    MatrixXcd m = -g.A.cast<std::complex<double>>();
    m.diagonal().array() += p;
    Eigen::PartialPivLU<MatrixXcd> lu(m);
    h += g.C.cast<std::complex<double>>() * lu.solve(g.B.cast<std::complex<double>>());
    return h;
}

MatrixXd dc_gain(const StateSpace& g) {
    const auto n = g.nx();
    if (n == 0) return g.D;
    const MatrixXd I = MatrixXd::Identity(n, n);
    const MatrixXd m = g.is_discrete() ? MatrixXd(I - g.A) : MatrixXd(-g.A);
    // slow poles (z ~ 1 - 1e-5) make I - A badly scaled but regular: solve, then check the residual
    Eigen::PartialPivLU<MatrixXd> lu(m);
    const MatrixXd x = lu.solve(g.B);
    if (!x.allFinite() || (m * x - g.B).norm() > 1e-9 * (m.norm() * x.norm() + g.B.norm()))
        fail("dc_gain", "pole at DC");
    return g.D + g.C * x;
}

double max_abs_pole(const MatrixXd& a) {
    if (a.rows() == 0) return 0.0;
    Eigen::EigenSolver<MatrixXd> es(a, false);
    return es.eigenvalues().cwiseAbs().maxCoeff();
}

double hinf_norm_unit_circle(const StateSpace& g, double* theta_peak) {
    check_shapes(g, "hinf_norm_unit_circle");
    if (!g.is_discrete()) fail("hinf_norm_unit_circle", "system is not discrete");
    if (max_abs_pole(g.A) >= 1.0) fail("hinf_norm_unit_circle", "system is unstable (max |z| >= 1)");
    const int ngrid = 800;
    std::vector<double> th(ngrid + 1), val(ngrid + 1);
    th[0] = 0.0;
    const double lo = std::log(1e-8), hi = std::log(M_PI);
    for (int i = 1; i <= ngrid; ++i) th[i] = std::exp(lo + (hi - lo) * (i - 1) / (ngrid - 1));
    for (int i = 0; i <= ngrid; ++i) val[i] = sigma_max_at(g, th[i]);
    std::vector<int> idx(ngrid + 1);
    for (int i = 0; i <= ngrid; ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return val[a] > val[b]; });
    double best = val[idx[0]], best_th = th[idx[0]];
    const int nref = std::min(3, ngrid + 1);
    for (int r = 0; r < nref; ++r) {
        const int i = idx[r];
        double a = th[std::max(i - 1, 0)], b = th[std::min(i + 1, ngrid)];
        const double gr = (std::sqrt(5.0) - 1.0) / 2.0;
        double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
        double f1 = sigma_max_at(g, x1), f2 = sigma_max_at(g, x2);
        for (int it = 0; it < 80 && (b - a) > 1e-15 * std::max(1.0, b); ++it) {
            if (f1 > f2) { b = x2; x2 = x1; f2 = f1; x1 = b - gr * (b - a); f1 = sigma_max_at(g, x1); }
            else { a = x1; x1 = x2; f1 = f2; x2 = a + gr * (b - a); f2 = sigma_max_at(g, x2); }
        }
        const double x = f1 > f2 ? x1 : x2, f = std::max(f1, f2);
        if (f > best) { best = f; best_th = x; }
    }
    if (!std::isfinite(best)) fail("hinf_norm_unit_circle", "non-finite frequency response");
    if (theta_peak) *theta_peak = best_th;
    return best;
}

StateSpace lft_lower(const StateSpace& p, const StateSpace& k, int nmeas, int ncon) {
    check_shapes(p, "lft_lower");
    check_shapes(k, "lft_lower");
    const int n = static_cast<int>(p.nx()), nk = static_cast<int>(k.nx());
    const int nw = static_cast<int>(p.nu()) - ncon, nz = static_cast<int>(p.ny()) - nmeas;
    if (nw < 0 || nz < 0 || k.nu() != nmeas || k.ny() != ncon)
        fail("lft_lower", "controller size does not match nmeas/ncon");
    const MatrixXd B1 = p.B.leftCols(nw), B2 = p.B.rightCols(ncon);
    const MatrixXd C1 = p.C.topRows(nz), C2 = p.C.bottomRows(nmeas);
    const MatrixXd D11 = p.D.topLeftCorner(nz, nw), D12 = p.D.topRightCorner(nz, ncon);
    const MatrixXd D21 = p.D.bottomLeftCorner(nmeas, nw), D22 = p.D.bottomRightCorner(nmeas, ncon);
    Eigen::FullPivLU<MatrixXd> lu(MatrixXd::Identity(ncon, ncon) - k.D * D22);
    if (!lu.isInvertible()) fail("lft_lower", "I - D_K D22 is singular (ill-posed loop)");
    // u = U [x; xk; w], m = M [x; xk; w]
    MatrixXd base(ncon, n + nk + nw);
    base << k.D * C2, k.C, k.D * D21;
    const MatrixXd U = lu.solve(base);
    MatrixXd M(nmeas, n + nk + nw);
    M << C2, MatrixXd::Zero(nmeas, nk), D21;
    M += D22 * U;
    StateSpace cl;
    cl.ts = p.ts;
    MatrixXd top(n, n + nk + nw);
    top << p.A, MatrixXd::Zero(n, nk), B1;
    top += B2 * U;
    MatrixXd mid(nk, n + nk + nw);
    mid << MatrixXd::Zero(nk, n), k.A, MatrixXd::Zero(nk, nw);
    mid += k.B * M;
    MatrixXd out(nz, n + nk + nw);
    out << C1, MatrixXd::Zero(nz, nk), D11;
    out += D12 * U;
    cl.A.resize(n + nk, n + nk);
    cl.A << top.leftCols(n + nk), mid.leftCols(n + nk);
    cl.B.resize(n + nk, nw);
    cl.B << top.rightCols(nw), mid.rightCols(nw);
    cl.C = out.leftCols(n + nk);
    cl.D = out.rightCols(nw);
    return cl;
}

StateSpace series(const StateSpace& g1, const StateSpace& g2) {
    if (g1.ny() != g2.nu()) fail("series", "output count of g1 != input count of g2");
    const auto n1 = g1.nx(), n2 = g2.nx();
    StateSpace s;
    s.ts = std::max(g1.ts, g2.ts);
    s.A = MatrixXd::Zero(n1 + n2, n1 + n2);
    s.A.topLeftCorner(n1, n1) = g1.A;
    s.A.bottomLeftCorner(n2, n1) = g2.B * g1.C;
    s.A.bottomRightCorner(n2, n2) = g2.A;
    s.B.resize(n1 + n2, g1.nu());
    s.B << g1.B, g2.B * g1.D;
    s.C.resize(g2.ny(), n1 + n2);
    s.C << g2.D * g1.C, g2.C;
    s.D = g2.D * g1.D;
    return s;
}

StateSpace append(const StateSpace& g1, const StateSpace& g2) {
    const auto n1 = g1.nx(), n2 = g2.nx();
    StateSpace s;
    s.ts = std::max(g1.ts, g2.ts);
    s.A = MatrixXd::Zero(n1 + n2, n1 + n2);
    s.A.topLeftCorner(n1, n1) = g1.A;
    s.A.bottomRightCorner(n2, n2) = g2.A;
    s.B = MatrixXd::Zero(n1 + n2, g1.nu() + g2.nu());
    s.B.topLeftCorner(n1, g1.nu()) = g1.B;
    s.B.bottomRightCorner(n2, g2.nu()) = g2.B;
    s.C = MatrixXd::Zero(g1.ny() + g2.ny(), n1 + n2);
    s.C.topLeftCorner(g1.ny(), n1) = g1.C;
    s.C.bottomRightCorner(g2.ny(), n2) = g2.C;
    s.D = MatrixXd::Zero(g1.ny() + g2.ny(), g1.nu() + g2.nu());
    s.D.topLeftCorner(g1.ny(), g1.nu()) = g1.D;
    s.D.bottomRightCorner(g2.ny(), g2.nu()) = g2.D;
    return s;
}

StateSpace gain(const MatrixXd& d, double ts) {
    StateSpace s;
    s.ts = ts;
    s.A = MatrixXd::Zero(0, 0);
    s.B = MatrixXd::Zero(0, d.cols());
    s.C = MatrixXd::Zero(d.rows(), 0);
    s.D = d;
    return s;
}

MatrixXd dlyap(const MatrixXd& a, const MatrixXd& q) {
    const auto n = a.rows();
    if (n == 0) return MatrixXd::Zero(0, 0);
    if (n > 60) fail("dlyap", "order above 60 not supported by the Kronecker solver");
    const MatrixXd K = MatrixXd::Identity(n * n, n * n) - Eigen::kroneckerProduct(a, a).eval();
    Eigen::PartialPivLU<MatrixXd> lu(K);
    Eigen::Map<const VectorXd> qv(q.data(), n * n);
    VectorXd xv = lu.solve(qv);
    MatrixXd x = Eigen::Map<MatrixXd>(xv.data(), n, n);
    return 0.5 * (x + x.transpose());
}

MatrixXd clyap(const MatrixXd& a, const MatrixXd& q) {
    const auto n = a.rows();
    if (n == 0) return MatrixXd::Zero(0, 0);
    if (n > 60) fail("clyap", "order above 60 not supported by the Kronecker solver");
    const MatrixXd I = MatrixXd::Identity(n, n);
    const MatrixXd K = Eigen::kroneckerProduct(I, a).eval() + Eigen::kroneckerProduct(a, I).eval();
    Eigen::PartialPivLU<MatrixXd> lu(K);
    Eigen::Map<const VectorXd> qv(q.data(), n * n);
    VectorXd xv = lu.solve(-qv);
    MatrixXd x = Eigen::Map<MatrixXd>(xv.data(), n, n);
    return 0.5 * (x + x.transpose());
}

MatrixXd simulate(const StateSpace& g, const MatrixXd& u) {
    const auto steps = u.cols();
    MatrixXd y(g.ny(), steps);
    VectorXd x = VectorXd::Zero(g.nx());
    for (Eigen::Index k = 0; k < steps; ++k) {
        y.col(k) = g.C * x + g.D * u.col(k);
        x = g.A * x + g.B * u.col(k);
    }
    return y;
}

}  // namespace hc::sd
