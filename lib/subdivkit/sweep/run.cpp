// The in-process backend: core::parallel_for hands out the missing configurations to threads.

#include "subdivkit/sweep/run.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/parallel.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <new>

namespace subdivkit::sweep {

std::vector<Failure> run_missing(const Plan& plan, Journal& journal, int threads,
                                 const std::function<void(const Progress&)>& on_progress) {
    validate(plan);
    if (threads < 1)
        core::fail<core::InvalidInput>(plan.kind, " sweep: threads ", threads, " is below 1");
    if (journal.size() != plan.keys.size())
        core::fail<core::InvalidInput>(plan.kind, " sweep: the journal is another plan's");
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < plan.keys.size(); ++i)
        if (!journal.done(i)) todo.push_back(i);

    const auto t0 = std::chrono::steady_clock::now();
    const std::string worker = this_worker();
    std::mutex mutex;  // guards the journal, failures, progress and `stop`
    std::vector<Failure> failures;
    std::exception_ptr stop;  // the journal's I/O error (or on_progress's): the sweep stops
    Progress progress{journal.n_done(), 0, plan.keys.size(), 0, todo.size(), 0};
    // One configuration a chunk, handed out in order as threads become free.
    core::parallel_for(todo.size(), 1, threads, [&](std::size_t k, std::size_t) {
        {
            std::lock_guard lock(mutex);
            if (stop) return;
        }
        const std::size_t i = todo[k];
        std::string block_text, reason;
        try {
            const auto c0 = std::chrono::steady_clock::now();
            const auto rows = plan.run(i);
            const double ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - c0)
                    .count();
            block_text = block(plan, i, rows, worker, ms);
        } catch (const std::bad_alloc&) {
            reason = "out of memory";
        } catch (const std::exception& e) {
            reason = e.what();
        }
        std::lock_guard lock(mutex);
        if (stop) return;
        try {
            if (reason.empty()) {
                journal.record(i, std::move(block_text));
                ++progress.done;
            } else {
                failures.push_back({i, reason});
                ++progress.failed;
            }
            ++progress.ran;
            progress.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (on_progress) on_progress(progress);
        } catch (...) {
            stop = std::current_exception();
        }
    });
    if (stop) std::rethrow_exception(stop);
    std::sort(failures.begin(), failures.end(),
              [](const Failure& a, const Failure& b) { return a.index < b.index; });
    return failures;
}

}  // namespace subdivkit::sweep
