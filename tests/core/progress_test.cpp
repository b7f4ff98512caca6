// core::ProgressStage: what a caller of the library sees through a ProgressFn — 0/total first,
// then rising counts, the end exactly once, never two calls at a time — from one thread and
// from parallel_for's workers.

#include "subdivkit/core/progress.h"
#include "subdivkit/core/parallel.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

using namespace subdivkit;

namespace {

struct Call {
    std::string stage;
    std::uint64_t done = 0, total = 0;
};

/// Records the calls and how many ran at once.
struct Recorder {
    std::mutex mutex;
    std::vector<Call> calls;
    std::atomic<int> inside{0};
    int most_inside = 0;

    core::ProgressFn fn() {
        return [this](std::string_view stage, std::uint64_t done, std::uint64_t total) {
            const int now = ++inside;
            {
                const std::lock_guard lock(mutex);
                most_inside = std::max(most_inside, now);
                calls.push_back({std::string(stage), done, total});
            }
            --inside;
        };
    }
};

/// The properties ProgressFn promises (core/progress.h), for a stage that ran to its end.
void expect_well_formed(const std::vector<Call>& calls, std::uint64_t total) {
    ASSERT_FALSE(calls.empty());
    EXPECT_EQ(calls.front().done, 0u);
    EXPECT_EQ(calls.back().done, total);
    std::size_t ends = 0;
    for (std::size_t i = 0; i < calls.size(); ++i) {
        EXPECT_EQ(calls[i].stage, "items");
        EXPECT_EQ(calls[i].total, total);
        EXPECT_LE(calls[i].done, total);
        if (i > 0) {
            EXPECT_GT(calls[i].done, calls[i - 1].done) << "call " << i;
        }
        ends += calls[i].done == total;
    }
    EXPECT_EQ(ends, 1u);
}

}  // namespace

TEST(ProgressStage, OneThreadReportsEveryStepAndTheEndOnce) {
    Recorder r;
    {
        core::ProgressStage stage(r.fn(), "items", 5);
        for (int i = 0; i < 5; ++i) stage.advance();
    }
    expect_well_formed(r.calls, 5);
    EXPECT_EQ(r.calls.size(), 6u);  // 0, 1, …, 5: nothing contends, nothing is skipped
    // Advancing past the end reports nothing more.
    const std::size_t before = r.calls.size();
    {
        core::ProgressStage stage(r.fn(), "items", 2);
        stage.advance(3);
        stage.advance();
    }
    EXPECT_EQ(r.calls.size(), before + 2);  // 0/2 and 2/2
    EXPECT_EQ(r.calls.back().done, 2u);
}

TEST(ProgressStage, WorkersNeverReportAtOnceAndTheEndComesLast) {
    for (int threads : {2, 4, 8}) {
        SCOPED_TRACE(threads);
        Recorder r;
        const std::uint64_t n = 20000;
        {
            core::ProgressStage stage(r.fn(), "items", n);
            core::parallel_for(n, 7, threads,
                               [&](std::size_t b, std::size_t e) { stage.advance(e - b); });
        }
        expect_well_formed(r.calls, n);
        EXPECT_EQ(r.most_inside, 1);
    }
}

// Negative control of expect_well_formed: a sequence with the end twice, or going back, fails.
TEST(ProgressStage, TheCheckCatchesBadSequences) {
    const std::vector<std::vector<Call>> bad = {
        {{"items", 0, 3}, {"items", 3, 3}, {"items", 3, 3}},
        {{"items", 0, 3}, {"items", 2, 3}, {"items", 1, 3}, {"items", 3, 3}},
        {{"items", 1, 3}, {"items", 3, 3}},
    };
    for (const auto& calls : bad) {
        ::testing::TestPartResultArray failures;
        {
            ::testing::ScopedFakeTestPartResultReporter reporter(
                ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD,
                &failures);
            expect_well_formed(calls, 3);
        }
        EXPECT_GT(failures.size(), 0);
    }
}

// Calling an empty std::function throws std::bad_function_call: an empty ProgressFn must be
// skipped, not called.
TEST(ProgressStage, AnEmptyFunctionIsSkipped) {
    EXPECT_NO_THROW({
        core::ProgressStage stage(core::ProgressFn{}, "items", 3);
        stage.advance();
        stage.advance(2);
    });
}
