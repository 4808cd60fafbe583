// parallel.hpp: f(i) for i in [0, n) on up to two threads (the machine's cores, at most 2), for
// the pipeline's independent evaluations. Each thread takes the next index (the costs differ
// widely); f(i) writes only its own result, so the results are those of the loop in order.
// f must not throw (an exception on the second thread would end the process): stages catch
// inside f and keep the message with the item.
#pragma once

#include <atomic>
#include <cstddef>
#include <thread>

namespace hc::impl {

template <class F>
void parallel_for(std::size_t n, const F& f) {
    const unsigned hw = std::thread::hardware_concurrency();
    if (n <= 1 || hw < 2) {
        for (std::size_t i = 0; i < n; ++i) f(i);
        return;
    }
    std::atomic<std::size_t> next{0};
    auto work = [&] {
        for (std::size_t i = next++; i < n; i = next++) f(i);
    };
    std::thread other(work);
    work();
    other.join();
}

}  // namespace hc::impl
