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
/// \throw core::InvalidInput / core::TopologyError for the split kernel's errors, and for two
///        faces that share more than one edge (the flip would make a double edge); the mesh is
///        then left unchanged.
template <FlippableMesh Mesh, Projector Project = NoProjection>
void sqrt3_refine(Mesh& mesh, const Project& project = {}) {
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
    const int old_edges = static_cast<int>(mesh.n_edges());
    split_1to3(mesh, Centroid{}, project, {.validate = false, .name = who});
    for (int e = 0; e < old_edges; ++e) {
        const typename Mesh::EdgeHandle eh(e);
        if (!mesh.is_boundary(eh)) mesh.flip(eh);
    }
}

/// `levels` √3 steps, each placing the new vertices with `project`.
/// \throw core::InvalidInput for negative levels, and sqrt3_refine's errors (the mesh is then
///        restored to the input).
template <FlippableMesh Mesh, Projector Project = NoProjection>
void sqrt3_subdivide(Mesh& mesh, int levels, const Project& project = {}) {
    if (levels < 0)
        core::fail<core::InvalidInput>("sqrt3_subdivide: level count ", levels, " is negative");
    if (levels == 0) return;
    const Mesh input = mesh;
    try {
        for (int level = 0; level < levels; ++level) sqrt3_refine(mesh, project);
    } catch (...) {
        mesh = input;
        throw;
    }
}

}  // namespace subdivkit::subdiv
