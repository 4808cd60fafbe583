// loop_from_spec.cpp: see loop_from_spec.hpp.
#include "codegen/sampled/loop_from_spec.hpp"

namespace hc::sd {

namespace {

std::array<double, 2> pair_of(const std::vector<double>& v) { return {v.at(0), v.at(1)}; }

Eigen::Matrix2d mat2_of(const Mat& m) {
    Eigen::Matrix2d r;
    r << m(0, 0), m(0, 1), m(1, 0), m(1, 1);
    return r;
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
    LoopSpec s;
    s.ts_s = sp.implementation.ts_s;
    s.delay_steps = sp.implementation.delay_steps;
    s.prewarp_rad_s = sp.implementation.prewarp_rad_s;
    s.stiffness = Eigen::Vector2d(sp.stiffness_n_per_m[0], sp.stiffness_n_per_m[1]).asDiagonal();
    s.kv = pair_of(sp.kv);
    s.kp = pair_of(sp.kp);
    s.jacobian = mat2_of(sp.jacobian);
    s.lambda = mat2_of(sp.lambda);
    for (int i = 0; i < 2; ++i) {
        s.w1x[i] = tf_of(sp.w1x[static_cast<size_t>(i)]);
        s.w1f[i] = tf_of(sp.w1f[static_cast<size_t>(i)]);
    }
    s.w2x = s.stiffness.inverse();  // eq 27: W2x = E^-1, the only w2x the spec accepts
    s.w2f.setZero();                // eq 27: w2f = "zero", likewise
    s.rho = sp.rho;
    return s;
}

}  // namespace hc::sd
