#pragma once
// Adaptive refinement: only the faces a selector picks are split, and the mesh stays
// conforming (no T-junctions, no cracks). The 1→4 operator is red–green refinement; the 1→3
// operator needs no closure, since a 1→3 split leaves its face's edges whole.

#include "subdivkit/core/mesh.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/rules.h"

#include <array>
#include <concepts>
#include <cstdint>
#include <vector>

namespace subdivkit::subdiv {

/// What an adaptive operator shows its selector about a face it may split: the corners in
/// double precision (as the mesh will store them: a float mesh's points are rounded first), in
/// face order, and how many splits made it (0 for a face of the input).
struct CandidateFace {
    std::array<OpenMesh::Vec3d, 3> corners;
    int level = 0;
    /// The corners' vertex indices (the input's, then the new vertices' in the order they were
    /// made): stable over one refinement, so a selector may cache what it computes per vertex.
    std::array<int, 3> vertices{};
    /// What a hinting selector (HintingSelector) left on this face's parent (0 for a face of
    /// the input, and for every face with a plain selector).
    std::uint8_t hint = 0;
};

/// Decides whether a face is split: any callable `bool(const CandidateFace&)`.
template <class S>
concept FaceSelector = requires(const S& select, const CandidateFace& face) {
    { select(face) } -> std::convertible_to<bool>;
};

/// A selector that also leaves a hint for the face's children: called as `select(face, hint)`
/// with `hint` = face.hint, it may change it, and every child of the face (whether the
/// selector or the closure splits it) is offered with that hint. For facts about a face that
/// hold for every part of it (a piece of sphere wholly inside a half-space, say), so the
/// children can skip a test; the selector must decide exactly as it would without the hint.
template <class S>
concept HintingSelector = FaceSelector<S> &&
    requires(const S& select, const CandidateFace& face, std::uint8_t& hint) {
    { select(face, hint) } -> std::convertible_to<bool>;
};

struct AdaptiveOptions {
    /// No face is split more than this many times (0 leaves the mesh as it is).
    int max_level = 12;
    /// The refined mesh may not have more faces than this (a memory budget).
    std::uint64_t max_faces = std::uint64_t{1} << 27;
    /// Operator name used in error messages.
    const char* name = nullptr;
};

/// What an adaptive refinement did.
struct AdaptiveStats {
    std::uint64_t selected = 0;  ///< faces split because the selector picked them
    std::uint64_t forced = 0;    ///< faces split (1→4) only to keep the mesh conforming
    std::uint64_t green = 0;     ///< faces bisected 1→2 in the closure (0 for 1→3)
    int deepest = 0;             ///< largest level of an output face's 1→4 or 1→3 ancestor
};

/// Red–green refinement (Bank, Sherman & Weiser 1983): a selected face is split 1→4 through a
/// new vertex on each edge, placed by `rule(a, b)` then `project`, exactly as `split_1to4`
/// does, and shared with the neighbour across the edge. Selection runs level by level: the
/// input faces are offered to `select` first, then the children of the faces it picked, up
/// to `opts.max_level`. The closure keeps the mesh conforming:
///   - a face with two or three split edges, or with an edge split twice, is split 1→4 too
///     (repeated until none is left), so neighbours differ by at most one level;
///   - a face with exactly one split edge is bisected 1→2 (green) in the output, through the
///     midpoint of that edge.
/// Green faces exist only in the output: they are never offered to `select` and never split
/// further (re-refining a bisected face would thin its angles at every level), so every angle
/// of the output is an angle of a uniform level's triangle or half of one. Where the output is
/// refined 1→4 it holds exactly the triangles, and the vertices, of the uniform level.
///
/// Works on closed meshes and meshes with boundary, on any OpenMesh array-kernel triangle mesh
/// (float or double points). Orientation is kept. Output order (deterministic): old vertices
/// keep indices 0..V−1, new vertices follow in the order they were made; the mesh's
/// connectivity is rebuilt, and its properties are not kept (recompute normals afterwards).
/// Original vertices never move.
///
/// \throw core::InvalidInput / core::TopologyError for the input errors `split_1to4` rejects,
///        a negative max_level, a point the rule or projector rejects, or a result of more than
///        opts.max_faces faces; the mesh is then left unchanged (nothing is written to it
///        before the whole refinement has succeeded).
template <core::OpenMeshMesh Mesh, EdgeRule Rule, FaceSelector Select,
          Projector Project = NoProjection>
AdaptiveStats adaptive_1to4(Mesh& mesh, const Rule& rule, const Select& select,
                            const Project& project = {}, const AdaptiveOptions& opts = {});

/// A triangle mesh as plain arrays: points and counter-clockwise corner triples.
struct AdaptiveArrays {
    std::vector<OpenMesh::Vec3d> points;
    std::vector<std::array<int, 3>> triangles;
};

/// adaptive_1to4 on plain arrays, replaced by the refined ones (same points and triangles, in
/// the same order, as the mesh version's output; points rounded as `Mesh` stores them): no
/// OpenMesh mesh is built, for callers that want flat buffers. The input must be a manifold
/// triangle mesh, as adaptive_1to4 requires; it is not checked beyond corner indices in range
/// and at most two triangles on an edge.
template <core::OpenMeshMesh Mesh, EdgeRule Rule, FaceSelector Select,
          Projector Project = NoProjection>
AdaptiveStats adaptive_1to4(AdaptiveArrays& arrays, const Rule& rule, const Select& select,
                            const Project& project = {}, const AdaptiveOptions& opts = {});

/// Selective 1→3 refinement: each selected face is split into three through a new interior
/// vertex placed by `rule(a, b, c)` then `project`; the children of the faces picked at one
/// level are offered at the next, up to `opts.max_level`. No edge is ever split, so the mesh is
/// conforming by construction and needs no closure. Note that the edges of the input are
/// therefore never refined: on a sphere, the radial error along them (and hence the silhouette
/// error) never drops below the input's, which is why view-dependent sphere refinement uses
/// the 1→4 operator. Same order, guarantees and errors as `adaptive_1to4`.
template <core::OpenMeshMesh Mesh, FaceRule Rule, FaceSelector Select,
          Projector Project = NoProjection>
AdaptiveStats adaptive_1to3(Mesh& mesh, const Rule& rule, const Select& select,
                            const Project& project = {}, const AdaptiveOptions& opts = {});

/// Red–green refinement by the edge midpoint rule: `adaptive_1to4` with `EdgeMidpoint`.
template <core::OpenMeshMesh Mesh, FaceSelector Select, Projector Project = NoProjection>
AdaptiveStats adaptive_midpoint(Mesh& mesh, const Select& select, const Project& project = {},
                                AdaptiveOptions opts = {}) {
    if (!opts.name) opts.name = "adaptive_midpoint";
    return adaptive_1to4(mesh, EdgeMidpoint{}, select, project, opts);
}

}  // namespace subdivkit::subdiv

#include "subdivkit/subdiv/adaptive_impl.h"
