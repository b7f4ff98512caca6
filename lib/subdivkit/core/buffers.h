#pragma once

#include "subdivkit/core/error.h"
#include "subdivkit/core/mesh.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace subdivkit::core {

/// A per-vertex attribute besides position and normal, named as glTF names it: TEXCOORD_n
/// (`width` 2) or COLOR_n (3 or 4), `width` float32 values per vertex (integers already
/// converted as glTF says).
struct VertexAttribute {
    std::string name;
    std::size_t width = 0;
    std::vector<float> values;
};

/// A triangle mesh as flat, render- and glTF-ready arrays.
///
/// `positions` and `normals` hold xyz triples (float32, as glTF stores them); `normals` is
/// either empty or as long as `positions`; `indices` holds three vertex indices per triangle,
/// counter-clockwise seen from the front. `attributes` (UVs, colours) have one value of their
/// width per vertex each.
struct MeshBuffers {
    std::vector<float> positions;
    std::vector<float> normals;
    std::vector<std::uint32_t> indices;
    std::vector<VertexAttribute> attributes = {};

    std::size_t vertex_count() const { return positions.size() / 3; }
    std::size_t triangle_count() const { return indices.size() / 3; }
    bool has_normals() const { return !normals.empty(); }
};

/// The one walk from a mesh's faces to flat arrays: calls `visit(face, corners)` for every face
/// in face order, `corners` its three vertex handles from `halfedge_handle(face)`'s source
/// (counter-clockwise seen from the front).
/// \throw TopologyError "<who>: face <i> is not a triangle" for any other face.
template <OpenMeshMesh Mesh, class Visit>
void for_each_triangle(const Mesh& mesh, const char* who, Visit&& visit) {
    for (auto f : mesh.faces()) {
        std::array<typename Mesh::VertexHandle, 3> corners;
        std::size_t k = 0;
        for (auto v : mesh.fv_range(f)) {
            if (k == 3) fail<TopologyError>(who, ": face ", f.idx(), " is not a triangle");
            corners[k++] = v;
        }
        if (k != 3) fail<TopologyError>(who, ": face ", f.idx(), " is not a triangle");
        visit(f, corners);
    }
}

/// The mesh's vertex positions converted exactly to double, in vertex order.
template <OpenMeshMesh Mesh>
std::vector<OpenMesh::Vec3d> points_of(const Mesh& mesh) {
    std::vector<OpenMesh::Vec3d> out;
    out.reserve(mesh.n_vertices());
    for (auto v : mesh.vertices()) out.push_back(to_vec3d(mesh.point(v)));
    return out;
}

/// Each face's three vertex indices, in face order (for_each_triangle's corners).
template <OpenMeshMesh Mesh>
std::vector<std::array<int, 3>> corner_indices_of(const Mesh& mesh, const char* who) {
    std::vector<std::array<int, 3>> out;
    out.reserve(mesh.n_faces());
    for_each_triangle(mesh, who, [&](auto, const auto& c) {
        out.push_back({c[0].idx(), c[1].idx(), c[2].idx()});
    });
    return out;
}

/// Indexed buffers: one buffer vertex per mesh vertex, in mesh order, faces in mesh order.
/// `vertex_normals` (optional) is indexed by vertex and copied, rounded to float.
template <OpenMeshMesh Mesh>
MeshBuffers to_indexed_buffers(const Mesh& mesh,
                               std::span<const OpenMesh::Vec3d> vertex_normals = {}) {
    if (!vertex_normals.empty() && vertex_normals.size() != mesh.n_vertices())
        fail<InvalidInput>("to_indexed_buffers: ", vertex_normals.size(), " normals for ",
                           mesh.n_vertices(), " vertices");
    MeshBuffers out;
    out.positions.reserve(3 * mesh.n_vertices());
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        for (int k = 0; k < 3; ++k) out.positions.push_back(static_cast<float>(p[k]));
    }
    out.normals.reserve(3 * vertex_normals.size());
    for (const auto& n : vertex_normals)
        for (int k = 0; k < 3; ++k) out.normals.push_back(static_cast<float>(n[k]));
    out.indices.reserve(3 * mesh.n_faces());
    for_each_triangle(mesh, "to_indexed_buffers", [&](auto, const auto& corners) {
        for (auto v : corners) out.indices.push_back(static_cast<std::uint32_t>(v.idx()));
    });
    return out;
}

