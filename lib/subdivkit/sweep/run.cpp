// The in-process backend: a shared counter hands out the missing configurations to threads.

#include "subdivkit/sweep/run.h"

#include "subdivkit/core/error.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <new>
#include <thread>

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
    std::atomic<std::size_t> next{0};
    std::mutex mutex;  // guards the journal, failures, progress and the first I/O error
    std::vector<Failure> failures;
    std::exception_ptr io_error;
    Progress progress{journal.n_done(), 0, plan.keys.size(), 0, todo.size(), 0};
    auto body = [&] {
        for (std::size_t k; (k = next.fetch_add(1)) < todo.size();) {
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
            if (io_error) return;
            if (reason.empty()) {
                try {
                    journal.record(i, std::move(block_text));
                } catch (...) {
                    io_error = std::current_exception();
                    next = todo.size();
                    return;
                }
                ++progress.done;
            } else {
                failures.push_back({i, reason});
                ++progress.failed;
            }
            ++progress.ran;
            progress.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (on_progress) on_progress(progress);
        }
    };
    std::vector<std::thread> pool;
    const int extra = std::max(0, std::min<int>(threads, static_cast<int>(todo.size())) - 1);
    for (int t = 0; t < extra; ++t) pool.emplace_back(body);
    body();
    for (auto& t : pool) t.join();
    if (io_error) std::rethrow_exception(io_error);
    std::sort(failures.begin(), failures.end(),
              [](const Failure& a, const Failure& b) { return a.index < b.index; });
    return failures;
}

}  // namespace subdivkit::sweep
