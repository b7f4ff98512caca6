#pragma once
// √3-style refinement: the centroid 1→3 split followed by flipping every old edge.
//
// Based on: Kobbelt, "√3-Subdivision", SIGGRAPH 2000, §2: insert a vertex in every face, join
// it to the corners, then flip the original edges. Kobbelt also relaxes the old vertices
// (smoothing); here old vertices never move and the new ones are placed by the centroid rule
// and a projector, like the lecture's operators, so the scheme is interpolating.

#include "subdivkit/core/error.h"
#include "subdivkit/core/mesh.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/rules.h"
#include "subdivkit/subdiv/split.h"

#include <vector>

namespace subdivkit::subdiv {

/// Meshes whose edges can be flipped (OpenMesh triangle meshes).
template <class Mesh>
concept FlippableMesh = core::OpenMeshMesh<Mesh> && requires(Mesh& m, typename Mesh::EdgeHandle e) {
    m.flip(e);
    { m.is_flip_ok(e) } -> std::convertible_to<bool>;
};

/// One √3 step: every triangle is split 1→3 through its centroid (placed by `Centroid` then
/// `project`), then every old interior edge is flipped, so it joins the centres of its two
/// old faces. Faces ×3; old vertices keep their position and valence, new vertices have
/// valence 6 (interior) and the triangles are turned by 30° against the old ones; two steps
/// are a 1→9 refinement of every old triangle. Old boundary edges are not flipped (Kobbelt's
/// boundary rule, which splits boundary edges every other step, is not applied), so on a mesh
/// with boundary the triangles along it stay split 1→3.
///
/// Output order: vertices as split_1to3 (old 0..V−1, face f's centre V + f); old edge e keeps
/// index e (now flipped), spokes E + 3f + k. Original vertices never move.
///
/// `corners` (optional, core/corners.h) are carried: the centre gets the mean of its face's
/// corners; a flip joins two old faces, so an old edge across which a corner attribute
/// changes (a seam: a UV or normal that differs at either end on its two sides) is not
/// flipped, like a boundary edge, and the seam stays a seam.
///
/// \throw core::InvalidInput / core::TopologyError for the split kernel's errors, and for two
///        faces that share more than one edge (the flip would make a double edge); the mesh is
///        then left unchanged.
template <FlippableMesh Mesh, Projector Project = NoProjection>
void sqrt3_refine(Mesh& mesh, const Project& project = {},
                  const core::CornerAttributes* corners = nullptr) {
    constexpr const char* who = "sqrt3_refine";
    core::require_triangle_manifold(mesh, who);
    for (auto f : mesh.faces()) {
        typename Mesh::FaceHandle seen[3];
        int n = 0;
        for (auto g : mesh.ff_range(f)) {
            for (int k = 0; k < n; ++k)
                if (seen[k] == g)
                    core::fail<core::TopologyError>(who, ": faces ", f.idx(), " and ", g.idx(),
                                                    " share more than one edge");
            if (n < 3) seen[n++] = g;
        }
    }
    using HH = typename Mesh::HalfedgeHandle;
    const int old_edges = static_cast<int>(mesh.n_edges());
    const int old_vertices = static_cast<int>(mesh.n_vertices());
    std::vector<char> seam(corners ? std::size_t(old_edges) : 0, 0);
    for (int e = 0; e < static_cast<int>(seam.size()); ++e) {
        const HH h(2 * e), o(2 * e + 1);
        if (mesh.is_boundary(h) || mesh.is_boundary(o)) continue;
        const HH hp = mesh.prev_halfedge_handle(h), op = mesh.prev_halfedge_handle(o);
        for (const auto& a : *corners)
            for (auto ph : a.channels)
                if (mesh.property(ph, h) != mesh.property(ph, op) ||
                    mesh.property(ph, o) != mesh.property(ph, hp))
                    seam[static_cast<std::size_t>(e)] = 1;
    }
    split_1to3(mesh, Centroid{}, project, {.validate = false, .name = who, .corners = corners});
    for (int e = 0; e < old_edges; ++e) {
        const typename Mesh::EdgeHandle eh(e);
        if (mesh.is_boundary(eh) || (corners && seam[static_cast<std::size_t>(e)])) continue;
        mesh.flip(eh);
        if (!corners) continue;
        // Both halves now end at a centre V + f, whose value its spoke 2(E + 3f) holds.
        for (const HH h : {HH(2 * e), HH(2 * e + 1)}) {
            const int f = mesh.to_vertex_handle(h).idx() - old_vertices;
            const HH spoke(2 * (old_edges + 3 * f));
            for (const auto& a : *corners)
                for (auto ph : a.channels) mesh.property(ph, h) = mesh.property(ph, spoke);
        }
    }
}

/// `levels` √3 steps, each placing the new vertices with `project` and carrying `corners`.
/// \throw core::InvalidInput for negative levels, and sqrt3_refine's errors (the mesh is then
///        restored to the input).
template <FlippableMesh Mesh, Projector Project = NoProjection>
void sqrt3_subdivide(Mesh& mesh, int levels, const Project& project = {},
                     const core::CornerAttributes* corners = nullptr) {
    if (levels < 0)
        core::fail<core::InvalidInput>("sqrt3_subdivide: level count ", levels, " is negative");
    if (levels == 0) return;
    const Mesh input = mesh;
    try {
        for (int level = 0; level < levels; ++level) sqrt3_refine(mesh, project, corners);
    } catch (...) {
        mesh = input;
        throw;
    }
}

}  // namespace subdivkit::subdiv
