// wplane_solver.cpp: see wplane_solver.hpp.
#include "codegen/emit/wplane_solver.hpp"

#include <stdexcept>
#include <string>

#include "codegen/sampled/sampled_loop.hpp"
#include "hinf.hpp"

namespace hc::impl {

namespace {
WplaneSolution solve(const StateSpace& p, int nmeas, int ncon, double tol, double backoff, double* used) {
    std::string last;
    for (double b = backoff; b <= 0.05 * 1.0001; b *= 3.0) {
        try {
            HinfOptions o;
            o.gamma_rel_tol = tol;
            o.backoff = b;
            o.balance_controller = false;  // see HinfOptions: the balanced K destabilizes the sampled loop
            const HinfResult r = hinf_synthesize(p, nmeas, ncon, o);
            if (used) *used = b;
            return WplaneSolution{r.gamma_opt, r.K};
        } catch (const HinfAssumptionError&) {
            throw;
        } catch (const std::exception& e) {
            last = e.what();
        }
    }
    throw std::runtime_error("codegen/emit/wplane_solver.cpp: no verified central controller up to 5% backoff: " + last);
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