/// Unwelded buffers for flat shading: three buffer vertices per face (corners in face order),
/// each carrying the face's normal from `face_normals` (indexed by face; optional).
template <OpenMeshMesh Mesh>
MeshBuffers to_unwelded_buffers(const Mesh& mesh,
                                std::span<const OpenMesh::Vec3d> face_normals = {}) {
    if (!face_normals.empty() && face_normals.size() != mesh.n_faces())
        fail<InvalidInput>("to_unwelded_buffers: ", face_normals.size(), " normals for ",
                           mesh.n_faces(), " faces");
    MeshBuffers out;
    out.positions.reserve(9 * mesh.n_faces());
    out.normals.reserve(face_normals.empty() ? 0 : 9 * mesh.n_faces());
    out.indices.reserve(3 * mesh.n_faces());
    for_each_triangle(mesh, "to_unwelded_buffers", [&](auto f, const auto& corners) {
        for (auto v : corners) {
            const auto& p = mesh.point(v);
            for (int k = 0; k < 3; ++k) out.positions.push_back(static_cast<float>(p[k]));
            if (!face_normals.empty())
                for (int k = 0; k < 3; ++k)
                    out.normals.push_back(static_cast<float>(face_normals[f.idx()][k]));
            out.indices.push_back(static_cast<std::uint32_t>(out.indices.size()));
        }
    });
    return out;
}

/// Builds a mesh from vertex coordinates (xyz triples) and triangles (index triples).
/// \throw InvalidInput for a length not divisible by 3, an index out of range, a repeated
///        index in one triangle, a non-finite coordinate, or a triangle OpenMesh cannot add
///        (non-manifold edge or inconsistent orientation); the message names the triangle.
template <OpenMeshMesh Mesh = TriMesh, class Real, class Index>
Mesh from_arrays(std::span<const Real> xyz, std::span<const Index> triangles) {
    if (xyz.size() % 3 != 0)
        fail<InvalidInput>("from_arrays: ", xyz.size(), " coordinates is not a multiple of 3");
    if (triangles.size() % 3 != 0)
        fail<InvalidInput>("from_arrays: ", triangles.size(), " indices is not a multiple of 3");
    const std::size_t nv = xyz.size() / 3;
    Mesh mesh;
    mesh.reserve(nv, triangles.size() / 2, triangles.size() / 3);
    using P = typename Mesh::Point;
    using S = typename P::value_type;
    for (std::size_t i = 0; i < nv; ++i) {
        const double x = static_cast<double>(xyz[3 * i]), y = static_cast<double>(xyz[3 * i + 1]),
                     z = static_cast<double>(xyz[3 * i + 2]);
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
            fail<InvalidInput>("from_arrays: vertex ", i, " has a non-finite coordinate");
        mesh.add_vertex(P(static_cast<S>(x), static_cast<S>(y), static_cast<S>(z)));
    }
    for (std::size_t t = 0; t < triangles.size() / 3; ++t) {
        typename Mesh::VertexHandle vh[3];
        for (int k = 0; k < 3; ++k) {
            const auto i = triangles[3 * t + k];
            bool negative = false;
            if constexpr (std::is_signed_v<Index>) negative = i < 0;
            if (negative || static_cast<std::size_t>(i) >= nv)
                fail<InvalidInput>("from_arrays: triangle ", t, " refers to vertex ", +i, " of ",
                                   nv);
            vh[k] = typename Mesh::VertexHandle(static_cast<int>(i));
        }
        if (vh[0] == vh[1] || vh[1] == vh[2] || vh[0] == vh[2])
            fail<InvalidInput>("from_arrays: triangle ", t, " repeats a vertex");
        if (!mesh.add_face(vh[0], vh[1], vh[2]).is_valid())
            fail<TopologyError>("from_arrays: triangle ", t, " (", vh[0].idx(), ", ", vh[1].idx(),
                                ", ", vh[2].idx(),
                                ") makes the mesh non-manifold or inconsistently oriented");
    }
    return mesh;
}

}  // namespace subdivkit::core
