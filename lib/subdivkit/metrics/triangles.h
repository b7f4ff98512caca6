#pragma once

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/mesh.h"

#include <array>
#include <vector>

namespace subdivkit::metrics {

/// A triangle's corners in double precision, in face order.
using Triangle = std::array<core::Vec3, 3>;

/// The mesh's triangles as corner triples, converted to double precision, in face order.
/// Metrics work on these, so they take the mesh as given and never assume how it was made.
/// \throw core::TopologyError for a face that is not a triangle.
template <core::OpenMeshMesh Mesh>
std::vector<Triangle> triangles_of(const Mesh& mesh) {
    std::vector<Triangle> out;
    out.reserve(mesh.n_faces());
    core::for_each_triangle(mesh, "metrics", [&](auto, const auto& c) {
        out.push_back({core::to_vec3d(mesh.point(c[0])), core::to_vec3d(mesh.point(c[1])),
                       core::to_vec3d(mesh.point(c[2]))});
    });
    return out;
}

// Points and corner indices: core::points_of and core::corner_indices_of (core/buffers.h).

}  // namespace subdivkit::metrics
