#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include <fmt/core.h>

namespace subdivkit::cli {

std::string format_duration(double seconds) {
    const auto s = static_cast<long long>(std::llround(std::max(0.0, seconds)));
    if (s < 60) return fmt::format("{} s", s);
    if (s < 3600) return fmt::format("{} min {} s", s / 60, s % 60);
    return fmt::format("{} h {} min", s / 3600, (s % 3600) / 60);
}

Progress::Progress(std::string command)
    : command_(std::move(command)), enabled_(isatty(STDERR_FILENO) == 1),
      stage_start_(std::chrono::steady_clock::now()), last_draw_(stage_start_) {}

Progress::~Progress() { finish(); }

void Progress::finish() {
    const std::lock_guard lock(mutex_);
    if (!drawn_) return;
    std::fputs("\r\033[K", stderr);  // clear the line
    std::fflush(stderr);
    drawn_ = false;
}

core::ProgressFn Progress::sink() {
    if (!enabled_) return {};
    return [this](std::string_view stage, std::uint64_t done, std::uint64_t total) {
        report(stage, done, total);
    };
}

void Progress::report(std::string_view stage, std::uint64_t done, std::uint64_t total) {
    if (!enabled_) return;
    const std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    // A live detail after the separator is part of the line, not of the stage's name.
    const std::string_view name = stage.substr(0, stage.find(core::progress_detail_separator));
    const bool restart = name != stage_ || done < last_done_;
    if (restart) {
        stage_ = name;
        stage_start_ = now;
    }
    last_done_ = done;
    // A stage's first and last reports are always drawn; the rest at most every 100 ms.
    if (!restart && done != total && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    drawn_ = true;
    const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
    std::fprintf(stderr, "\r\033[K%s", line(command_, stage, done, total, elapsed).c_str());
    std::fflush(stderr);
}

std::string Progress::line(std::string_view command, std::string_view stage, std::uint64_t done,
                           std::uint64_t total, double elapsed_s) {
    const auto tab = stage.find(core::progress_detail_separator);
    std::string out = fmt::format("{}: {} {}/{}", command, stage.substr(0, tab), done, total);
    if (total > 0) out += fmt::format(", {} %", done * 100 / total);
    // The time left at the rate so far, once there is a rate to go by.
    if (done > 0 && done < total && elapsed_s > 0.0)
        out += ", about " +
               format_duration(elapsed_s / static_cast<double>(done) *
                               static_cast<double>(total - done)) +
               " left";
    if (tab != std::string_view::npos) out += fmt::format(", {}", stage.substr(tab + 1));
    return out;
}

}  // namespace subdivkit::cli
