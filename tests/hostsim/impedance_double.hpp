// impedance_double.hpp: TEST DOUBLE of the controller, for hostsim's own tests only (the real
// HIL runs build/bin/fw-linux). It implements the paper's law with a constant compensator gain
// H = h I (eq 3 and 4 as the preamble states them, exact model of the paper's arm):
//   u   = J^-1 [xdd_d + Kv (xd_d - J qd) + Kp (x_d - x) - h (f_s - f_d) - Jdot qd]
//   tau = v(q, qd) + g(q) + M(q) u + J^T f_s
// With a stiff wall E along z its closed-form DC force error is (eq 8/9 at s = 0)
//   f_e = S_ff (f_d - E (x_d - x_o)),  S_ff = 1 / (1 + E h / Kp).
#pragma once

#include <cmath>

#include "sensors.hpp"
#include "plant_loop.hpp"
#include "timeline.hpp"

namespace hc::test {

using hc::sim::Vec2;

struct ImpedanceDouble {
    double kp = 400.0, kv = 40.0, h = 0.036;  // eq 25: G = s^2 + 40 s + 400
    double ts = 1e-3;
    long k = 0;
    // Setpoint ramps as the firmware forms them (quintic from the present value).
    hc::sim::Targets from{}, to{};
    long k0 = 0, n = 0;
    bool have = false;

    void command(const hc::sim::SetpointCmd &c, const Vec2 &x_now) {
        if (!have) {
            from.x_m = x_now;
            from.f_n = {0.0, 0.0};
            to = from;
            have = true;
        }
        from = eval(k, nullptr, nullptr);
        to = hc::sim::Timeline::final_of(c);
        k0 = k;
        n = std::lround(c.ramp_s / ts);
    }

    hc::sim::Targets eval(long kk, Vec2 *v, Vec2 *a) const {
        const double T = n * ts;
        const double r = n == 0 ? 1.0 : std::min(1.0, std::max(0.0, double(kk - k0) / double(n)));
        const double s = hc::sim::quintic(r);
        const double sd = n == 0 ? 0.0 : 30 * r * r * (1 - r) * (1 - r) / T;
        const double sdd = n == 0 ? 0.0 : 60 * r * (1 - r) * (1 - 2 * r) / (T * T);
        hc::sim::Targets t;
        for (int i = 0; i < 2; ++i) {
            const double dx = to.x_m[i] - from.x_m[i];
            t.x_m[i] = from.x_m[i] + dx * s;
            t.f_n[i] = from.f_n[i] + (to.f_n[i] - from.f_n[i]) * s;
            if (v) (*v)[i] = dx * sd;
            if (a) (*a)[i] = dx * sdd;
        }
        return t;
    }

    Vec2 step(const hc::sim::SensorSample &s) {
        const double q1 = s.q_rad[0], q2 = s.q_rad[1], d1 = s.qd_rad_s[0], d2 = s.qd_rad_s[1];
        const double c1 = std::cos(q1), s1 = std::sin(q1), c12 = std::cos(q1 + q2), s12 = std::sin(q1 + q2);
        const double c2 = std::cos(q2), s2 = std::sin(q2), g = 9.81;
        const Vec2 x{2 * c1 + 2 * c12, 2 * s1 + 2 * s12};
        if (!have) {
            from.x_m = x;
            to = from;
            have = true;
        }
        Vec2 xd_d{}, xdd_d{};
        const hc::sim::Targets t = eval(k, &xd_d, &xdd_d);
        const double j11 = -2 * s1 - 2 * s12, j12 = -2 * s12, j21 = 2 * c1 + 2 * c12, j22 = 2 * c12;
        const Vec2 xd{j11 * d1 + j12 * d2, j21 * d1 + j22 * d2};
        const Vec2 jdqd{-2 * c1 * d1 * d1 - 2 * c12 * (d1 + d2) * (d1 + d2),
                        -2 * s1 * d1 * d1 - 2 * s12 * (d1 + d2) * (d1 + d2)};
        Vec2 w;
        for (int i = 0; i < 2; ++i)
            w[i] = xdd_d[i] + kv * (xd_d[i] - xd[i]) + kp * (t.x_m[i] - x[i]) - h * (s.f_n[i] - t.f_n[i]) - jdqd[i];
        const double det = j11 * j22 - j12 * j21;
        const Vec2 u{(j22 * w[0] - j12 * w[1]) / det, (-j21 * w[0] + j11 * w[1]) / det};
        const double i1 = 1.0 / 12, i2 = 1.0 / 12;
        const double m11 = i1 + i2 + 1 + (4 + 1 + 4 * c2), m12 = i2 + (1 + 2 * c2), m22 = i2 + 1;
        const double hh = -2 * s2;  // -m2 l1 lc2 s2
        const Vec2 v{hh * (2 * d1 * d2 + d2 * d2), -hh * d1 * d1};
        const Vec2 gq{3 * g * c1 + g * c12, g * c12};
        ++k;
        return {v[0] + gq[0] + m11 * u[0] + m12 * u[1] + j11 * s.f_n[0] + j21 * s.f_n[1],
                v[1] + gq[1] + m12 * u[0] + m22 * u[1] + j12 * s.f_n[0] + j22 * s.f_n[1]};
    }
};

// In-process port: the double answers every sensor step at once (no bus).
class InProcessPort : public hc::sim::ControllerPort {
  public:
    ImpedanceDouble ctl;
    hc::sim::Vec2 tau{};
    uint8_t last_seq = 0xff;
    long drop_every = 0;  // > 0: never answer every drop_every-th step (tests misses)
    long n = 0;
    std::vector<hc::sim::SetpointCmd> pending;
    void send_command(const hc::sim::SetpointCmd &c) override { pending.push_back(c); }
    void send_sensors(uint8_t seq, const hc::sim::SensorSample &s) override {
        const Vec2 x{2 * std::cos(s.q_rad[0]) + 2 * std::cos(s.q_rad[0] + s.q_rad[1]),
                     2 * std::sin(s.q_rad[0]) + 2 * std::sin(s.q_rad[0] + s.q_rad[1])};
        for (auto &c : pending) ctl.command(c, x);
        pending.clear();
        tau = ctl.step(s);
        last_seq = seq;
    }
    hc::sim::TorqueWait wait_torque(uint8_t seq, bool, double, int64_t, hc::sim::TorqueAnswer *out) override {
        ++n;
        if (drop_every > 0 && n % drop_every == 0) return hc::sim::TorqueWait::kMissed;
        if (seq != last_seq) return hc::sim::TorqueWait::kMissed;
        out->tau_nm = tau;
        out->mode = 2;
        return hc::sim::TorqueWait::kGot;
    }
};

}  // namespace hc::test
