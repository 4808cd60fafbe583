// sensors.hpp: the sensors as the controller sees them, sampled once per control step:
// joint angles (optional quantization to an encoder step, then white noise), joint rates (white
// noise) and the wrist force (truth from ODE's contact-joint feedback, plus bias, white noise and
// an optional first-order low-pass y_k = y_k-1 + a (u_k - y_k-1), a = 1 - exp(-2 pi fc Ts)).
// Noise comes from a seeded generator, so a run is reproducible.
#pragma once

#include <random>

#include "arm_world.hpp"
#include "scenario.hpp"

namespace hc::sim {

struct SensorSample {
    Vec2 q_rad{};
    Vec2 qd_rad_s{};
    Vec2 f_n{};   // applied by the tool to the surface
};

class SensorChain {
  public:
    SensorChain(const SensorModel &m, double control_step_s);
    SensorSample sample(const ArmState &truth);

  private:
    SensorModel m_;
    double alpha_;
    bool first_ = true;
    Vec2 f_filt_{};
    std::mt19937_64 rng_;
    double gauss(double sigma);
};

}  // namespace hc::sim
