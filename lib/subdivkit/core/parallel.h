#pragma once
// The toolkit's one way of running a loop on several threads (raster vertices and tiles, the
// stress configurations, the direct sphere path's last level). Deterministic by construction:
// the indices are cut into chunks that depend only on the count and the grain, never on the
// thread count, so anything computed per chunk and combined in chunk order comes out the same
// for any number of threads; a failure is reported the same way too (the lowest failing
// chunk's exception).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace subdivkit::core {

/// Calls `body(begin, end)` for the chunks [k·grain, min((k + 1)·grain, n)) of [0, n), k = 0,
/// 1, …, each chunk exactly once and on one thread. Up to `threads` workers (the calling
/// thread is one; no more than there are chunks) take the chunks in increasing order as they
/// become free, so chunks run concurrently and finish in any order: the body must only write
/// what its own indices own. Every chunk runs even when some throw; then the exception of the
/// lowest-numbered throwing chunk is rethrown, whatever the thread count.
/// `threads` < 1 counts as 1; `grain` 0 as 1.
template <class Body>
void parallel_for(std::size_t n, std::size_t grain, int threads, Body&& body) {
    grain = std::max<std::size_t>(grain, 1);
    const std::size_t chunks = n / grain + (n % grain != 0);
    std::atomic<std::size_t> next{0};
    std::mutex error_mutex;
    std::exception_ptr error;
    std::size_t error_chunk = chunks;
    auto worker = [&] {
        for (std::size_t k; (k = next.fetch_add(1)) < chunks;) {
            try {
                body(k * grain, std::min(n, (k + 1) * grain));
            } catch (...) {
                const std::lock_guard lock(error_mutex);
                if (k < error_chunk) {
                    error_chunk = k;
                    error = std::current_exception();
                }
            }
        }
    };
    const std::size_t workers =
        std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), chunks);
    if (workers <= 1) {
        worker();
    } else {
        std::vector<std::thread> pool;
        pool.reserve(workers - 1);
        try {
            for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(worker);
        } catch (const std::system_error&) {
            // No more threads to be had: the workers that started (and this one) do it all.
        }
        worker();
        for (auto& t : pool) t.join();
    }
    if (error) std::rethrow_exception(error);
}

}  // namespace subdivkit::core
