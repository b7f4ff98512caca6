#pragma once
// Progress of a long command on a terminal: one line on stderr, rewritten in place, saying what
// is being done, how far it is (done / total) and the time left at the rate so far, e.g.
//   compare: 14/27 meshes, 52 %, about 1 min 10 s left
// Only when stderr is a terminal (isatty); silent for pipes and files, so scripts, logs and the
// tests see nothing. Redrawn at most 10 times a second; the line is cleared when done.

#include <chrono>
#include <cstdint>
#include <string>

namespace subdivkit::cli {

/// A duration as a person reads it: "42 s", "3 min 5 s", "2 h 10 min".
std::string format_duration(double seconds);

class Progress {
public:
    /// `what`: the command or stage; `unit`: what is counted, plural ("meshes", "tiles").
    Progress(std::string what, std::string unit, std::uint64_t total);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// `n` more are done.
    void advance(std::uint64_t n = 1);

    /// The line as it would be drawn after `done` of `total` in `elapsed` seconds (for tests
    /// and for drawing).
    static std::string line(const std::string& what, const std::string& unit,
                            std::uint64_t done, std::uint64_t total, double elapsed_s);

private:
    void draw(bool force);

    std::string what_, unit_;
    std::uint64_t total_ = 0, done_ = 0;
    bool enabled_ = false;
    std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace subdivkit::cli
