// loop_margins.hpp: the gain and phase margins of the sampled loop (sampled_loop.hpp) with a
// compensator H, one axis at a time.
//
// The loop: y = H e (compensator), e = G22 y (the analysis plant from y to e: the hold, the
// delay, the PD-controlled arm and the surface, e = -E x_e for y alone). Broken at the
// compensator output y_i (the plant input) with the other axes closed, the SISO loop of axis i is
// L_i = loop_at_a_time(H G22, i) (codegen/lib/margins.hpp: negative-feedback convention, 1 + L_i
// = 0 on the stability boundary). For the diagonal loop of the paper's example (diagonal H, G22)
// L_i = E_i H_ii / (s^2 + kv_i s + kp_i) with the hold and delay in between.
// Frequencies in rad/s, z = exp(j w ts), on (1e-2, pi / ts).
#pragma once

#include <vector>
#include <complex>

#include "codegen/lib/margins.hpp"
#include "codegen/lib/norms.hpp"
#include "codegen/sampled/sampled_loop.hpp"

namespace hc::sd {

// The part e <- y of analysis_plant(s) (discrete, ts_s).
StateSpace loop_plant(const LoopSpec& s);

// L_axis(exp(j w ts)) for the discrete H (same ts); axis in [0, m) (the paper's 0: x, 1: z).
class SampledLoop {
  public:
    SampledLoop(const LoopSpec& s, const StateSpace& h);
    std::complex<double> at(int axis, double w_rad_s) const;  // loop_at_a_time(matrix_at(w), axis)
    Eigen::MatrixXcd matrix_at(double w_rad_s) const;         // H(z) G22(z), z = exp(j w ts)
    double nyquist_rad_s() const { return nyquist_; }

  private:
    // H and the loop plant, each reduced once to Hessenberg form: O(n^2) per frequency
    FreqResp h_, g22_;
    double ts_, nyquist_;
};

// Margins of every axis on [1e-2, (1 - 1e-9) pi / ts] rad/s. Throws if H is not discrete at
// s.ts_s (to 1e-6 relative: an emitted H carries ts rounded to float32) with m inputs and m
// outputs.
std::vector<Margins> sampled_loop_margins(const LoopSpec& s, const StateSpace& h);

}  // namespace hc::sd
