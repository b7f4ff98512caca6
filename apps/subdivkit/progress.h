#pragma once
// Progress of a long command on a terminal: one line on stderr, rewritten in place, saying what
// is being done, how far it is (done / total) and the time left at the stage's rate so far:
//   compare: meshes 14/27, 52 %, about 1 min 10 s left
//   render: tiles traced 40/256, 15 %, about 3 s left
//   radiosity: solve 23/40, 57 %, about 2 s left, iteration 12, residual 3.2e-03, unshot 1.1e-02
// Only when stderr is a terminal (isatty); silent for pipes and files, so scripts, logs and the
// tests see nothing. Redrawn at most 10 times a second (a stage's start and end always); the
// line is cleared by finish() or when the Progress ends: call finish() before printing to
// stdout (the same terminal), so the command's own output starts on a clean line.
//
// The reports come from the library through core::ProgressFn (core/progress.h): pass sink()
// into the options' `progress` field. A command's own loops call report() directly.

#include "subdivkit/core/progress.h"

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

namespace subdivkit::cli {

/// A duration as a person reads it: "42 s", "3 min 5 s", "2 h 10 min".
std::string format_duration(double seconds);

class Progress {
public:
    /// `command`: the line's prefix ("compare", "render").
    explicit Progress(std::string command);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// True when stderr is a terminal: reports are drawn.
    bool enabled() const { return enabled_; }

    /// A ProgressFn drawing into this line; empty when not enabled (the library then skips its
    /// reports). Valid while this Progress lives.
    core::ProgressFn sink();

    /// `done` of `total` `stage` units finished (thread-safe). A new stage name, or done
    /// going back, restarts the time-left estimate.
    void report(std::string_view stage, std::uint64_t done, std::uint64_t total);

    /// Clears the line; later reports draw it again.
    void finish();

    /// The line as drawn for `done` of `total` after `elapsed_s` seconds in the stage (its
    /// detail, after core::progress_detail_separator, at the end).
    static std::string line(std::string_view command, std::string_view stage, std::uint64_t done,
                            std::uint64_t total, double elapsed_s);

private:
    std::string command_;
    bool enabled_ = false;
    std::mutex mutex_;
    std::string stage_;
    std::uint64_t last_done_ = 0;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point stage_start_, last_draw_;
};

}  // namespace subdivkit::cli
