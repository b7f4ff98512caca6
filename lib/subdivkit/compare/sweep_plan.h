#pragma once
// compare's scheme × base × level sweep as a sweep::Plan: one configuration per scheme × base.

#include "subdivkit/compare/sweep.h"
#include "subdivkit/sweep/plan.h"

namespace subdivkit::compare {

/// One configuration per scheme × base, in run_sweep's order (scheme, then base), each
/// yielding the CSV rows (report.h's csv_row) of its levels min_level..max_level: the same
/// rows run_sweep gives for that pair. `on_row` is not called. The plan holds a copy of `opts`.
/// \throw core::InvalidInput as run_sweep.
sweep::Plan sweep_plan(const SweepOptions& opts);

}  // namespace subdivkit::compare
