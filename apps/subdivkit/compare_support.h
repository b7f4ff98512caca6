#pragma once
// What compare and bench share: the memory check of a sweep, and running
// tools/plot_compare.py (matplotlib, Debian's /usr/bin/python3) on a CSV file.

#include "subdivkit/compare/sweep.h"

#include <filesystem>
#include <string>

namespace subdivkit::cli {

/// Throws core::InvalidInput before anything is allocated when the deepest mesh of the sweep
/// would have more than 2³⁰ faces or not fit in the available memory.
void require_sweep_memory(const compare::SweepOptions& opts);

/// The plotting script: $SUBDIVKIT_PLOT_SCRIPT if set, else plot_compare.py in data_dir()
/// (installed from tools/plot_compare.py).
std::filesystem::path plot_script_path();

/// `/usr/bin/python3 plot_compare.py <mode> <csv> <png>` with mode "compare" or "pareto".
/// The CSV is written first by the caller. \throw core::IOError when the script is missing or
/// fails (its message is on stderr), or the PNG was not written.
void run_plot(const std::string& mode, const std::filesystem::path& csv,
              const std::filesystem::path& png);

/// A temporary file name next to `near` (same folder), unique to this process.
std::filesystem::path temporary_path(const std::filesystem::path& near, const std::string& suffix);

}  // namespace subdivkit::cli
