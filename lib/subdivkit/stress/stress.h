#pragma once
// Numerical stress test of the subdivision operators: every scheme × base × precision × placement
// refined level by level as deep as a face and memory budget allow, with every invariant of a
// sphere mesh checked at every level (see checks.h), and the deepest level at which all of them
// still hold.

#include "subdivkit/core/mesh.h"
#include "subdivkit/core/progress.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/split.h"
#include "subdivkit/sweep/plan.h"

#include <cstdint>
#include <string>
#include <vector>

namespace subdivkit::stress {

/// The working precision of the mesh's points.
enum class Precision { single, double_ };
std::string_view to_string(Precision p);  ///< "float", "double"
/// \throw core::InvalidInput naming the accepted names.
Precision parse_precision(std::string_view name);

/// Where the sphere sits: centre, radius, and a rotation of the base solid about the centre
/// (0 = none, k ≥ 1 = the k-th rotation drawn from the options' seed).
struct Placement {
    double radius = 1.0;
    OpenMesh::Vec3d centre{0.0, 0.0, 0.0};
    int rotation = 0;
    std::string name() const;  ///< e.g. "r=1e-06 c=(1e+06,1e+06,1e+06) rot=1"
};

struct StressOptions {
    std::vector<subdiv::Scheme> schemes{subdiv::Scheme::midpoint, subdiv::Scheme::centroid,
                                        subdiv::Scheme::incenter};
    std::vector<shapes::Base> bases{shapes::Base::tetrahedron, shapes::Base::octahedron,
                                    shapes::Base::icosahedron};
    std::vector<Precision> precisions{Precision::single, Precision::double_};
    std::vector<double> radii{1e-6, 1.0, 1e6};
    std::vector<OpenMesh::Vec3d> centres{{0.0, 0.0, 0.0}, {1e6, 1e6, 1e6}};
    int rotations = 1;                    ///< random rotations per (radius, centre), besides none
    std::uint64_t seed = 20240613;        ///< for the rotations (a fixed, portable generator)
    std::uint64_t max_faces = 4'194'304;  ///< no level beyond this many faces
    /// Bytes one configuration may hold (its float and double meshes and the checks' arrays);
    /// 0 = a share of the memory available when the run starts.
    std::uint64_t max_memory = 0;
    /// Self-intersection (CGAL PMP) runs on levels of at most this many faces.
    std::uint64_t self_intersection_faces = 20'000;
    int threads = 1;  ///< configurations run in parallel; the determinism pass uses another count
    /// A level's radial error passes when max |‖v − c‖ − r| / r ≤ tolerance · eps · (1 + ‖c‖∞ / r):
    /// a few roundings of the coordinates, whose spacing near c is eps · ‖c‖∞.
    double radial_tolerance = 4.0;
    /// "configurations" of the first run, then "configurations rerun" of the determinism run;
    /// optional (run_stress only).
    core::ProgressFn progress;
};

/// What one level of one configuration measured. Errors are in units of the working
/// precision's epsilon (2^-23 for float, 2^-52 for double).
struct LevelResult {
    int level = 0;
    std::uint64_t vertices = 0, faces = 0;
    double radial_eps = 0;        ///< max |‖v − c‖ − r| / r / eps
    double radial_limit_eps = 0;  ///< the pass limit for radial_eps
    std::size_t degenerate = 0;   ///< exactly zero-area faces (CGAL collinear)
    std::size_t inverted = 0;     ///< faces whose normal does not point away from the centre
    double min_angle_deg = 0;
    bool closed_manifold = false, oriented = false;
    long long euler = 0;
    long long self_intersections = -1;  ///< intersecting face pairs; −1 when not checked
    /// max ‖p_float − p_double‖ / r / eps_float over the same vertices (both precisions ran);
    /// −1 when not measured.
    double divergence_eps = -1;
    bool old_vertices_kept = true;  ///< the previous level's vertices are bit-identical
    bool deterministic = true;      ///< same bytes in the second run (other thread count)
    std::uint64_t hash = 0;         ///< FNV-1a of the points and corner indices
    std::string failure;            ///< why the level is unstable; empty when every check held
};

struct ConfigResult {
    subdiv::Scheme scheme{};
    shapes::Base base{};
    Precision precision{};
    Placement placement;
    std::vector<LevelResult> levels;
    int deepest_stable = -1;   ///< last level L with every level 0..L stable; −1 when none
    std::string next_failure;  ///< why level deepest_stable + 1 is not stable (or not run)
};

struct StressReport {
    StressOptions options;
    std::uint64_t max_memory = 0;  ///< the budget used per configuration
    std::vector<ConfigResult> configs;
    int threads_first = 1, threads_second = 1;
    std::size_t levels_checked = 0;
    double seconds = 0;
};

/// The placements the options ask for, in report order: radius, then centre, then rotation.
std::vector<Placement> placements(const StressOptions& opts);

/// The rotation matrix (row-major) of placement rotation k ≥ 1 for `seed`: a uniformly random
/// unit quaternion from a SplitMix64 stream (portable, unlike std's distributions).
std::array<double, 9> random_rotation(std::uint64_t seed, int k);

/// Runs every configuration; independent configurations run on `opts.threads` workers, then
/// every configuration is refined again on a different number of workers and its per-level
/// hashes compared.
/// \throw core::InvalidInput for empty lists, a non-positive or non-finite radius, a
///        non-finite centre, threads < 1 or a negative rotation count.
StressReport run_stress(const StressOptions& opts);

/// The stress test as a sweep (sweep/plan.h): one configuration per scheme × base × placement,
/// in run_stress's order. Each refines all its precisions together (their divergence is
/// measured between them), then again on another thread for the determinism check, and
/// yields to_csv's rows for its levels. The plan holds a copy of `opts`; `opts.threads` is
/// not used (whoever runs the plan decides how many configurations run at once), and
/// `opts.max_memory` is used as given (0: no limit), so the rows do not depend on the machine.
/// \throw core::InvalidInput as run_stress.
sweep::Plan sweep_plan(const StressOptions& opts);

/// Output formats. `levels` includes one row per level, not only the per-configuration summary.
std::string to_table(const StressReport& report, bool levels);
std::string to_csv(const StressReport& report);
/// to_csv's columns, and its row for one level of one configuration.
std::vector<std::string> csv_columns();
std::string csv_row(const ConfigResult& config, const LevelResult& level);
std::string to_json(const StressReport& report);

}  // namespace subdivkit::stress
