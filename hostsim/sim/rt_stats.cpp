// rt_stats.cpp: see rt_stats.hpp.
#include "rt_stats.hpp"

#include <algorithm>
#include <stdexcept>

namespace hc::sim {

TimingStats timing_stats(std::vector<int64_t> v) {
    if (v.empty()) throw std::invalid_argument("rt_stats.cpp: timing_stats of no samples");
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    // nearest rank ceil(p n / 100), 1-based, in integers: (p n + 99) / 100
    auto rank = [n](size_t p) { return std::max<size_t>(1, (p * n + 99) / 100) - 1; };
    TimingStats s;
    s.n = static_cast<long>(n);
    s.p50_us = static_cast<double>(v[rank(50)]) * 1e-3;
    s.p99_us = static_cast<double>(v[rank(99)]) * 1e-3;
    s.max_us = static_cast<double>(v.back()) * 1e-3;
    return s;
}

}  // namespace hc::sim
