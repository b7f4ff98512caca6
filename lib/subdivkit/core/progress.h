#pragma once
// How long library work says how far it has got: the library reports, the caller shows. The
// library never prints; the CLI turns the reports into a line on a terminal
// (apps/subdivkit/progress.h), other callers ignore them or log them as they like.
//
// Use: an options struct holds a `core::ProgressFn progress;` (empty: no reports, no cost
// beyond a test). The work opens one `ProgressStage` per stage it knows the size of and
// advances it as units finish, from any thread:
//     core::ProgressStage stage(opts.progress, "tiles traced", tiles);
//     core::parallel_for(tiles, 1, threads, [&](std::size_t b, std::size_t e) {
//         ...;
//         stage.advance(e - b);
//     });

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string_view>
#include <utility>

namespace subdivkit::core {

/// A report: `stage` says what is counted ("meshes", "tiles traced", "configurations"),
/// `done` of `total` are finished. Calls for one stage come one at a time (never
/// concurrently), `done` rising from 0 to `total`; the last call of a stage that ran to its end
/// has done == total. A callback must not throw and should return quickly (it may be called
/// from a worker thread).
/// A stage whose size is not a count of units (an iterative solve) counts what it has gained
/// of what it needs (a solve to a tolerance: tenths of a decade of residual) and may add a live
/// detail to the stage after progress_detail_separator ("solve\titeration 12, residual
/// 3.2e-03"): the text before it names the stage, the text after it is shown with the count.
using ProgressFn =
    std::function<void(std::string_view stage, std::uint64_t done, std::uint64_t total)>;

inline constexpr char progress_detail_separator = '\t';

/// One stage's counter over a ProgressFn; advance() is safe from several threads. Reports
/// 0/total when made, and then after each advance, except that an advance finding another
/// thread in the callback skips its report (the next one includes its count); reaching the
/// total always reports. With an empty ProgressFn, nothing is called.
class ProgressStage {
public:
    /// `stage` must outlive this (a string literal, as a rule).
    ProgressStage(ProgressFn report, std::string_view stage, std::uint64_t total)
        : report_(std::move(report)), stage_(stage), total_(total) {
        if (report_) report_(stage_, 0, total_);
    }
    ProgressStage(const ProgressStage&) = delete;
    ProgressStage& operator=(const ProgressStage&) = delete;

    void advance(std::uint64_t n = 1) {
        if (!report_) return;
        const std::uint64_t done = done_.fetch_add(n) + n;
        if (done >= total_) {
            const std::lock_guard lock(mutex_);
            // Report the end once, after every earlier report (they hold the lock).
            if (!finished_) report_(stage_, total_, total_);
            finished_ = true;
            return;
        }
        std::unique_lock lock(mutex_, std::try_to_lock);
        if (!lock.owns_lock() || finished_) return;
        // Monotonic: a report that came late says no less than the one before it.
        const std::uint64_t now = done_.load();
        if (now <= last_ || now >= total_) return;
        last_ = now;
        report_(stage_, now, total_);
    }

private:
    ProgressFn report_;
    std::string_view stage_;
    std::uint64_t total_ = 0;
    std::atomic<std::uint64_t> done_{0};
    std::mutex mutex_;
    std::uint64_t last_ = 0;
    bool finished_ = false;
};

}  // namespace subdivkit::core
