#pragma once
// `--resume` for stress, compare and bench: the command's sweep (sweep/plan.h) run on this
// machine's threads, each configuration's rows appended to the output as it finishes, the
// ones the file already holds skipped (sweep/journal.h: the same rows file the Python
// package's process-pool and Dask backends write).

#include "subdivkit/sweep/plan.h"

#include <CLI/CLI.hpp>

#include <string>

namespace subdivkit::cli {

/// Adds `--resume` and `--threads` (when the command has none yet: pass nullptr for it).
void add_resume_options(CLI::App* cmd, bool& resume, int* threads);

/// Runs the configurations `output` lacks on `threads` threads (0: every core), showing
/// progress on a terminal (done, failed, rate, time left), then rewrites `output` with the
/// rows in plan order and prints a summary. Returns the file's text.
/// \throw core::InvalidInput for an empty output path or a file of another sweep;
///        std::runtime_error naming the configurations that failed (after writing the rest).
std::string run_resumable(const sweep::Plan& plan, const std::string& output, int threads);

}  // namespace subdivkit::cli
