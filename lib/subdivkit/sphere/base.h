#pragma once
// Where every sphere starts: a base solid placed on the sphere, and its element counts.

#include "subdivkit/core/mesh.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/split.h"

namespace subdivkit::sphere {

/// Vertices, edges (E = V + F − 2) and faces of the base solid.
inline subdiv::Counts base_counts(shapes::Base base) {
    const auto& d = shapes::solid_data(base);
    const std::uint64_t v = d.vertices.size(), f = d.triangles.size();
    return {v, core::genus0_edges(v, f), f};
}

/// Counts of `base` after `level` applications of `scheme` (closed form, saturating).
inline subdiv::Counts level_counts(subdiv::Scheme scheme, shapes::Base base, int level) {
    return subdiv::refined_counts(scheme, base_counts(base), level);
}

/// The point of `sphere` in the direction of the unit vector `unit`: unit·r, plus the centre
/// unless it is the origin (so a sphere about the origin is scaled only, with one rounding).
inline OpenMesh::Vec3d on_sphere(const OpenMesh::Vec3d& unit, const core::Sphere& sphere) {
    const OpenMesh::Vec3d p = unit * sphere.radius;
    const bool at_origin = sphere.center[0] == 0 && sphere.center[1] == 0 && sphere.center[2] == 0;
    return at_origin ? p : p + sphere.center;
}

/// The base solid (double mesh) with its unit vertices moved onto `sphere` by `on_sphere`:
/// level 0 of every sphere the toolkit builds (both sphere paths, compare's schemes).
inline core::TriMesh base_mesh(shapes::Base base, const core::Sphere& sphere) {
    auto mesh = shapes::make_solid<core::TriMesh>(base);
    for (auto v : mesh.vertices()) mesh.set_point(v, on_sphere(mesh.point(v), sphere));
    return mesh;
}

}  // namespace subdivkit::sphere
