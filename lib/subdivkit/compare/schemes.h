#pragma once

#include "subdivkit/core/mesh.h"
#include "subdivkit/shapes/solids.h"

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace subdivkit::compare {

/// One refinement step in place, then every vertex it may have moved is put back on the
/// sphere (radially, about its centre).
using RefineStep = void (*)(core::TriMesh& mesh, const core::Sphere& sphere);

/// A subdivision scheme `compare` and `bench` can run.
struct SchemeInfo {
    std::string_view name;         ///< as given on the command line
    std::string_view family;       ///< "ours", "opensubdiv", "cgal" or "openmesh"
    std::string_view description;  ///< one line: what it does, whose code
    int face_factor;               ///< faces are multiplied by this at every step
    bool interpolating;            ///< old vertices stay where they are (before projection)
    RefineStep step;
};

/// Every scheme, ours first: midpoint, centroid, incenter, sqrt3 (ours); osd-loop (OpenSubdiv
/// Far); cgal-loop, cgal-sqrt3 (CGAL Subdivision_method_3); om-loop, om-sqrt3, om-butterfly
/// (OpenMesh's uniform subdividers). Each reference step is followed by projecting all
/// vertices onto the sphere; ours project their new vertices (old ones never move).
std::span<const SchemeInfo> schemes();

/// \throw core::InvalidInput naming the accepted names.
const SchemeInfo& find_scheme(std::string_view name);

/// Parses a comma-separated list ("all" for every scheme, "ours", "reference").
/// \throw core::InvalidInput for an unknown or repeated name, or an empty list.
std::vector<const SchemeInfo*> parse_scheme_list(std::string_view list);

/// Parses a comma-separated list of base solids ("all" for the three).
std::vector<shapes::Base> parse_base_list(std::string_view list);

/// Levels from a command line: "N" (that level only) or "A-B" (A to B, inclusive), 0 ≤ A ≤ B.
struct LevelRange {
    int min = 0, max = 0;
};
/// \throw core::InvalidInput for anything else, or a level above `limit`.
LevelRange parse_level_range(std::string_view text, int limit = 15);

/// Face count after `levels` steps from `base_faces` (saturating at UINT64_MAX).
std::uint64_t refined_faces(const SchemeInfo& scheme, std::uint64_t base_faces, int levels);

/// The base solid, scaled onto `sphere`, refined `levels` times by `scheme`.
core::TriMesh refine(const SchemeInfo& scheme, shapes::Base base, int levels,
                     const core::Sphere& sphere = core::unit_sphere());

/// Puts every vertex radially onto the sphere. \throw core::InvalidInput for a vertex at the
/// centre.
void project_all(core::TriMesh& mesh, const core::Sphere& sphere);

namespace detail {
// Reference steps, one source file per library family (CGAL is kept to one file).
void osd_loop_step(core::TriMesh& mesh, const core::Sphere& sphere);
void cgal_loop_step(core::TriMesh& mesh, const core::Sphere& sphere);
void cgal_sqrt3_step(core::TriMesh& mesh, const core::Sphere& sphere);
void om_loop_step(core::TriMesh& mesh, const core::Sphere& sphere);
void om_sqrt3_step(core::TriMesh& mesh, const core::Sphere& sphere);
void om_butterfly_step(core::TriMesh& mesh, const core::Sphere& sphere);
}  // namespace detail

}  // namespace subdivkit::compare
