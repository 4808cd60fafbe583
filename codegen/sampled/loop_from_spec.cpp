// loop_from_spec.cpp: see loop_from_spec.hpp.
#include "codegen/sampled/loop_from_spec.hpp"

namespace hc::sd {

namespace {

Eigen::MatrixXd mat_of(const Mat& m) { return Eigen::MatrixXd(m); }

// E^-1 of the diagonal stiffness. m = 2: Eigen's closed-form 2 x 2 inverse (1/det times the
// adjugate), the numbers the paper's designs have always been computed with; otherwise LU.
Eigen::MatrixXd stiffness_inverse(const Eigen::MatrixXd& e) {
    if (e.rows() == 2) return Eigen::MatrixXd(Eigen::Matrix2d(e).inverse());
    return e.inverse();
}

Tf tf_of(const TransferFunction& f) {
    Tf t;
    t.num = f.num;
    t.den = f.den;
    return t;
}

}  // namespace

LoopSpec loop_of(const hc::Spec& sp) {
    check_implementation_scope(sp);
    const int m = sp.n;
    LoopSpec s;
    s.ts_s = sp.implementation.ts_s;
    s.delay_steps = sp.implementation.delay_steps;
    s.prewarp_rad_s = sp.implementation.prewarp_rad_s;
    s.axis_names = sp.arm.task_axes;
    s.stiffness = Eigen::Map<const Eigen::VectorXd>(sp.stiffness_n_per_m.data(), m).asDiagonal();
    s.kv = sp.kv;
    s.kp = sp.kp;
    s.jacobian = mat_of(sp.jacobian);
    s.lambda = mat_of(sp.lambda);
    for (auto [to, from] : {std::pair<TfMatrix*, const WeightMatrix*>{&s.w1x, &sp.w1x}, {&s.w1f, &sp.w1f}}) {
        to->n = from->n;
        for (const TransferFunction& f : from->entries) to->entries.push_back(tf_of(f));
    }
    s.w2x = stiffness_inverse(s.stiffness);  // eq 27: W2x = E^-1, the only w2x the spec accepts
    s.w2f = Eigen::MatrixXd::Zero(m, m);     // eq 27: w2f = "zero", likewise
    s.rho = sp.rho;
    return s;
}

}  // namespace hc::sd
