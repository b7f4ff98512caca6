#pragma once
// The ctest smoke run of a benchmark suite (bench.<name>; tests/bench/CMakeLists.txt sets
// SUBDIVKIT_BENCH_SMOKE) runs every case once. A case's own MinTime overrides the smoke run's
// --benchmark_min_time=0, so a suite that sets one passes it through min_time().

#include <cstdlib>

namespace subdivkit::bench {

inline bool smoke_run() { return std::getenv("SUBDIVKIT_BENCH_SMOKE") != nullptr; }

/// `seconds`, or in a smoke run a time one iteration always exceeds.
inline double min_time(double seconds) { return smoke_run() ? 1e-9 : seconds; }

}  // namespace subdivkit::bench
