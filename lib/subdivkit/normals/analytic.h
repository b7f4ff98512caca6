#pragma once

#include "subdivkit/core/mesh.h"
#include "subdivkit/subdiv/projectors.h"

#include <vector>

namespace subdivkit::normals {

/// The true surface normal at every vertex, from the surface a projector defines
/// (a sphere: (p − c)/r). Indexed by vertex.
template <core::OpenMeshMesh Mesh, subdiv::SurfaceProjector Surface>
std::vector<OpenMesh::Vec3d> analytic_normals(const Mesh& mesh, const Surface& surface) {
    std::vector<OpenMesh::Vec3d> out;
    out.reserve(mesh.n_vertices());
    for (auto v : mesh.vertices()) out.push_back(surface.normal(core::to_vec3d(mesh.point(v))));
    return out;
}

}  // namespace subdivkit::normals
