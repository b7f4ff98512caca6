#pragma once

#include "subdivkit/core/error.h"
#include "subdivkit/core/progress.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/subdiv/split.h"

#include <utility>

namespace subdivkit::subdiv {

/// Applies `scheme` `levels` times, placing every new vertex with `project`.
///
/// The input is checked once; each level is one call of the scheme's kernel. If any level
/// fails (a projector rejects a point, memory runs out), the mesh is restored to the input:
/// a copy of the input is kept for that, which costs 1/4^levels (1/3^levels) of the output.
/// `progress` (optional) counts "faces made": each level's output faces, reported as it ends.
/// `corners` (optional) are carried through every level (SplitOptions::corners).
/// \throw core::InvalidInput for negative levels or a result too large for OpenMesh's int
///        handles (checked from the closed-form counts before anything is allocated), and
///        the kernels' errors.
template <core::OpenMeshMesh Mesh, Projector Project = NoProjection>
void subdivide(Mesh& mesh, Scheme scheme, int levels, const Project& project = {},
               const core::ProgressFn& progress = {},
               const core::CornerAttributes* corners = nullptr) {
    if (levels < 0)
        core::fail<core::InvalidInput>("subdivide: level count ", levels, " is negative");
    core::require_triangle_manifold(mesh, "subdivide");
    const Counts c = refined_counts(scheme, {mesh.n_vertices(), mesh.n_edges(), mesh.n_faces()},
                                    levels);
    detail::require_int_handles("subdivide", c.vertices, c.edges, c.faces);
    if (levels == 0 || mesh.n_faces() == 0) return;

    const Mesh input = mesh;
    try {
        // Allocate the last level's arrays once: the levels then never reallocate or copy.
        mesh.reserve(c.vertices, c.edges, c.faces);
        const Counts c0{mesh.n_vertices(), mesh.n_edges(), mesh.n_faces()};
        std::uint64_t total = 0;
        for (int level = 1; progress && level <= levels; ++level)
            total += refined_counts(scheme, c0, level).faces;
        core::ProgressStage stage(progress, "faces made", total);
        for (int level = 0; level < levels; ++level) {
            refine_once(mesh, scheme, project, {.validate = false, .corners = corners});
            stage.advance(mesh.n_faces());
        }
    } catch (...) {
        mesh = input;
        throw;
    }
}

}  // namespace subdivkit::subdiv
