#include "resumable.h"

#include "interrupt.h"
#include "progress.h"

#include "subdivkit/core/error.h"
#include "subdivkit/sweep/journal.h"
#include "subdivkit/sweep/run.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include <unistd.h>

namespace subdivkit::cli {

void add_resume_options(CLI::App* cmd, bool& resume, int* threads) {
    cmd->add_flag("--resume", resume,
                  "Append each configuration's rows to -o as it finishes (CSV with the sweep "
                  "columns config, part, worker, t_config_ms) and skip those already there");
    if (threads)
        cmd->add_option("--threads", *threads,
                        "With --resume: configurations run at once (default: all cores)");
}

std::string run_resumable(const sweep::Plan& plan, const std::string& output, int threads) {
    if (output.empty())
        core::fail<core::InvalidInput>("--resume needs -o FILE: the rows file it appends to");
    if (threads < 0) core::fail<core::InvalidInput>("--threads ", threads, " is negative");
    const int n = threads > 0 ? threads
                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const PendingOutput pending(output);
    sweep::Journal journal(plan, output, true);
    const bool tty = ::isatty(STDERR_FILENO) != 0;
    const auto failures = sweep::run_missing(plan, journal, n, [&](const sweep::Progress& p) {
        if (!tty) return;
        const double rate = p.seconds > 0 ? static_cast<double>(p.ran) / p.seconds : 0.0;
        const std::string left = rate > 0
                                     ? format_duration(static_cast<double>(p.to_run - p.ran) / rate)
                                     : "?";
        fmt::print(stderr, "\r{}: {}/{} done, {} failed, {:.1f}/min, {} left  ", plan.kind, p.done,
                   p.total, p.failed, rate * 60, left);
        std::fflush(stderr);
    });
    if (tty) fmt::print(stderr, "\n");
    journal.finish();
    fmt::print("wrote {}: {} of {} configurations ({} were in the file already)\n", output,
               journal.n_done(), plan.keys.size(), journal.resumed());
    if (!failures.empty()) {
        std::string what;
        for (const auto& f : failures) {
            fmt::print(stderr, "  FAILED {}: {}\n", plan.keys[f.index], f.reason);
            what += (what.empty() ? "" : ", ") + plan.keys[f.index];
        }
        throw std::runtime_error(fmt::format(
            "{} of {} configurations failed ({}); the rest is in {}, and --resume retries them",
            failures.size(), plan.keys.size(), what, output));
    }
    return journal.text();
}

}  // namespace subdivkit::cli
