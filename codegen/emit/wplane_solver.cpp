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

WplaneSolution solve(const StateSpace& p, int nmeas, int ncon, double tol, double backoff, double* used, GammaOptMemo* memo) {
    std::string last;
    HinfOptions o;
    o.gamma_rel_tol = tol;
    o.scale_controller = false;  // see HinfOptions: the scaled K destabilizes the sampled loop
    try {  // one gamma iteration for every backoff tried (and, with a memo, every solve of p)
        auto iterate = [&] { return hinf_gamma_opt(p, nmeas, ncon, o); };
        o.gamma_opt = memo ? memo->find_or(p, nmeas, ncon, tol, iterate) : iterate();
    } catch (const HinfAssumptionError&) {
        throw;  // a fact about the problem: no backoff changes it
    } catch (const std::exception& e) {
        last = e.what();  // no backoff changes it either: refused below with this message
    }
    for (double b = backoff; o.gamma_opt > 0.0 && b <= 0.05 * 1.0001; b *= 3.0) {
        try {
            o.backoff = b;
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

double GammaOptMemo::find_or(const StateSpace& p, int nmeas, int ncon, double tol, const std::function<double()>& iterate) {
    {
        const std::lock_guard<std::mutex> lock(m_);
        for (const Entry& e : entries_)
            if (e.nmeas == nmeas && e.ncon == ncon && e.tol == tol && e.p.ts == p.ts && e.p.A == p.A && e.p.B == p.B &&
                e.p.C == p.C && e.p.D == p.D)
                return e.gamma_opt;
    }
    const double g = iterate();  // outside the lock: the other thread's plants are not waited for
    const std::lock_guard<std::mutex> lock(m_);
    entries_.push_back({p, nmeas, ncon, tol, g});
    return g;
}

WplaneSolver make_wplane_solver(double gamma_rel_tol, double backoff, double* backoff_used, std::shared_ptr<GammaOptMemo> memo) {
    return [=](const StateSpace& pw, int nmeas, int ncon) {
        return solve(pw, nmeas, ncon, gamma_rel_tol, backoff, backoff_used, memo.get());
    };
}

void set_wplane_solvers(Inputs& in, double gamma_rel_tol, double backoff) {
    const auto memo = std::make_shared<GammaOptMemo>();
    in.solver = make_wplane_solver(gamma_rel_tol, backoff, nullptr, memo);
    const int axes = in.loop.axes();  // nmeas = ncon = the task axes
    in.solver_at = [gamma_rel_tol, memo, axes](const StateSpace& pw, double b, double* used) {
        return make_wplane_solver(gamma_rel_tol, b, used, memo)(pw, axes, axes);
    };
}

WplaneSolution continuous_design(const sd::LoopSpec& s, double gamma_rel_tol, double backoff) {
    return solve(sd::continuous_generalized_plant(s), s.axes(), s.axes(), gamma_rel_tol, backoff, nullptr, nullptr);
}

}  // namespace hc::impl
