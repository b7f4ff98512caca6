#pragma once
// What `render` (method radiosity) and `radiosity` print about a solve (its progress goes
// through cli::Progress like every other command's).

#include "subdivkit/radiosity/radiosity.h"

namespace subdivkit::cli {

/// Prints the solve's figures: patches, rays, form-factor checks, iterations, energy, times.
void print_radiosity_stats(const radiosity::SolveStats& stats);

}  // namespace subdivkit::cli
