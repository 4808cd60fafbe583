// antiwindup.cpp: see antiwindup.hpp.
#include "codegen/emit/antiwindup.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hc::emit {

using Eigen::MatrixXd;

MatrixXd antiwindup_gain(const StateSpace& h) {
    const auto n = h.nx();
    if (n == 0) return MatrixXd::Zero(0, h.ny());
    const MatrixXd& A = h.A;
    const MatrixXd& C = h.C;
    const double cn = C.squaredNorm();
    if (cn == 0.0) {
        Eigen::EigenSolver<MatrixXd> es(A, false);
        if (es.eigenvalues().cwiseAbs().maxCoeff() >= 1.0)
            throw std::runtime_error("codegen/emit/antiwindup.cpp: C = 0 with an unstable A: not detectable");
        return MatrixXd::Zero(n, h.ny());
    }
    const MatrixXd Q = MatrixXd::Identity(n, n), R = MatrixXd::Identity(h.ny(), h.ny()) * (1e-3 * cn);
    MatrixXd P = Q, L;
    for (int it = 0; it < 200000; ++it) {
        const MatrixXd S = C * P * C.transpose() + R;
        L = A * P * C.transpose() * S.ldlt().solve(MatrixXd::Identity(S.rows(), S.cols()));
        MatrixXd Pn = A * P * A.transpose() - L * C * P * A.transpose() + Q;
        Pn = 0.5 * (Pn + Pn.transpose());
        const double d = (Pn - P).norm() / std::max(1.0, Pn.norm());
        P = Pn;
        if (!P.allFinite()) break;
        if (d < 1e-14) break;
    }
    const MatrixXd Acl = A - L * C;
    Eigen::EigenSolver<MatrixXd> es(Acl, false);
    if (!L.allFinite() || es.eigenvalues().cwiseAbs().maxCoeff() >= 1.0)
        throw std::runtime_error("codegen/emit/antiwindup.cpp: no stabilizing anti-windup gain: (C, A) not detectable");
    return L;
}

MatrixXd simulate_clipped(const StateSpace& h, const MatrixXd& l, const MatrixXd& e, double y_max) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(h.nx());
    MatrixXd out(h.ny() + 1, e.cols());
    for (Eigen::Index k = 0; k < e.cols(); ++k) {
        const Eigen::VectorXd y = h.C * x + h.D * e.col(k);
        const Eigen::VectorXd ya = y.cwiseMax(-y_max).cwiseMin(y_max);
        out.col(k).head(h.ny()) = ya;
        out(h.ny(), k) = x.norm();
        x = h.A * x + h.B * e.col(k) + l * (ya - y);
    }
    return out;
}

}  // namespace hc::emit
