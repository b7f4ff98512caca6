#pragma once

#include "subdivkit/core/mesh.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace subdivkit::normals {

/// How adjacent faces are weighted when their normals are averaged at a vertex.
enum class Weighting {
    uniform,  ///< every face's unit normal counts once
    area,     ///< unit normal × face area (the plain sum of corner cross products)
    angle,  ///< unit normal × the face's interior angle at the vertex (Thürmer & Wüthrich 1998)
    max,  ///< e₁×e₂ / (‖e₁‖²‖e₂‖²) per corner (Max 1999): exact when the neighbours lie on a
          ///< common sphere through the vertex
};

std::string_view to_string(Weighting w);
/// \throw core::InvalidInput naming the accepted names.
Weighting parse_weighting(std::string_view name);

/// Unit normal of each face, normalize((B − A) × (C − A)) in double precision; (0, 0, 0) for a
/// face of zero area. Indexed by face.
template <core::OpenMeshMesh Mesh>
std::vector<core::Vec3> face_normals(const Mesh& mesh) {
    std::vector<core::Vec3> out(mesh.n_faces(), core::Vec3(0.0));
    for (auto f : mesh.faces()) {
        auto h = mesh.halfedge_handle(f);
        const auto a = core::to_vec3d(mesh.point(mesh.from_vertex_handle(h)));
        const auto b = core::to_vec3d(mesh.point(mesh.to_vertex_handle(h)));
        const auto c =
            core::to_vec3d(mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h))));
        const core::Vec3 n = OpenMesh::cross(b - a, c - a);
        const double len = n.norm();
        if (len > 0.0) out[f.idx()] = n * (1.0 / len);
    }
    return out;
}

namespace detail {

/// One face of the uniform weighting's batches: its corners and (B − A) × (C − A).
struct FaceCross {
    int idx[3];
    core::Vec3 cross;
};

/// sum[idx[c]] += cross / ‖cross‖ for each face in order, skipping faces of zero area: the
/// scalar loop's operations, two faces at a time with SSE2 (face_average.cpp).
void add_unit_normals(std::span<const FaceCross> faces, std::vector<core::Vec3>& sum);

/// n / ‖n‖ for each n, or (0, 0, 0) where ‖n‖ is 0 or not finite; two at a time with SSE2.
void normalize_or_zero(std::vector<core::Vec3>& normals);
/// normalize_or_zero's normals of `sums`, each component rounded to float into `out` (3 a
/// vertex, out.size() == 3 × sums.size()) as core::to_indexed_buffers rounds; one pass.
void normalized_floats(std::span<const core::Vec3> sums, std::span<float> out);

/// The uniform weighting's face loop over `faces` (any range): `corners(face, idx, p)` gives a
/// face's three vertex indices and points, in order; the faces are gathered in batches that
/// stay in L1 and their unit normals (p1 − p0) × (p2 − p0) / ‖…‖ added in face order.
template <class Faces, class Corners>
void sum_unit_normals(const Faces& faces, const Corners& corners, std::vector<core::Vec3>& sum) {
    constexpr std::size_t kBatch = 256;
    FaceCross batch[kBatch];
    std::size_t n = 0;
    for (const auto f : faces) {
        FaceCross& fc = batch[n++];
        core::Vec3 p[3];
        corners(f, fc.idx, p);
        fc.cross = OpenMesh::cross(p[1] - p[0], p[2] - p[0]);
        if (n == kBatch) {
            add_unit_normals({batch, n}, sum);
            n = 0;
        }
    }
    add_unit_normals({batch, n}, sum);
}
/// The face loop of the area, angle and Max weightings over `faces` (any range), with
/// `corners` as in sum_unit_normals: one home for the mesh and the flat-array versions.
template <Weighting W, class Faces, class Corners>
void sum_weighted_normals(const Faces& faces, const Corners& corners,
                          std::vector<core::Vec3>& sum) {
    static_assert(W != Weighting::uniform, "the uniform weighting is sum_unit_normals");
    for (const auto f : faces) {
        int idx[3];
        core::Vec3 p[3];
        corners(f, idx, p);
        const core::Vec3 face_cross = OpenMesh::cross(p[1] - p[0], p[2] - p[0]);
        const double twice_area = face_cross.norm();
        if (!(twice_area > 0.0)) continue;
        if constexpr (W == Weighting::area) {
            for (int c = 0; c < 3; ++c) sum[idx[c]] += face_cross;
        } else {
            const core::Vec3 unit = face_cross * (1.0 / twice_area);
            for (int c = 0; c < 3; ++c) {
                const core::Vec3 e1 = p[(c + 1) % 3] - p[c], e2 = p[(c + 2) % 3] - p[c];
                if constexpr (W == Weighting::angle) {
                    const core::Vec3 x = OpenMesh::cross(e1, e2);
                    sum[idx[c]] += std::atan2(x.norm(), OpenMesh::dot(e1, e2)) * unit;
                } else {
                    const double l = e1.sqrnorm() * e2.sqrnorm();
                    if (l > 0.0) sum[idx[c]] += OpenMesh::cross(e1, e2) / l;
                }
            }
        }
    }
}

/// The face loop of `vertex_normals` for one weighting (chosen once, outside the loop). Each
/// face's corners are read through its halfedges in the face-vertex circulator's order
/// (from the target of `halfedge_handle(f)`), without the circulator.
template <Weighting W, core::OpenMeshMesh Mesh>
void accumulate_vertex_normals(const Mesh& mesh, std::vector<core::Vec3>& sum) {
    const auto corners = [&mesh](auto f, int(&idx)[3], core::Vec3(&p)[3]) {
        auto h = mesh.halfedge_handle(f);
        for (int k = 0; k < 3; ++k) {
            const auto v = mesh.to_vertex_handle(h);
            idx[k] = v.idx();
            p[k] = core::to_vec3d(mesh.point(v));
            h = mesh.next_halfedge_handle(h);
        }
    };
    if constexpr (W == Weighting::uniform) sum_unit_normals(mesh.faces(), corners, sum);
    else sum_weighted_normals<W>(mesh.faces(), corners, sum);
}

}  // namespace detail

