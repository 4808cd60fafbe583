// dsys.cpp: see dsys.hpp.
#include "codegen/sampled/dsys.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <unsupported/Eigen/KroneckerProduct>

#include "codegen/lib/linalg.hpp"
#include "codegen/lib/ss_ops.hpp"

namespace hc::sd {

namespace {

[[noreturn]] void fail(const char* where, const std::string& what) {
    throw std::runtime_error(std::string("codegen/sampled/dsys.cpp: ") + where + ": " + what);
}

// The operations codegen/lib has (ss_ops, linalg), called with this file's name on their errors.
template <class F>
auto via_lib(const char* where, const F& f) -> decltype(f()) {
    try {
        return f();
    } catch (const NumericsError& e) {
        fail(where, e.what());
    }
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

// Frequency response on a grid (Laub 1981, "Efficient multivariable frequency response
// computations"): A = Q T Q^T with T upper Hessenberg, once; then each (z I - T) X = Q^T B is
// solved by Gaussian elimination with partial pivoting between adjacent rows, O(n^2 m) per
// point instead of the O(n^3) of a dense LU. Same H(z) = D + (C Q) X up to rounding.
class HessenbergResponse {
public:
    explicit HessenbergResponse(const StateSpace& g) : n_(g.nx()), d_(g.D.cast<std::complex<double>>()) {
        if (n_ == 0) return;
        Eigen::HessenbergDecomposition<MatrixXd> hd(g.A);
        const MatrixXd q = hd.matrixQ();
        MatrixXd t = hd.matrixH();
        for (Eigen::Index j = 0; j < n_; ++j)
            for (Eigen::Index i = j + 2; i < n_; ++i) t(i, j) = 0.0;  // exact zeros below the subdiagonal
        t_ = t.cast<std::complex<double>>();
        b_ = (q.transpose() * g.B).cast<std::complex<double>>();
        c_ = (g.C * q).cast<std::complex<double>>();
    }
    MatrixXcd at(std::complex<double> z) const {
        if (n_ == 0) return d_;
        MatrixXcd m = -t_;
        m.diagonal().array() += z;
        MatrixXcd x = b_;
        const Eigen::Index n = n_;
        for (Eigen::Index k = 0; k + 1 < n; ++k) {  // eliminate the subdiagonal entry of column k
            if (std::abs(m(k + 1, k)) > std::abs(m(k, k))) {
                m.row(k).segment(k, n - k).swap(m.row(k + 1).segment(k, n - k));
                x.row(k).swap(x.row(k + 1));
            }
            if (m(k + 1, k) == std::complex<double>(0.0)) continue;
            const std::complex<double> l = m(k + 1, k) / m(k, k);
            m.row(k + 1).segment(k + 1, n - k - 1) -= l * m.row(k).segment(k + 1, n - k - 1);
            m(k + 1, k) = 0.0;
            x.row(k + 1) -= l * x.row(k);
        }
        for (Eigen::Index k = n - 1; k >= 0; --k) {  // back substitution on the upper triangle
            if (k + 1 < n) x.row(k) -= m.row(k).segment(k + 1, n - k - 1) * x.bottomRows(n - k - 1);
            x.row(k) /= m(k, k);
        }
        return d_ + c_ * x;
    }
private:
    Eigen::Index n_;
    MatrixXcd t_, b_, c_, d_;
};

double sigma_max_of(const MatrixXcd& h) {
    if (h.size() == 0) return 0.0;
    Eigen::JacobiSVD<MatrixXcd> svd(h);
    return svd.singularValues()(0);
}

// codegen/lib requires equal ts. A static gain (no states) carries no sampling and takes the
// other operand's ts (callers build gains with ts = 0 beside discrete plants); two sampled
// systems may differ by rounding (a compensator re-read from float32 has ts = 0.001f) and take
// the first operand's ts; anything else is an error.
void same_ts(StateSpace& a, StateSpace& b, const char* where) {
    if (a.ts == b.ts) return;
    if (a.nx() == 0) a.ts = b.ts;
    else if (b.nx() == 0) b.ts = a.ts;
    else if (a.ts > 0 && b.ts > 0 && std::abs(a.ts - b.ts) <= 1e-6 * std::max(a.ts, b.ts)) b.ts = a.ts;
    else fail(where, "sample times differ (" + std::to_string(a.ts) + " s and " + std::to_string(b.ts) + " s)");
}

}  // namespace

StateSpace tf_to_ss(const std::vector<double>& num, const std::vector<double>& den) {
    // observer canonical form (codegen/lib tf2ss); ts = 0
    return via_lib("tf_to_ss", [&] { return hc::tf2ss(num, den, 0.0); });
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
    Eigen::EigenSolver<MatrixXd> es(balance_matrix(a), false);  // balanced: codegen/lib/ss_ops.hpp
    if (es.info() != Eigen::Success) fail("max_abs_pole", "eigenvalue iteration did not converge");
    return es.eigenvalues().cwiseAbs().maxCoeff();
}

double hinf_norm_unit_circle(const StateSpace& g, double* theta_peak) {
    check_shapes(g, "hinf_norm_unit_circle");
    if (!g.is_discrete()) fail("hinf_norm_unit_circle", "system is not discrete");
    if (max_abs_pole(g.A) >= 1.0) fail("hinf_norm_unit_circle", "system is unstable (max |z| >= 1)");
    const HessenbergResponse hr(g);
    auto sigma_max_at = [&](double th) { return sigma_max_of(hr.at(std::polar(1.0, th))); };
    const int ngrid = 800;
    std::vector<double> th(ngrid + 1), val(ngrid + 1);
    th[0] = 0.0;
    const double lo = std::log(1e-8), hi = std::log(M_PI);
    for (int i = 1; i <= ngrid; ++i) th[i] = std::exp(lo + (hi - lo) * (i - 1) / (ngrid - 1));
    for (int i = 0; i <= ngrid; ++i) val[i] = sigma_max_at(th[i]);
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
        double f1 = sigma_max_at(x1), f2 = sigma_max_at(x2);
        for (int it = 0; it < 80 && (b - a) > 1e-15 * std::max(1.0, b); ++it) {
            if (f1 > f2) { b = x2; x2 = x1; f2 = f1; x1 = b - gr * (b - a); f1 = sigma_max_at(x1); }
            else { a = x1; x1 = x2; f1 = f2; x2 = a + gr * (b - a); f2 = sigma_max_at(x2); }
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
    StateSpace pp = p, kk = k;
    same_ts(pp, kk, "lft_lower");
    return via_lib("lft_lower", [&] { return hc::lft(pp, kk, nmeas, ncon); });
}

StateSpace series(const StateSpace& g1, const StateSpace& g2) {
    StateSpace a = g1, b = g2;
    same_ts(a, b, "series");
    return via_lib("series", [&] { return hc::series(a, b); });
}

StateSpace append(const StateSpace& g1, const StateSpace& g2) {
    StateSpace a = g1, b = g2;
    same_ts(a, b, "append");
    return via_lib("append", [&] { return hc::append(a, b); });
}

StateSpace gain(const MatrixXd& d, double ts) { return hc::gain(d, ts); }

// The Kronecker solvers stay (not codegen/lib's Bartels-Stewart lyap/dlyap): with the lib's, the
// closed-loop balanced reductions of the emitted designs come out different (lee_yae_example:
// S_ff,22(1) 0.1088 instead of 0.1109, gamma_emitted 0.1320 instead of 0.1304; measured), the
// gramians of loops with poles at |z| ~ 0.9999 being ill-conditioned; switching is a design change
// to be made with the HIL figures measured again, not a refactoring.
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
