#pragma once
// The benchmarks' bound measurements: a loop split over threads in contiguous chunks, timed.

#include <chrono>
#include <cstddef>
#include <thread>
#include <vector>

namespace subdivkit::bench {

/// Runs fn(i) for i in [0, n) over `threads` threads in contiguous chunks; returns seconds.
template <class F>
double timed_parallel(std::size_t n, int threads, F&& fn) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    auto chunk = [&](int c) {
        for (std::size_t i = n * c / threads; i < n * (c + 1) / threads; ++i) fn(i);
    };
    for (int c = 1; c < threads; ++c) pool.emplace_back(chunk, c);
    chunk(0);
    for (auto& t : pool) t.join();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace subdivkit::bench
