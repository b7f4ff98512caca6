#pragma once
// What `render` (method radiosity) and `radiosity` print about a solve, and the progress line
// they show on a terminal.

#include "subdivkit/radiosity/radiosity.h"

#include <functional>

namespace subdivkit::cli {

/// Prints the solve's figures: patches, rays, form-factor checks, iterations, energy, times.
void print_radiosity_stats(const radiosity::SolveStats& stats);

/// A progress callback that rewrites one stderr line (iteration, residual, unshot energy)
/// when stderr is a terminal, and does nothing otherwise.
std::function<void(const radiosity::Iteration&)> progress_printer();

/// Ends the progress line, if one was drawn.
void end_progress();

}  // namespace subdivkit::cli
