#pragma once
// The peer comparison: our operators against OpenSubdiv, CGAL and OpenMesh on the same sphere,
// in one run on one machine (README, Performance), driven by tests/bench/peers_bench.cpp (its
// Google Benchmark suite and the --table the README quotes). The OpenSubdiv and OpenMesh
// contestants run the compare module's wrappers (compare/references.h).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace subdivkit::bench::peers {

/// What a contestant's output was checked against.
struct Check {
    std::uint64_t faces = 0;        ///< triangles in the output
    bool closed = false;            ///< every edge in exactly two triangles, opposite ways, χ = 2
    double max_radial_error = 0.0;  ///< max | ‖p − c‖ − r | over the vertices
    bool ok = false;                ///< faces as expected, closed, on the sphere
    std::string note;               ///< what failed, if anything
};

/// One way of producing the level-L sphere (midpoint 1→4 with normalisation unless named).
struct Contestant {
    std::string key;     ///< short id, used to run it in a fresh process
    std::string name;    ///< for the table
    std::string scheme;  ///< "1to4", "1to3", "normals" or "copy": what its faces are
    std::function<void(int level)> prepare;  ///< untimed set-up (may be empty)
    std::function<void(int level)> run;      ///< the timed work
    std::function<Check(int level)> check;   ///< untimed verification of the last run
    std::function<void()> release;           ///< frees the output (untimed)
};

/// Every contestant, ours first. Each keeps its own output between `run` and `release`.
std::vector<Contestant> contestants();

struct Measurement {
    std::string key, name, scheme;
    int level = 0;
    std::uint64_t faces = 0;
    double warm_ms = 0.0;  ///< median wall time over the repeats in this process (memory reused)
    double cold_ms = 0.0;  ///< wall time of one run in a fresh process (0 when not measured)
    /// The same as process CPU time (user + system, so page faults count): what the ratios
    /// use, since it does not grow when other work shares the machine. Two-thread runs are
    /// compared by wall time.
    double warm_cpu_ms = 0.0, cold_cpu_ms = 0.0;
    std::uint64_t peak_bytes = 0;  ///< resident memory the run added, fresh process
    Check check;
};

struct PeerOptions {
    std::vector<int> levels{6, 8, 9, 10};
    int repeats = 5;
    bool cold = true;  ///< also run each contestant once in a fresh process
    std::string only;  ///< comma-separated keys; empty for all
    /// argv of a fresh process that runs `key` at `level` once and prints its line
    /// (`run_cold_child`); required when `cold` is set.
    std::function<std::vector<std::string>(const std::string& key, int level)> cold_command;
    std::function<void(const std::string&)> progress;  ///< optional, one line per measurement
};

/// Runs the table. \throw core::InvalidInput for an unknown key or a level above 11.
std::vector<Measurement> run_peers(const PeerOptions& opts);

/// The child side of a cold measurement: prepare, run once, check; prints one line
/// "peer-cold <ms> <cpu ms> <peak bytes> <faces> <ok>". Returns the exit status.
int run_cold_child(const std::string& key, int level);

/// Markdown: the measurements, then the targets' ratios (ours / peer) per level.
std::string format_table(const std::vector<Measurement>& rows);

}  // namespace subdivkit::bench::peers
