// rt_stats.hpp: order statistics of timing samples for the run summary (realtime step period
// error, wake-up lateness, sensor-to-torque round trip). Nearest rank: the p-th percentile of n
// sorted samples is sample ceil(p n / 100) (1-based), so it is always a measured value.
#pragma once

#include <cstdint>
#include <vector>

namespace hc::sim {

struct TimingStats {
    long n = 0;        // samples
    double p50_us = 0.0, p99_us = 0.0, max_us = 0.0;  // meaningful only when n > 0
};

// Throws std::invalid_argument for an empty sample set (the caller writes null instead).
TimingStats timing_stats(std::vector<int64_t> samples_ns);

}  // namespace hc::sim
