// core::parallel_for: every index once, chunks fixed by count and grain alone, the lowest
// failing chunk's exception whatever the thread count, and real concurrency.

#include "subdivkit/core/parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace subdivkit {
namespace {

using Chunks = std::vector<std::pair<std::size_t, std::size_t>>;

Chunks chunks_seen(std::size_t n, std::size_t grain, int threads) {
    Chunks seen;
    std::mutex m;
    core::parallel_for(n, grain, threads, [&](std::size_t begin, std::size_t end) {
        const std::lock_guard lock(m);
        seen.emplace_back(begin, end);
    });
    std::sort(seen.begin(), seen.end());
    return seen;
}

TEST(ParallelFor, ChunksAreFixedByCountAndGrainAlone) {
    // By hand: n = 10, grain 4 gives [0, 4), [4, 8), [8, 10) for any thread count.
    const Chunks expected{{0, 4}, {4, 8}, {8, 10}};
    for (int threads : {1, 2, 3, 8}) EXPECT_EQ(chunks_seen(10, 4, threads), expected) << threads;
    EXPECT_TRUE(chunks_seen(0, 4, 2).empty());
    EXPECT_EQ(chunks_seen(3, 0, 2), (Chunks{{0, 1}, {1, 2}, {2, 3}}));  // grain 0 counts as 1
}

TEST(ParallelFor, EveryIndexRunsExactlyOnce) {
    for (std::size_t n : {std::size_t{1}, std::size_t{7}, std::size_t{4099}})
        for (std::size_t grain : {std::size_t{1}, std::size_t{3}, std::size_t{1000}})
            for (int threads : {0, 1, 2, 5}) {
                std::vector<std::atomic<int>> hits(n);
                core::parallel_for(n, grain, threads, [&](std::size_t begin, std::size_t end) {
                    for (std::size_t i = begin; i < end; ++i) hits[i].fetch_add(1);
                });
                for (std::size_t i = 0; i < n; ++i)
                    ASSERT_EQ(hits[i].load(), 1) << "n " << n << " grain " << grain << " threads "
                                                 << threads << " index " << i;
            }
}

TEST(ParallelFor, PerChunkSumsCombineToTheSameBitsOnAnyThreadCount) {
    // A floating-point sum depends on its order: summed per chunk and combined in chunk order
    // it must be the same double for every thread count.
    const std::size_t n = 100000, grain = 997;
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i)
        x[i] = 1.0 / static_cast<double>(i + 1) * ((i % 3) ? 1 : -1e-3);
    auto sum = [&](int threads) {
        std::vector<double> partial((n + grain - 1) / grain, 0.0);
        core::parallel_for(n, grain, threads, [&](std::size_t begin, std::size_t end) {
            double s = 0;
            for (std::size_t i = begin; i < end; ++i) s += x[i];
            partial[begin / grain] = s;
        });
        double total = 0;
        for (double p : partial) total += p;
        return total;
    };
    const double one = sum(1);
    for (int threads : {2, 3, 7}) EXPECT_EQ(sum(threads), one) << threads;
}

TEST(ParallelFor, TheLowestFailingChunkIsReportedAndEveryChunkStillRuns) {
    for (int threads : {1, 2, 4}) {
        std::atomic<int> ran{0};
        try {
            core::parallel_for(20, 2, threads, [&](std::size_t begin, std::size_t) {
                ++ran;
                if (begin == 14 || begin == 6)
                    throw std::runtime_error("chunk at " + std::to_string(begin));
            });
            FAIL() << "no exception";
        } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "chunk at 6") << threads;
        }
        EXPECT_EQ(ran.load(), 10) << threads;
    }
}

TEST(ParallelFor, TwoThreadsRunTwoChunksAtOnce) {
    // Chunk 0 waits for chunk 1 to start: with one thread it would wait until the deadline.
    std::atomic<bool> second_started{false};
    bool first_saw_second = false;
    core::parallel_for(2, 1, 2, [&](std::size_t begin, std::size_t) {
        if (begin == 1) {
            second_started = true;
            return;
        }
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (!second_started && std::chrono::steady_clock::now() < deadline)
            std::this_thread::yield();
        first_saw_second = second_started;
    });
    EXPECT_TRUE(first_saw_second);
}

}  // namespace
}  // namespace subdivkit
