// wplane_solver.cpp: see wplane_solver.hpp.
#include "codegen/emit/wplane_solver.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "codegen/sampled/sampled_loop.hpp"
#include "hinf.hpp"

namespace hc::impl {

namespace {
std::string g3(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

WplaneSolution solve(const StateSpace& p, int nmeas, int ncon, double tol, double backoff, double* used) {
    std::string last;
    for (double b = backoff; b <= 0.05 * 1.0001; b *= 3.0) {
        try {
            HinfOptions o;
            o.gamma_rel_tol = tol;
            o.backoff = b;
            o.scale_controller = false;  // see HinfOptions: the scaled K destabilizes the sampled loop
            const HinfResult r = hinf_synthesize(p, nmeas, ncon, o);
            if (used) *used = b;
            return WplaneSolution{r.gamma_opt, r.K, b};
        } catch (const HinfAssumptionError&) {
            throw;  // a fact about the problem: no backoff changes it
        } catch (const std::exception& e) {
            // expected: NumericsError (the backed-off gamma infeasible, or hinf.cpp's verification refusing
            // the central controller) or HinfInfeasible at this backoff; the next backoff is tried, the last
            // message is kept for the refusal below: nothing is lost
            last = e.what();
        }
    }
    // the conditioning that limits it: D12 (the torque weight at z = -1) against the plant's scale
    const Eigen::JacobiSVD<Eigen::MatrixXd> sv(p.D.topRightCorner(p.ny() - nmeas, ncon));
    const double d12 = sv.singularValues().size() ? sv.singularValues().minCoeff() : 0.0;
    const double scale = std::max({1.0, p.A.norm(), p.B.norm(), p.C.norm(), p.D.norm()});
    throw std::runtime_error("codegen/emit/wplane_solver.cpp: refusing: no verified central controller of the sampled-data problem up to 5% backoff: the "
                             "problem is too ill-conditioned for this rho: sigma_min(D12) / plant scale = " + g3(d12 / scale) +
                             " (sigma_min(D12) " + g3(d12) + ", the torque weight rho J^T Lambda at z = -1); raise rho. Last: " + last);
}
}  // namespace

WplaneSolver make_wplane_solver(double gamma_rel_tol, double backoff, double* backoff_used) {
    return [=](const StateSpace& pw, int nmeas, int ncon) {
        return solve(pw, nmeas, ncon, gamma_rel_tol, backoff, backoff_used);
    };
}

WplaneSolution continuous_design(const sd::LoopSpec& s, double gamma_rel_tol, double backoff) {
    return solve(sd::continuous_generalized_plant(s), 2, 2, gamma_rel_tol, backoff, nullptr);
}

}  // namespace hc::impl
