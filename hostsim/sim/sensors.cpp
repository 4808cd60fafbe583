// sensors.cpp: see sensors.hpp.
#include "sensors.hpp"

#include <cmath>

namespace hc::sim {

SensorChain::SensorChain(const SensorModel &m, double ts)
    : m_(m), alpha_(m.f_lowpass_hz > 0.0 ? 1.0 - std::exp(-2.0 * M_PI * m.f_lowpass_hz * ts) : 1.0),
      rng_(m.seed) {}

double SensorChain::gauss(double sigma) {
    if (sigma <= 0.0) return 0.0;
    // Box-Muller on the 64-bit generator: the same numbers on every platform (std's
    // normal_distribution is implementation-defined).
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

SensorSample SensorChain::sample(const ArmState &t) {
    SensorSample s;
    for (int i = 0; i < 2; ++i) {
        double q = t.q_rad[i];
        if (m_.q_quantum_rad > 0.0) q = m_.q_quantum_rad * std::round(q / m_.q_quantum_rad);
        s.q_rad[i] = q + gauss(m_.q_noise_rad);
        s.qd_rad_s[i] = t.qd_rad_s[i] + gauss(m_.qd_noise_rad_s);
        const double f = t.f_n[i] + m_.f_bias_n[i] + gauss(m_.f_noise_n);
        f_filt_[i] = first_ ? f : f_filt_[i] + alpha_ * (f - f_filt_[i]);
        s.f_n[i] = f_filt_[i];
    }
    first_ = false;
    return s;
}

}  // namespace hc::sim
