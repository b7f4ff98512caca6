#pragma once

#include "subdivkit/core/error.h"
#include "subdivkit/core/mesh.h"

#include <array>
#include <vector>

namespace subdivkit::metrics {

using Vec3 = OpenMesh::Vec3d;
/// A triangle's corners in double precision, in face order.
using Triangle = std::array<Vec3, 3>;

/// The mesh's triangles as corner triples, converted to double precision, in face order.
/// Metrics work on these, so they take the mesh as given and never assume how it was made.
/// \throw core::TopologyError for a face that is not a triangle.
template <core::OpenMeshMesh Mesh>
std::vector<Triangle> triangles_of(const Mesh& mesh) {
    std::vector<Triangle> out;
    out.reserve(mesh.n_faces());
    for (auto f : mesh.faces()) {
        Triangle t;
        int k = 0;
        for (auto v : mesh.fv_range(f)) {
            if (k == 3) core::fail<core::TopologyError>("metrics: face ", f.idx(), " is not a triangle");
            t[k++] = core::to_vec3d(mesh.point(v));
        }
        if (k != 3) core::fail<core::TopologyError>("metrics: face ", f.idx(), " is not a triangle");
        out.push_back(t);
    }
    return out;
}

/// The mesh's vertex positions in double precision, in vertex order.
template <core::OpenMeshMesh Mesh>
std::vector<Vec3> points_of(const Mesh& mesh) {
    std::vector<Vec3> out;
    out.reserve(mesh.n_vertices());
    for (auto v : mesh.vertices()) out.push_back(core::to_vec3d(mesh.point(v)));
    return out;
}

/// Each face's three vertex indices, in face order (for per-vertex data such as normals).
template <core::OpenMeshMesh Mesh>
std::vector<std::array<int, 3>> corner_indices_of(const Mesh& mesh) {
    std::vector<std::array<int, 3>> out;
    out.reserve(mesh.n_faces());
    for (auto f : mesh.faces()) {
        std::array<int, 3> t{};
        int k = 0;
        for (auto v : mesh.fv_range(f)) {
            if (k == 3) core::fail<core::TopologyError>("metrics: face ", f.idx(), " is not a triangle");
            t[k++] = v.idx();
        }
        if (k != 3) core::fail<core::TopologyError>("metrics: face ", f.idx(), " is not a triangle");
        out.push_back(t);
    }
    return out;
}

}  // namespace subdivkit::metrics
