#pragma once
// The benchmarks' bound measurements: a loop split over threads in contiguous chunks, timed.

#include "subdivkit/core/parallel.h"

#include <chrono>
#include <cstddef>

namespace subdivkit::bench {

/// Runs fn(i) for i in [0, n) over `threads` threads, one contiguous chunk of about n / threads
/// each (core::parallel_for); returns seconds.
template <class F>
double timed_parallel(std::size_t n, int threads, F&& fn) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t workers = static_cast<std::size_t>(threads > 1 ? threads : 1);
    core::parallel_for(n, (n + workers - 1) / workers, threads,
                       [&](std::size_t begin, std::size_t end) {
                           for (std::size_t i = begin; i < end; ++i) fn(i);
                       });
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace subdivkit::bench
