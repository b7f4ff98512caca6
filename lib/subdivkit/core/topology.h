#pragma once

#include "subdivkit/core/error.h"
#include "subdivkit/core/mesh.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace subdivkit::core {

/// V − E + F, counting every element the mesh holds (isolated vertices included).
template <OpenMeshMesh Mesh>
long long euler_characteristic(const Mesh& mesh) {
    return static_cast<long long>(mesh.n_vertices()) - static_cast<long long>(mesh.n_edges()) +
           static_cast<long long>(mesh.n_faces());
}

/// Edges of a closed genus-0 triangle surface (a refined sphere, a base solid) with
/// `vertices` vertices and `faces` faces: E = V + F − 2, from Euler's V − E + F = 2.
constexpr std::uint64_t genus0_edges(std::uint64_t vertices, std::uint64_t faces) {
    return vertices + faces - 2;
}

/// Number of halfedges that have no face.
template <OpenMeshMesh Mesh>
std::size_t count_boundary_halfedges(const Mesh& mesh) {
    std::size_t n = 0;
    for (auto h : mesh.halfedges())
        if (mesh.is_boundary(h)) ++n;
    return n;
}

/// Throws `InvalidInput`/`TopologyError` naming `who` unless the mesh is a valid input for a
/// triangle operator: no deleted elements, only triangles, every vertex manifold (one fan,
/// at most one boundary gap), every coordinate finite. Isolated vertices are allowed.
/// Cost: one pass over vertices and halfedges.
template <OpenMeshMesh Mesh>
void require_triangle_manifold(const Mesh& mesh, const char* who) {
    if ((mesh.has_vertex_status() || mesh.has_face_status() || mesh.has_edge_status())) {
        for (auto v : mesh.vertices())
            if (mesh.has_vertex_status() && mesh.status(v).deleted())
                fail<InvalidInput>(who, ": vertex ", v.idx(),
                                   " is deleted; call garbage_collection() first");
        for (auto f : mesh.faces())
            if (mesh.has_face_status() && mesh.status(f).deleted())
                fail<InvalidInput>(who, ": face ", f.idx(),
                                   " is deleted; call garbage_collection() first");
        for (auto e : mesh.edges())
            if (mesh.has_edge_status() && mesh.status(e).deleted())
                fail<InvalidInput>(who, ": edge ", e.idx(),
                                   " is deleted; call garbage_collection() first");
    }
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        if (!std::isfinite(static_cast<double>(p[0])) ||
            !std::isfinite(static_cast<double>(p[1])) || !std::isfinite(static_cast<double>(p[2])))
            fail<InvalidInput>(who, ": vertex ", v.idx(), " has a non-finite coordinate (", p[0],
                               ", ", p[1], ", ", p[2], ")");
    }
    for (auto f : mesh.faces()) {
        const auto h0 = mesh.halfedge_handle(f);
        const auto h1 = mesh.next_halfedge_handle(h0);
        const auto h2 = mesh.next_halfedge_handle(h1);
        if (mesh.next_halfedge_handle(h2) != h0)
            fail<TopologyError>(who, ": face ", f.idx(), " is not a triangle");
    }
    // Manifold vertices: the fan reached by rotating from the vertex's halfedge must hold every
    // outgoing halfedge, and at most one of them may be a boundary.
    std::vector<std::uint32_t> outgoing(mesh.n_vertices(), 0), boundary(mesh.n_vertices(), 0);
    for (auto h : mesh.halfedges()) {
        const auto v = mesh.from_vertex_handle(h).idx();
        ++outgoing[v];
        if (mesh.is_boundary(h)) ++boundary[v];
    }
    for (auto v : mesh.vertices()) {
        if (boundary[v.idx()] > 1)
            fail<TopologyError>(who, ": vertex ", v.idx(), " is non-manifold (", boundary[v.idx()],
                                " boundary gaps meet there)");
        if (mesh.is_isolated(v)) continue;
        const auto start = mesh.halfedge_handle(v);
        auto h = start;
        std::uint32_t n = 0;
        do {
            ++n;
            h = mesh.cw_rotated_halfedge_handle(h);
        } while (h != start && n <= outgoing[v.idx()]);
        if (n != outgoing[v.idx()])
            fail<TopologyError>(who, ": vertex ", v.idx(), " is non-manifold (its ",
                                outgoing[v.idx()], " edges form more than one fan)");
    }
}

/// True when every edge has two faces, every vertex is manifold and nothing is deleted.
template <OpenMeshMesh Mesh>
bool is_closed_manifold(const Mesh& mesh) {
    try {
        require_triangle_manifold(mesh, "is_closed_manifold");
    } catch (const InvalidInput&) {
        return false;
    }
    return count_boundary_halfedges(mesh) == 0;
}

/// Signed volume enclosed by a closed triangle mesh (positive for outward orientation),
/// summed relative to the first vertex in double precision to limit cancellation.
template <OpenMeshMesh Mesh>
double signed_volume(const Mesh& mesh) {
    if (mesh.n_vertices() == 0) return 0.0;
    const auto o = to_vec3d(mesh.point(*mesh.vertices_begin()));
    double six_v = 0.0;
    for (auto f : mesh.faces()) {
        auto h = mesh.halfedge_handle(f);
        const auto a = to_vec3d(mesh.point(mesh.from_vertex_handle(h))) - o;
        const auto b = to_vec3d(mesh.point(mesh.to_vertex_handle(h))) - o;
        h = mesh.next_halfedge_handle(h);
        const auto c = to_vec3d(mesh.point(mesh.to_vertex_handle(h))) - o;
        six_v += OpenMesh::dot(a, OpenMesh::cross(b, c));
    }
    return six_v / 6.0;
}

}  // namespace subdivkit::core
