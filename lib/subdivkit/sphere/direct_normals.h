#pragma once
// Face-average normals on the direct path: direct_sphere writes float positions and the
// triangles; the averages need the double points of the generic path, which these recompute
// from the base and the triangles alone (the 1→4 hierarchy is in the triangle order).

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/mesh.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/sphere/direct.h"

#include <cstdint>
#include <span>
#include <vector>

namespace subdivkit::sphere {

/// The double points of the midpoint sphere of `opts` (base, level, sphere) whose triangles
/// `direct_sphere` wrote: the generic path's points (`refined_mesh`) bit for bit. Level l's
/// face f has children 4f + k at level l + 1 (corner k, the centre k = 3) and the last level
/// lists child k as (m_k, m_k+2, v_k) (subdiv/split_numbering.h), so the corners of every
/// level's faces are read from `triangles`; each edge's midpoint is placed once, by the face
/// that runs along it from the lower vertex id, as project(EdgeMidpoint(a, b)) (the rule is
/// symmetric in a and b). Memory: the returned 24 bytes a vertex.
/// \throw core::InvalidInput for `triangles` of another length, or an index that is not a
///        vertex of its level (triangles of another sphere).
std::vector<core::Vec3> direct_points(const DirectOptions& opts,
                                      std::span<const std::uint32_t> triangles);

/// `out` (direct_sphere(opts) without normals: positions and triangles) gets the vertex
/// normals of `weighting`, those of the generic path (`to_buffers` of `refined_mesh`) bit for
/// bit, rounded to float. Area, angle and Max: normals::vertex_normals over direct_points and
/// the triangles (besides `out`, 48 bytes a vertex: the double points and sums). Uniform:
/// the points of the levels before the last only; each parent face of the last level makes
/// its three midpoints and its four children's unit normals in place (AVX2 lanes where
/// normals::detail::uses_avx2(), the scalar operations' bits), so the last level's points
/// are never stored or gathered (besides `out`, the sums and a quarter of the points).
/// \throw core::InvalidInput as direct_points.
void add_face_average_normals(const DirectOptions& opts, normals::Weighting weighting,
                              core::MeshBuffers& out);

/// Bytes add_face_average_normals holds besides `out`'s positions and triangles: the float
/// normals, the double points and the double sums.
std::uint64_t face_average_bytes(std::uint64_t vertices);

}  // namespace subdivkit::sphere
