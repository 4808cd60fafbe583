// parallel.hpp: f(i) for i in [0, n) on up to two threads (the machine's cores, at most 2), for
// the pipeline's independent evaluations. Each thread takes the next index (the costs differ
// widely); f(i) writes only its own result, so the results are those of the loop in order. An
// exception of f(i) is kept with its index, every other index still runs, and the one of the
// lowest index is rethrown after the join (as the loop in order would have thrown it first).
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace hc::impl {

template <class F>
void parallel_for(std::size_t n, const F& f) {
    const unsigned hw = std::thread::hardware_concurrency();
    std::vector<std::exception_ptr> errors(n);
    auto one = [&](std::size_t i) {
        try {
            f(i);
        } catch (...) {
            errors[i] = std::current_exception();
        }
    };
    if (n <= 1 || hw < 2) {
        for (std::size_t i = 0; i < n; ++i) one(i);
    } else {
        std::atomic<std::size_t> next{0};
        auto work = [&] {
            for (std::size_t i = next++; i < n; i = next++) one(i);
        };
        std::thread other(work);
        work();
        other.join();
    }
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace hc::impl
