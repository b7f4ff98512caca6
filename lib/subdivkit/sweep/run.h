#pragma once
// Running a sweep's missing configurations in this process, on threads (the CLI's backend;
// the Python package adds a process pool and Dask, python_bindings/subdivkit/sweep.py).

#include "subdivkit/sweep/journal.h"
#include "subdivkit/sweep/plan.h"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace subdivkit::sweep {

struct Progress {
    std::size_t done = 0;    ///< configurations in the journal, resumed ones included
    std::size_t failed = 0;  ///< configurations that threw
    std::size_t total = 0;
    std::size_t ran = 0;     ///< configurations finished by this run (done or failed)
    std::size_t to_run = 0;  ///< configurations this run set out to do
    double seconds = 0;      ///< since this run started
};

struct Failure {
    std::size_t index = 0;
    std::string reason;
};

/// Runs every configuration the journal does not hold yet on `threads` threads, recording
/// each one's block as it finishes, and calls `on_progress` (from the thread that finished,
/// one call at a time) after each. A configuration that throws is not retried (the same input
/// fails the same way): it is returned as failed with the exception's message, and the others
/// still run. \throw core::InvalidInput for threads < 1; core::IOError when the journal
/// cannot be written (the sweep stops).
std::vector<Failure> run_missing(const Plan& plan, Journal& journal, int threads,
                                 const std::function<void(const Progress&)>& on_progress = {});

}  // namespace subdivkit::sweep
