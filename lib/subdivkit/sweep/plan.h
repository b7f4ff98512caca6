#pragma once
// A sweep: a list of independent configurations (what `stress`, `compare` and `bench` iterate),
// each of which runs on its own and yields CSV rows. The commands' modules build their plan
// (stress::sweep_plan, compare::sweep_plan, compare::bench_plan); the CLI runs it on threads
// (run_missing) and the Python package on a process pool or a Dask cluster, and both record the
// rows in the same Journal, so every front end writes the same file.

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace subdivkit::sweep {

struct Plan {
    std::string kind;                  ///< "stress", "compare" or "bench"
    std::vector<std::string> columns;  ///< the CSV columns of the rows `run` returns
    /// One per configuration, in report order: unique, non-empty, without ',', '"' or newlines.
    std::vector<std::string> keys;
    /// Runs configuration i and returns its rows as CSV lines (no newline), in report order.
    /// Safe to call from several threads at once.
    std::function<std::vector<std::string>(std::size_t)> run;
};

/// \throw core::InvalidInput for an empty plan, an empty, repeated or unprintable key, or no run.
void validate(const Plan& plan);

/// The columns a sweep appends to every row: the configuration's key, the row's place in it
/// ("k/n"; "0/0" for a configuration without rows), who measured it ("host:pid" or the Dask
/// worker's address) and the configuration's wall time in milliseconds. `worker` and the
/// columns named "t_..." are the timings; every other column is the same whoever ran it.
std::span<const std::string_view> sweep_columns();

/// The header line of a sweep's rows file (plan columns, then sweep columns), no newline.
std::string header(const Plan& plan);

/// True for the columns that depend on who ran a configuration and when: "worker" and "t_*".
bool is_timing_column(std::string_view name);

/// Configuration i's rows with the sweep columns appended, one line each ending in '\n'. A
/// configuration without rows gets one line with empty plan columns and part "0/0", so that
/// the file still records it as done.
std::string block(const Plan& plan, std::size_t i, const std::vector<std::string>& rows,
                  std::string_view worker, double ms);

/// "host:pid" of this process.
std::string this_worker();

}  // namespace subdivkit::sweep
