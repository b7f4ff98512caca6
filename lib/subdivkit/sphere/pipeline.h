#pragma once
// One sphere request and its execution, for every caller: `subdivkit sphere` and `sheet`,
// Python's sphere() and sphere_buffers(). Strings are parsed once, where they enter (the CLI or
// Python); from here on everything is typed.
//
// A request is planned first (`plan`): base, scheme and level chosen from an error target when
// one is given, the limits of the chosen path (OpenMesh's int handles, glTF's uint32 indices)
// and the memory budget checked from the closed-form counts, before anything is allocated. It
// is then built (`build`) by one of two paths:
// - direct: midpoint spheres with any normals but flat go straight into the buffers, with
//   no connectivity (`direct.h`; face averages from the recomputed double points,
//   `direct_normals.h`);
// - generic: the base mesh, subdiv::subdivide with sphere projection, then the normals
//   (`refined_mesh`, `to_buffers`).
// Both give the same buffers for the same request (tests/sphere/pipeline_test.cpp).

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/mesh.h"
#include "subdivkit/core/progress.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/sphere/direct.h"
#include "subdivkit/sphere/error_table.h"
#include "subdivkit/subdiv/split.h"

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace subdivkit::sphere {

/// The vertex normals a sphere is written with.
enum class Normals {
    analytic,  ///< the true sphere's normal at each vertex
    uniform,   ///< face-average weightings (normals::Weighting)
    area,
    angle,
    max,
    flat,  ///< one normal per face: three unshared vertices per triangle
    none,  ///< no normals
};

std::string_view to_string(Normals normals);
/// \throw core::InvalidInput naming the accepted names.
Normals parse_normals(std::string_view name);

/// What a request without a target builds unless it says otherwise.
inline constexpr subdiv::Scheme kDefaultScheme = subdiv::Scheme::midpoint;
inline constexpr shapes::Base kDefaultBase = shapes::Base::tetrahedron;
inline constexpr int kDefaultLevel = 5;

/// What to build. Unset fields take their defaults (midpoint, tetrahedron, level 5) unless an
/// error target is set; then base, scheme and level are chosen, among the given base and
/// scheme if set, and a level must not be given.
struct Request {
    std::optional<subdiv::Scheme> scheme{};
    std::optional<shapes::Base> base{};
    std::optional<int> level{};
    std::optional<double> max_error{};         ///< radial deviation, model units
    std::optional<double> max_normal_angle{};  ///< facet angle, degrees
    std::optional<double> pixels{};            ///< sphere diameter on screen: under half a pixel
    Normals normals = Normals::analytic;
    double radius = 1.0;         ///< about the origin
    int threads = 1;             ///< direct path only (1 or 2 used); the output is the same
    bool force_generic = false;  ///< build through the OpenMesh operators even where the
                                 ///< direct path applies (always when the caller needs a mesh)
};

enum class Path { direct, generic };
std::string_view to_string(Path path);

/// A request resolved and checked: what will be built and what it costs.
struct Plan {
    subdiv::Scheme scheme = subdiv::Scheme::midpoint;
    shapes::Base base = shapes::Base::tetrahedron;
    int level = 0;
    Normals normals = Normals::analytic;
    double radius = 1.0;
    int threads = 1;
    Path path = Path::generic;
    std::optional<Choice> target{};     ///< set when an error target chose base, scheme and level
    subdiv::Counts counts{};            ///< of the refined mesh
    std::uint64_t buffer_vertices = 0;  ///< 3F with flat normals, else V
    std::uint64_t peak_bytes = 0;       ///< estimated, checked against the memory available

    core::Sphere sphere() const { return {{0.0, 0.0, 0.0}, radius}; }
};

/// True when the direct path builds this: midpoint, any normals but flat, not forced off.
bool direct_path_applies(subdiv::Scheme scheme, Normals normals, bool force_generic);

/// The direct path's options for a plan on it (no progress): what `build` runs, and what a
/// writer that streams the file drives through DirectLastLevel.
DirectOptions direct_options(const Plan& plan);

/// True when DirectLastLevel alone makes the plan's whole mesh, normals included, so a writer
/// can stream it: the direct path with per-vertex normals (analytic or none). A face average
/// needs every face around a vertex and is added to the buffers afterwards (`build`).
bool streams(const Plan& plan);

/// Resolves and checks `request` (nothing is allocated).
/// \throw core::InvalidInput for a negative level, a radius that is not a positive finite
///        number, threads < 1, a level given with an error target, a bad or unreachable target,
///        a level whose mesh exceeds OpenMesh's int handles (generic path) or whose buffers
///        exceed uint32 indices, and when the estimated memory exceeds what is available.
Plan plan(const Request& request);

/// Milliseconds per stage; stages a path does not have stay 0.
struct Timings {
    double base = 0, subdivide = 0, normals = 0, buffers = 0;
    double total() const { return base + subdivide + normals + buffers; }
};

struct Result {
    Plan plan;
    core::MeshBuffers buffers;
    Timings ms;
    /// The generic path's mesh counts (vertices, edges, faces), as built.
    subdiv::Counts mesh_counts;
};

/// Builds the planned sphere's buffers on its path; `progress` (optional) counts the "faces
/// made" by the refinement on either path.
Result build(const Plan& plan, const core::ProgressFn& progress = {});
/// `build(plan(request))`.
inline Result run(const Request& request) { return build(plan(request)); }

/// The uniform sphere `subdivkit sphere --scheme midpoint --pixels D` writes: the midpoint
/// level, from whichever base needs the fewest faces, whose silhouette is within half a pixel
/// on a screen where the sphere is `pixels` (D) across, built on the direct path with analytic
/// normals, about the origin. What view-dependent refinement is measured against (D from
/// view::SphereView::screen_diameter).
/// \throw core::InvalidInput as `plan` does (a target or radius that is not a positive number).
core::MeshBuffers uniform_for_pixels(double pixels, double radius = 1.0);

/// The generic path's mesh: the base on the sphere (base_mesh), subdivided `plan.level` times
/// by `plan.scheme` with sphere projection. Double precision.
core::TriMesh refined_mesh(const Plan& plan);

/// Vertex normals of a mesh for `normals` (analytic: `sphere`'s; a weighting: face averages);
/// empty for `none`. \throw core::InvalidInput for `flat` (per face, see `to_buffers`).
std::vector<OpenMesh::Vec3d> vertex_normals(const core::TriMesh& mesh, Normals normals,
                                            const core::Sphere& sphere);

/// The mesh as buffers with `normals`: indexed, or unwelded with face normals for `flat`.
core::MeshBuffers to_buffers(const core::TriMesh& mesh, Normals normals,
                             const core::Sphere& sphere);

}  // namespace subdivkit::sphere
