// impl_spec.cpp: see impl_spec.hpp.
#include "codegen/sampled/impl_spec.hpp"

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

DesignSpec design_spec_of(const hc::Spec& sp) {
    check_implementation_scope(sp);
    DesignSpec d;
    d.path = sp.path;
    d.sha256 = sp.text_sha256;
    ImplSpec& im = d.impl;
    const auto& si = sp.implementation;
    im.name = sp.name;
    im.ts_s = si.ts_s;
    im.delay_steps = si.delay_steps;
    im.reduction_tol = si.reduction_tol;
    im.order = si.order;
    im.tau_max_nm = pair_of(si.tau_max_n_m);
    im.prewarp_rad_s = si.prewarp_rad_s;
    im.chatter_limit = si.chatter_limit;
    if (!si.stiffness_range_n_per_m.empty()) im.stiffness_range = pair_of(si.stiffness_range_n_per_m);
    im.stiffness_grid_points = si.stiffness_grid_points;
    im.force_lowpass_hz = si.force_lowpass_hz;
    im.force_lowpass_backoff = si.force_lowpass_backoff;
    im.kind = sp.compensator_kind;
    if (im.kind == "constant") im.gain = pair_of(sp.compensator_gain);
    LoopSpec& s = d.loop;
    s.ts_s = im.ts_s;
    s.delay_steps = im.delay_steps;
    s.prewarp_rad_s = im.prewarp_rad_s;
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
    return d;
}

DesignSpec read_design_spec(const std::string& path) { return design_spec_of(parse_spec(path)); }

}  // namespace hc::sd
