#pragma once

#include "subdivkit/core/corners.h"
#include "subdivkit/core/mesh.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/rules.h"

#include <cstdint>
#include <string_view>

namespace subdivkit::subdiv {

/// How a kernel treats its input.
struct SplitOptions {
    /// Check the input (triangles only, manifold, finite, nothing deleted) before changing it.
    /// `subdivide` checks once and turns this off for the levels it produced itself.
    bool validate = true;
    /// Operator name used in error messages.
    const char* name = nullptr;
    /// Corner attributes (UVs, colours, normals: core/corners.h) to carry through the split,
    /// each new corner given by the scheme's own vertex rule inside its old face: the mean of
    /// the edge's two corners for 1→4, the rule's barycentric weights (FaceRule::weights) for
    /// 1→3. Old corners keep their values, so seams stay where they were. None when null.
    const core::CornerAttributes* corners = nullptr;
};

/// Splits every triangle into four through a new vertex on each edge (the 1→4 kernel).
///
/// Each edge gains exactly one new vertex, placed by `rule(a, b)` and then `project`, and
/// shared by the edge's two faces. Original vertices never move. Works on closed meshes and
/// meshes with boundary, on any OpenMesh array-kernel mesh (float or double points): points
/// are converted to double for the rule and projector and rounded once on the way back.
///
/// Output order (deterministic): old vertices keep indices 0..V−1; edge e's new vertex is
/// V + e. Face f's children are 4f + k, the corner at its k-th corner (k = 0, 1, 2, counted
/// from `halfedge_handle(f)`'s source), and 4f + 3, the middle triangle. Orientation is kept.
/// Old edge e becomes edges 2e and 2e + 1; the three inner edges of face f are 2E + 3f + k.
/// Vertex properties of old vertices are kept, and `opts.corners` carried; properties of all
/// other elements are unspecified afterwards (recompute normals with the normals module).
///
/// \throw core::InvalidInput / core::TopologyError for a non-triangle face, a non-manifold
///        vertex, a non-finite coordinate, deleted elements, a point the projector rejects, or
///        a result too large for OpenMesh's int handles; the mesh is then left unchanged.
template <core::OpenMeshMesh Mesh, EdgeRule Rule, Projector Project = NoProjection>
void split_1to4(Mesh& mesh, const Rule& rule, const Project& project = {},
                const SplitOptions& opts = {});

/// Splits every triangle into three through one new interior vertex (the 1→3 kernel).
///
/// The new vertex of face f, placed by `rule(a, b, c)` then `project`, is vertex V + f; the
/// children of face f are 3f + k = (v_k, v_k+1, centre), k counted from
/// `halfedge_handle(f)`'s source. Old edges keep their indices; spokes are E + 3f + k.
/// Same guarantees and errors as `split_1to4`; carrying `opts.corners` needs a
/// WeightedFaceRule (InvalidInput otherwise).
template <core::OpenMeshMesh Mesh, FaceRule Rule, Projector Project = NoProjection>
void split_1to3(Mesh& mesh, const Rule& rule, const Project& project = {},
                const SplitOptions& opts = {});

/// Bisects every side and connects the midpoints: 1→4.
template <core::OpenMeshMesh Mesh, Projector Project = NoProjection>
void midpoint_1to4(Mesh& mesh, const Project& project = {}) {
    split_1to4(mesh, EdgeMidpoint{}, project, {.name = "midpoint_1to4"});
}

/// Joins every triangle's centroid to its corners: 1→3.
template <core::OpenMeshMesh Mesh, Projector Project = NoProjection>
void centroid_1to3(Mesh& mesh, const Project& project = {}) {
    split_1to3(mesh, Centroid{}, project, {.name = "centroid_1to3"});
}

/// Joins every triangle's incenter (where its angle bisectors meet) to its corners: 1→3.
/// \throw core::InvalidInput for a zero-perimeter triangle, besides the kernel's errors.
template <core::OpenMeshMesh Mesh, Projector Project = NoProjection>
void incenter_1to3(Mesh& mesh, const Project& project = {}) {
    split_1to3(mesh, Incenter{}, project, {.name = "incenter_1to3"});
}

/// The lecture's three ways to subdivide a triangle.
enum class Scheme { midpoint, centroid, incenter };

std::string_view to_string(Scheme scheme);
/// \throw core::InvalidInput naming the accepted names.
Scheme parse_scheme(std::string_view name);

/// One level of `scheme`: midpoint is split_1to4 with EdgeMidpoint, centroid and incenter are
/// split_1to3 with Centroid and Incenter; errors name the operator (midpoint_1to4, …) unless
/// `opts.name` does. The one place a Scheme picks its kernel and rule (subdivide, stress and
/// compare go through it). Guarantees and errors as the kernel's.
template <core::OpenMeshMesh Mesh, Projector Project = NoProjection>
void refine_once(Mesh& mesh, Scheme scheme, const Project& project = {}, SplitOptions opts = {}) {
    switch (scheme) {
        case Scheme::midpoint:
            if (!opts.name) opts.name = "midpoint_1to4";
            split_1to4(mesh, EdgeMidpoint{}, project, opts);
            return;
        case Scheme::centroid:
            if (!opts.name) opts.name = "centroid_1to3";
            split_1to3(mesh, Centroid{}, project, opts);
            return;
        case Scheme::incenter:
            if (!opts.name) opts.name = "incenter_1to3";
            split_1to3(mesh, Incenter{}, project, opts);
            return;
    }
}

/// Element counts of a mesh, as 64-bit numbers so that deep levels can be estimated safely.
struct Counts {
    std::uint64_t vertices = 0, edges = 0, faces = 0;
};

/// Closed-form counts after `levels` applications of `scheme` (exact for any triangle mesh).
/// Saturates at UINT64_MAX instead of overflowing.
Counts refined_counts(Scheme scheme, Counts base, int levels);

/// Bytes an OpenMesh array-kernel mesh with `counts` holds (connectivity and points of
/// `point_bytes` each; no optional properties), for checking a budget before allocating.
std::uint64_t estimated_mesh_bytes(const Counts& counts, std::size_t point_bytes);

}  // namespace subdivkit::subdiv

#include "subdivkit/subdiv/split_impl.h"

namespace subdivkit::subdiv {

#define SUBDIVKIT_SPLIT_EXTERN(Mesh, Proj)                                                       \
    extern template void split_1to4<Mesh, EdgeMidpoint, Proj>(Mesh&, const EdgeMidpoint&,        \
                                                              const Proj&, const SplitOptions&); \
    extern template void split_1to3<Mesh, Centroid, Proj>(Mesh&, const Centroid&, const Proj&,   \
                                                          const SplitOptions&);                  \
    extern template void split_1to3<Mesh, Incenter, Proj>(Mesh&, const Incenter&, const Proj&,   \
                                                          const SplitOptions&);
SUBDIVKIT_SPLIT_EXTERN(core::TriMesh, NoProjection)
SUBDIVKIT_SPLIT_EXTERN(core::TriMesh, SphereProjection)
SUBDIVKIT_SPLIT_EXTERN(core::TriMeshF, NoProjection)
SUBDIVKIT_SPLIT_EXTERN(core::TriMeshF, SphereProjection)

}  // namespace subdivkit::subdiv
