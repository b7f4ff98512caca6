#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/core.h>

namespace subdivkit::cli {

std::string format_duration(double seconds) {
    const auto s = static_cast<long long>(std::llround(std::max(0.0, seconds)));
    if (s < 60) return fmt::format("{} s", s);
    if (s < 3600) return fmt::format("{} min {} s", s / 60, s % 60);
    return fmt::format("{} h {} min", s / 3600, (s % 3600) / 60);
}

Progress::Progress(std::string what, std::string unit, std::uint64_t total)
    : what_(std::move(what)), unit_(std::move(unit)), total_(total),
      enabled_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {
    draw(true);
}

Progress::~Progress() {
    if (enabled_) {
        std::fputs("\r\033[K", stderr);  // clear the line
        std::fflush(stderr);
    }
}

void Progress::advance(std::uint64_t n) {
    done_ += n;
    draw(done_ == total_);
}

std::string Progress::line(const std::string& what, const std::string& unit, std::uint64_t done,
                           std::uint64_t total, double elapsed_s) {
    std::string out = fmt::format("{}: {}/{} {}", what, done, total, unit);
    if (total > 0) out += fmt::format(", {} %", done * 100 / total);
    // The time left at the rate so far, once there is a rate to go by.
    if (done > 0 && done < total && elapsed_s > 0.0)
        out += ", about " +
               format_duration(elapsed_s / static_cast<double>(done) * static_cast<double>(total - done)) +
               " left";
    return out;
}

void Progress::draw(bool force) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "\r\033[K%s", line(what_, unit_, done_, total_, elapsed).c_str());
    std::fflush(stderr);
}

}  // namespace subdivkit::cli