/// Vertex normals by weighted averaging of the adjacent faces' normals, in double precision,
/// normalised. Cost: one pass over the faces' corners. Faces of zero area contribute nothing;
/// a vertex with no face of non-zero area (or no face at all) gets (0, 0, 0), never NaN.
/// Indexed by vertex. Faces must be triangles (of a polygon, the first three corners count).
template <core::OpenMeshMesh Mesh>
std::vector<core::Vec3> vertex_normals(const Mesh& mesh, Weighting weighting) {
    std::vector<core::Vec3> sum(mesh.n_vertices(), core::Vec3(0.0));
    switch (weighting) {
        case Weighting::uniform:
            detail::accumulate_vertex_normals<Weighting::uniform>(mesh, sum);
            break;
        case Weighting::area: detail::accumulate_vertex_normals<Weighting::area>(mesh, sum); break;
        case Weighting::angle:
            detail::accumulate_vertex_normals<Weighting::angle>(mesh, sum);
            break;
        case Weighting::max: detail::accumulate_vertex_normals<Weighting::max>(mesh, sum); break;
    }
    detail::normalize_or_zero(sum);
    return sum;
}

/// `vertex_normals(mesh, weighting)` without connectivity, from flat arrays: `points`
/// indexed by vertex and `triangles` three vertex indices a face, in face order, each face's
/// corners as the face-vertex circulator lists them (core::to_indexed_buffers' indices). For
/// the arrays of a mesh it is that function bit for bit: the same face terms, added in the
/// same (face) order, then normalised alike. The uniform weighting has its own loop, four
/// faces at a time with AVX2 where the CPU has it, else two with SSE2, the scalar loop's IEEE
/// operations lane by lane (normals::detail::force_avx2 chooses for tests).
/// \throw core::InvalidInput for a length not a multiple of 3, an index out of range, or
///        more vertices than int indexes.
std::vector<core::Vec3> vertex_normals(std::span<const core::Vec3> points,
                                       std::span<const std::uint32_t> triangles,
                                       Weighting weighting);

/// The same normals rounded to float (as core::to_indexed_buffers rounds them), three a
/// vertex into `out`, which must hold 3 × points.size() floats.
/// \throw core::InvalidInput as above, or for `out` of another size.
void vertex_normals(std::span<const core::Vec3> points, std::span<const std::uint32_t> triangles,
                    Weighting weighting, std::span<float> out);

/// `vertex_normals(points, triangles, Weighting::uniform)`.
inline std::vector<core::Vec3> vertex_normals_uniform(std::span<const core::Vec3> points,
                                                      std::span<const std::uint32_t> triangles) {
    return vertex_normals(points, triangles, Weighting::uniform);
}

namespace detail {
/// Whether the flat uniform loop uses AVX2: the CPU's answer unless force_avx2() chose.
bool uses_avx2();
/// For tests and measurements: AVX2 on or off (nullopt: the CPU's choice) from now on.
/// \throw core::InvalidInput for AVX2 on a CPU without it.
void force_avx2(std::optional<bool> on);
}  // namespace detail

}  // namespace subdivkit::normals
