#pragma once

#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/split.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace subdivkit::sphere {

/// The error a refined sphere has, in units of its radius.
struct LevelError {
    double radial = 0.0;      ///< max radial deviation: r − (least distance from the centre to
                              ///< a triangle), over every triangle, divided by r
    double normal_deg = 0.0;  ///< max angle between a triangle's plane normal and the sphere's
                              ///< normal at its corners: how far a flat facet is off (degrees)
    bool estimated = false;   ///< beyond the table: extrapolated (see `level_error`)
};

/// Error of `scheme` from `base` at `level`, from the table, without generating anything.
/// (The error of a mesh at hand is measured by metrics::sphere_error.)
///
/// Exact values (computed once from the generated meshes, closest point on each triangle in
/// double precision; tests/sphere/error_table_test.cpp recomputes them) up to level 9 for the
/// midpoint scheme and 11 for the 1→3 schemes. Beyond, the midpoint error is extrapolated by
/// its measured asymptote (radial ÷ 4 and angle ÷ 2 per level, both within 0.1 % by level 9);
/// the 1→3 schemes never split the base's edges, so their radial error stays at the value
/// reached at level 1 and their facet angle tends to 90° (reported as 90°).
/// \throw core::InvalidInput for a negative level.
LevelError level_error(subdiv::Scheme scheme, shapes::Base base, int level);

/// What a scene needs from a sphere; unset fields are no constraint.
struct ErrorTarget {
    std::optional<double> max_radial;      ///< max radial deviation, units of the radius
    std::optional<double> max_normal_deg;  ///< max facet angle, degrees
    /// Diameter of the sphere on screen, pixels: its silhouette must deviate by less than
    /// half a pixel, i.e. radial deviation < r / pixels.
    std::optional<double> pixels;
};

struct Choice {
    shapes::Base base = shapes::Base::tetrahedron;
    subdiv::Scheme scheme = subdiv::Scheme::midpoint;
    int level = 0;
    std::uint64_t faces = 0;
    LevelError error;  ///< what the choice achieves
};

/// The cheapest (fewest faces) base, scheme and level that meet every constraint of
/// `target`, choosing among `bases` × `schemes` and levels up to `max_level`.
/// \throw core::InvalidInput for a target that is not a positive number, an empty choice, or
///        when no allowed combination up to `max_level` meets it (the message names the best
///        error reachable).
Choice choose_refinement(const ErrorTarget& target, const std::vector<shapes::Base>& bases,
                         const std::vector<subdiv::Scheme>& schemes, int max_level);

}  // namespace subdivkit::sphere
