#pragma once

#include "subdivkit/core/mesh.h"

#include <array>
#include <string_view>
#include <vector>

namespace subdivkit::shapes {

/// A base solid as plain data: unit-sphere vertices (double precision) and counter-clockwise
/// (seen from outside) triangles, in a fixed order.
struct SolidData {
    std::vector<OpenMesh::Vec3d> vertices;
    std::vector<std::array<int, 3>> triangles;
};

enum class Base { tetrahedron, octahedron, icosahedron };

std::string_view to_string(Base base);
/// \throw core::InvalidInput naming the accepted names.
Base parse_base(std::string_view name);

/// The lecture's regular tetrahedron: (0, 0, −1), (0, 2√2/3, 1/3), (−√6/3, −√2/3, 1/3),
/// (√6/3, −√2/3, 1/3), to full double precision. Faces are the lecture's
/// (a,b,c) (d,c,b) (a,d,b) (a,c,d) with their winding reversed, since the lecture's
/// triangles face inwards and glTF wants counter-clockwise fronts.
const SolidData& tetrahedron_data();
/// (±1, 0, 0), (0, ±1, 0), (0, 0, ±1).
const SolidData& octahedron_data();
/// The 12 vertices (0, ±1, ±φ) and their cyclic permutations, scaled onto the unit sphere.
const SolidData& icosahedron_data();
const SolidData& solid_data(Base base);

/// The solid as an OpenMesh mesh of any type (float points get one rounding each).
template <core::OpenMeshMesh Mesh = core::TriMesh>
Mesh make_solid(Base base) {
    const SolidData& d = solid_data(base);
    Mesh mesh;
    mesh.reserve(d.vertices.size(), d.vertices.size() + d.triangles.size(), d.triangles.size());
    for (const auto& p : d.vertices) mesh.add_vertex(core::from_vec3d<typename Mesh::Point>(p));
    for (const auto& t : d.triangles)
        mesh.add_face(typename Mesh::VertexHandle(t[0]), typename Mesh::VertexHandle(t[1]),
                      typename Mesh::VertexHandle(t[2]));
    return mesh;
}

template <core::OpenMeshMesh Mesh = core::TriMesh>
Mesh tetrahedron() {
    return make_solid<Mesh>(Base::tetrahedron);
}
template <core::OpenMeshMesh Mesh = core::TriMesh>
Mesh octahedron() {
    return make_solid<Mesh>(Base::octahedron);
}
template <core::OpenMeshMesh Mesh = core::TriMesh>
Mesh icosahedron() {
    return make_solid<Mesh>(Base::icosahedron);
}

}  // namespace subdivkit::shapes
