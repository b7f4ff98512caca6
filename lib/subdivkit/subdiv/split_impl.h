#pragma once
// Template bodies of split_1to4 and split_1to3. Include split.h, not this file, unless you
// instantiate the kernels for a mesh type of your own (split.h does it for you).
//
// Both kernels rebuild the connectivity in place by index arithmetic, in O(V + E + F) with no
// hashing: every new element's index is a closed-form function of the old element it comes
// from, so each old edge's midpoint is created exactly once and shared by both faces.
//
// How they are fast (figures in the README's Performance section):
// - Each new halfedge is written once, whole (face, target, next, prev: 16 bytes), by the face
//   that owns it, instead of field by field through OpenMesh's setters, whose
//   set_next_halfedge_handle also writes the prev field of another halfedge (a second cache
//   miss per link).
// - The only copy of the old connectivity is what the rewrite destroys before reading it: six
//   ints per face for 1→4 on a closed mesh (nothing for 1→3, which walks the faces backwards so
//   that each face is read before its slot is overwritten).
// - `subdivide` reserves the final level's arrays once, so the levels never reallocate.
// A mesh with boundary takes the 1→4 path that threads the boundary loops (`detail::
// split_1to4_with_boundary`), field by field.
//
// Based on: the lecture's recursive subdivision of the tetrahedron (divideTriangle), and the
// halfedge layout of OpenMesh's ArrayKernel (edge e owns halfedges 2e and 2e + 1; a halfedge
// stores its face, target vertex, next and prev halfedge as four ints, in that order).

#include "subdivkit/core/error.h"
#include "subdivkit/core/mesh.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/rules.h"
#include "subdivkit/subdiv/split_numbering.h"

#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <type_traits>
#include <vector>

namespace subdivkit::subdiv::detail {

/// Throws unless counts of the refined mesh fit OpenMesh's int handles.
inline void require_int_handles(const char* who, std::uint64_t n_vertices, std::uint64_t n_edges,
                                std::uint64_t n_faces) {
    constexpr std::uint64_t max = INT_MAX;
    if (n_vertices > max || 2 * n_edges > max || n_faces > max)
        core::fail<core::InvalidInput>(who, ": the refined mesh (", n_vertices, " vertices, ",
                                       n_faces, " faces) exceeds OpenMesh's int handles");
}

template <class Mesh>
void set_new_point(Mesh& mesh, int v, const OpenMesh::Vec3d& p, const char* who) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        core::fail<core::InvalidInput>(who, ": new vertex ", v, " is not finite (", p, ")");
    mesh.set_point(typename Mesh::VertexHandle(v), core::from_vec3d<typename Mesh::Point>(p));
}

/// Writes halfedge `h` whole: its face, target vertex, next and prev halfedge.
template <class Mesh>
inline void put_halfedge(Mesh& mesh, int h, int face, int to, int next, int prev) {
    auto& target = mesh.halfedge(typename Mesh::HalfedgeHandle(h));
    using Halfedge = std::remove_reference_t<decltype(target)>;
    static_assert(sizeof(Halfedge) == 4 * sizeof(int) && std::is_trivially_copyable_v<Halfedge>,
                  "OpenMesh's halfedge is expected to be (face, vertex, next, prev) ints");
    const int fields[4] = {face, to, next, prev};
    std::memcpy(static_cast<void*>(&target), fields, sizeof fields);
}

/// The corner values (core/corners.h) a 1→4 split needs, read before the rebuild: each
/// face's three halfedges and every channel's value per halfedge.
template <class Mesh>
struct CornerSnapshot {
    std::vector<int> face_h;                 // h_0 h_1 h_2 of each face
    std::vector<std::vector<float>> values;  // per channel, per old halfedge

    CornerSnapshot(const Mesh& mesh, const core::CornerAttributes& corners) {
        using HH = typename Mesh::HalfedgeHandle;
        const int nf = static_cast<int>(mesh.n_faces());
        face_h.resize(3 * std::size_t(nf));
        for (int f = 0; f < nf; ++f) {
            const HH h0 = mesh.halfedge_handle(typename Mesh::FaceHandle(f));
            const HH h1 = mesh.next_halfedge_handle(h0);
            face_h[3 * std::size_t(f)] = h0.idx();
            face_h[3 * std::size_t(f) + 1] = h1.idx();
            face_h[3 * std::size_t(f) + 2] = mesh.next_halfedge_handle(h1).idx();
        }
        for (const auto& a : corners)
            for (auto ph : a.channels) values.push_back(mesh.property(ph).data_vector());
    }
};

/// After a 1→4 rebuild (either path): the corner values of face f's children. Corner k of f
/// has c_k (old halfedge h_{k−1}'s value); midpoint m_k gets (c_k + c_{k+1}) / 2 in both the
/// corner triangles and the centre, so each old face interpolates its own values.
template <class Mesh>
void carry_corners_1to4(Mesh& mesh, const core::CornerAttributes& corners,
                        const CornerSnapshot<Mesh>& old, int ne) {
    const int nf = static_cast<int>(old.face_h.size() / 3);
    std::size_t channel = 0;
    for (const auto& a : corners)
        for (auto ph : a.channels) {
            const std::vector<float>& before = old.values[channel++];
            std::vector<float>& after = mesh.property(ph).data_vector();
            for (int f = 0; f < nf; ++f) {
                const int* h = &old.face_h[3 * std::size_t(f)];
                float c[3], mid[3];
                for (int k = 0; k < 3; ++k) c[k] = before[static_cast<std::size_t>(h[(k + 2) % 3])];
                for (int k = 0; k < 3; ++k)
                    mid[k] = static_cast<float>(0.5 * (double{c[k]} + double{c[(k + 1) % 3]}));
                for (int k = 0; k < 3; ++k) {
                    const int k2 = (k + 2) % 3;
                    const int even = split_numbering::inner_even(ne, f, k);
                    after[static_cast<std::size_t>(split_numbering::first_half(h[k]))] = mid[k];
                    after[static_cast<std::size_t>(even)] = mid[k2];
                    after[static_cast<std::size_t>(split_numbering::second_half(h[k2]))] = c[k];
                    after[static_cast<std::size_t>(even + 1)] = mid[k];
                }
            }
        }
}

/// The new points of a 1→4 split, vertex V + e for edge e, placed by rule(a, b) then project
/// with a = from(2e), b = to(2e). `mesh` already holds V + E vertices.
template <class Mesh, class Rule, class Project>
void place_edge_points(Mesh& mesh, int nv, int ne, const Rule& rule, const Project& project,
                       const char* who) {
    using HH = typename Mesh::HalfedgeHandle;
    for (int e = 0; e < ne; ++e) {
        const auto a = core::to_vec3d(mesh.point(mesh.to_vertex_handle(HH(2 * e + 1))));
        const auto b = core::to_vec3d(mesh.point(mesh.to_vertex_handle(HH(2 * e))));
        set_new_point(mesh, nv + e, project(rule(a, b)), who);
    }
}

/// split_1to4 for a mesh with boundary: the boundary loops are threaded through the new
/// halves, so every halfedge is set field by field. Counts are checked by the caller.
template <class Mesh, class Rule, class Project>
void split_1to4_with_boundary(Mesh& mesh, const Rule& rule, const Project& project,
                              const char* who) {
    using VH = typename Mesh::VertexHandle;
    using HH = typename Mesh::HalfedgeHandle;
    using FH = typename Mesh::FaceHandle;
    const int nv = static_cast<int>(mesh.n_vertices());
    const int ne = static_cast<int>(mesh.n_edges());
    const int nf = static_cast<int>(mesh.n_faces());

    // What the rebuild overwrites, read first: each halfedge's target, and the next halfedge
    // of the boundary ones (a halfedge's faces are rebuilt from the face's own triple).
    std::vector<int> to(2 * std::size_t(ne));
    std::vector<int> boundary_next(2 * std::size_t(ne));  // -1 where the halfedge has a face
    for (int h = 0; h < 2 * ne; ++h) {
        const HH hh(h);
        to[h] = mesh.to_vertex_handle(hh).idx();
        boundary_next[h] = mesh.is_boundary(hh) ? mesh.next_halfedge_handle(hh).idx() : -1;
    }
    std::vector<int> face_h(3 * std::size_t(nf));
    for (int f = 0; f < nf; ++f) {
        const HH h0 = mesh.halfedge_handle(FH(f));
        const HH h1 = mesh.next_halfedge_handle(h0);
        face_h[3 * f] = h0.idx();
        face_h[3 * f + 1] = h1.idx();
        face_h[3 * f + 2] = mesh.next_halfedge_handle(h1).idx();
    }
    std::vector<int> vertex_h(nv);
    for (int v = 0; v < nv; ++v) vertex_h[v] = mesh.halfedge_handle(VH(v)).idx();

    // New points first: a rule or projector that throws leaves the mesh as it was.
    mesh.resize(std::size_t(nv) + ne, ne, nf);
    try {
        place_edge_points(mesh, nv, ne, rule, project, who);
        mesh.resize(std::size_t(nv) + ne, 2 * std::size_t(ne) + 3 * std::size_t(nf),
                    4 * std::size_t(nf));
    } catch (...) {
        mesh.resize(nv, ne, nf);
        throw;
    }

    // Old halfedge h (edge e = h/2, from a to b, midpoint m) becomes two halfedges:
    // first(h): a -> m and second(h): m -> b, both on the split halves 2e and 2e + 1.
    const auto first = [](int h) { return HH(split_numbering::first_half(h)); };
    const auto second = [](int h) { return HH(split_numbering::second_half(h)); };

    for (int e = 0; e < ne; ++e) {
        const VH a(to[2 * e + 1]), b(to[2 * e]), m(nv + e);
        mesh.set_vertex_handle(HH(4 * e), m);
        mesh.set_vertex_handle(HH(4 * e + 1), a);
        mesh.set_vertex_handle(HH(4 * e + 2), b);
        mesh.set_vertex_handle(HH(4 * e + 3), m);
        // A vertex on the boundary must point at its outgoing boundary halfedge.
        HH out = HH(4 * e + 2);
        for (int h : {2 * e, 2 * e + 1}) {
            if (boundary_next[h] < 0) continue;
            mesh.set_face_handle(first(h), FH());
            mesh.set_face_handle(second(h), FH());
            mesh.set_next_halfedge_handle(first(h), second(h));
            mesh.set_next_halfedge_handle(second(h), first(boundary_next[h]));
            out = second(h);
        }
        mesh.set_halfedge_handle(m, out);
    }
    for (int v = 0; v < nv; ++v)
        if (vertex_h[v] >= 0) mesh.set_halfedge_handle(VH(v), first(vertex_h[v]));

    // Face f with halfedges h0 h1 h2 (h_k from v_k to v_k+1, midpoint m_k) becomes the corner
    // triangles 4f + k = (v_k, m_k, m_k+2) and the centre triangle 4f + 3 = (m_0, m_1, m_2).
    // Inner edge 2E + 3f + k joins m_k and m_k+2: its even halfedge (m_k -> m_k+2) bounds
    // corner k, its odd one (m_k+2 -> m_k) the centre.
    for (int f = 0; f < nf; ++f) {
        const int* h = &face_h[3 * f];
        const int m[3] = {split_numbering::midpoint(nv, h[0]), split_numbering::midpoint(nv, h[1]),
                          split_numbering::midpoint(nv, h[2])};
        for (int k = 0; k < 3; ++k) {
            const int k2 = (k + 2) % 3;
            const int even_h = split_numbering::inner_even(ne, f, k);
            const HH even(even_h), odd(even_h + 1);
            mesh.set_vertex_handle(even, VH(m[k2]));
            mesh.set_vertex_handle(odd, VH(m[k]));
            const FH corner(4 * f + k);
            const HH in = first(h[k]), out = second(h[k2]);
            mesh.set_next_halfedge_handle(in, even);
            mesh.set_next_halfedge_handle(even, out);
            mesh.set_next_halfedge_handle(out, in);
            mesh.set_face_handle(in, corner);
            mesh.set_face_handle(even, corner);
            mesh.set_face_handle(out, corner);
            mesh.set_halfedge_handle(corner, in);
        }
        const FH centre(4 * f + 3);
        const HH c01(split_numbering::inner_even(ne, f, 1) + 1),
            c12(split_numbering::inner_even(ne, f, 2) + 1),
            c20(split_numbering::inner_even(ne, f, 0) + 1);
        mesh.set_next_halfedge_handle(c01, c12);
        mesh.set_next_halfedge_handle(c12, c20);
        mesh.set_next_halfedge_handle(c20, c01);
        mesh.set_face_handle(c01, centre);
        mesh.set_face_handle(c12, centre);
        mesh.set_face_handle(c20, centre);
        mesh.set_halfedge_handle(centre, c01);
    }
}

/// split_1to4 for a closed mesh (every halfedge has a face): each face writes its twelve new
/// halfedges whole. Counts are checked by the caller.
template <class Mesh, class Rule, class Project>
void split_1to4_closed(Mesh& mesh, const Rule& rule, const Project& project, const char* who) {
    using VH = typename Mesh::VertexHandle;
    using HH = typename Mesh::HalfedgeHandle;
    using FH = typename Mesh::FaceHandle;
    const int nv = static_cast<int>(mesh.n_vertices());
    const int ne = static_cast<int>(mesh.n_edges());
    const int nf = static_cast<int>(mesh.n_faces());

    // What the rewrite destroys before it reads it: each face's halfedges h_k (from v_k to
    // v_k+1) and corners v_k. Everything else is read from the mesh as it is rewritten.
    std::vector<int> face_hv(6 * std::size_t(nf));
    for (int f = 0; f < nf; ++f) {
        const HH h0 = mesh.halfedge_handle(FH(f));
        const HH h1 = mesh.next_halfedge_handle(h0);
        const HH h2 = mesh.next_halfedge_handle(h1);
        int* out = &face_hv[6 * std::size_t(f)];
        out[0] = h0.idx();
        out[1] = h1.idx();
        out[2] = h2.idx();
        out[3] = mesh.to_vertex_handle(h2).idx();
        out[4] = mesh.to_vertex_handle(h0).idx();
        out[5] = mesh.to_vertex_handle(h1).idx();
    }

    // New points first: a rule or projector that throws leaves the mesh as it was.
    mesh.resize(std::size_t(nv) + ne, ne, nf);
    try {
        place_edge_points(mesh, nv, ne, rule, project, who);
        mesh.resize(std::size_t(nv) + ne, 2 * std::size_t(ne) + 3 * std::size_t(nf),
                    4 * std::size_t(nf));
    } catch (...) {
        mesh.resize(nv, ne, nf);
        throw;
    }

    // Old halfedge h = 2e + s (from a to b, midpoint m = V + e) becomes first(h): a -> m and
    // second(h): m -> b, the halfedges of the split halves 2e and 2e + 1.
    for (int v = 0; v < nv; ++v) {
        const HH h = mesh.halfedge_handle(VH(v));
        if (h.is_valid()) mesh.set_halfedge_handle(VH(v), HH(split_numbering::first_half(h.idx())));
    }
    for (int e = 0; e < ne; ++e) mesh.set_halfedge_handle(VH(nv + e), HH(4 * e + 2));

    // Face f becomes the corners 4f + k = (v_k, m_k, m_k+2) and the centre 4f + 3 =
    // (m_0, m_1, m_2). Inner edge 2E + 3f + k joins m_k and m_k+2: its even halfedge
    // (m_k -> m_k+2) bounds corner k, its odd one (m_k+2 -> m_k) the centre.
    for (int f = 0; f < nf; ++f) {
        const int* hv = &face_hv[6 * std::size_t(f)];
        int m[3], first[3], second[3], even[3];
        for (int k = 0; k < 3; ++k) {
            const auto side = split_numbering::side(nv, ne, f, k, hv[k]);
            m[k] = side.m;
            first[k] = side.first;
            second[k] = side.second;
            even[k] = side.even;
        }
        for (int k = 0; k < 3; ++k) {
            const int k2 = (k + 2) % 3, corner = 4 * f + k;
            put_halfedge(mesh, first[k], corner, m[k], even[k], second[k2]);
            put_halfedge(mesh, even[k], corner, m[k2], second[k2], first[k]);
            put_halfedge(mesh, second[k2], corner, hv[3 + k], first[k], even[k]);
            mesh.set_halfedge_handle(FH(corner), HH(first[k]));
        }
        const int centre = 4 * f + 3;
        put_halfedge(mesh, even[1] + 1, centre, m[1], even[2] + 1, even[0] + 1);
        put_halfedge(mesh, even[2] + 1, centre, m[2], even[0] + 1, even[1] + 1);
        put_halfedge(mesh, even[0] + 1, centre, m[0], even[1] + 1, even[2] + 1);
        mesh.set_halfedge_handle(FH(centre), HH(even[1] + 1));
    }
}

}  // namespace subdivkit::subdiv::detail

namespace subdivkit::subdiv {

template <core::OpenMeshMesh Mesh, EdgeRule Rule, Projector Project>
void split_1to4(Mesh& mesh, const Rule& rule, const Project& project, const SplitOptions& opts) {
    const char* who = opts.name ? opts.name : "midpoint_1to4";
    if (opts.validate) core::require_triangle_manifold(mesh, who);
    const std::uint64_t nv = mesh.n_vertices(), ne = mesh.n_edges(), nf = mesh.n_faces();
    if (nf == 0) return;
    detail::require_int_handles(who, nv + ne, 2 * ne + 3 * nf, 4 * nf);
    // A triangle mesh without boundary has 3F = 2E (every halfedge in exactly one face).
    std::optional<detail::CornerSnapshot<Mesh>> corners;
    if (opts.corners && !opts.corners->empty()) corners.emplace(mesh, *opts.corners);
    if (3 * nf == 2 * ne) detail::split_1to4_closed(mesh, rule, project, who);
    else detail::split_1to4_with_boundary(mesh, rule, project, who);
    if (corners) detail::carry_corners_1to4(mesh, *opts.corners, *corners, static_cast<int>(ne));
}

template <core::OpenMeshMesh Mesh, FaceRule Rule, Projector Project>
void split_1to3(Mesh& mesh, const Rule& rule, const Project& project, const SplitOptions& opts) {
    const char* who = opts.name ? opts.name : "split_1to3";
    using VH = typename Mesh::VertexHandle;
    using HH = typename Mesh::HalfedgeHandle;
    using FH = typename Mesh::FaceHandle;
    if (opts.validate) core::require_triangle_manifold(mesh, who);
    const int nv = static_cast<int>(mesh.n_vertices());
    const int ne = static_cast<int>(mesh.n_edges());
    const int nf = static_cast<int>(mesh.n_faces());
    if (nf == 0) return;
    detail::require_int_handles(who, std::uint64_t(nv) + nf, std::uint64_t(ne) + 3ull * nf,
                                3ull * nf);
    const bool carry = opts.corners && !opts.corners->empty();
    if constexpr (!WeightedFaceRule<Rule>) {
        if (carry)
            core::fail<core::InvalidInput>(
                who, ": this rule gives no weights, so it cannot carry corner attributes");
    }

    // New points first: a rule or projector that throws leaves the mesh as it was.
    mesh.resize(std::size_t(nv) + nf, ne, nf);
    try {
        for (int f = 0; f < nf; ++f) {
            const HH h0 = mesh.halfedge_handle(FH(f));
            const HH h1 = mesh.next_halfedge_handle(h0);
            const HH h2 = mesh.next_halfedge_handle(h1);
            const auto a = core::to_vec3d(mesh.point(mesh.to_vertex_handle(h2)));
            const auto b = core::to_vec3d(mesh.point(mesh.to_vertex_handle(h0)));
            const auto c = core::to_vec3d(mesh.point(mesh.to_vertex_handle(h1)));
            detail::set_new_point(mesh, nv + f, project(rule(a, b, c)), who);
        }
        mesh.resize(std::size_t(nv) + nf, std::size_t(ne) + 3 * std::size_t(nf),
                    3 * std::size_t(nf));
    } catch (...) {
        mesh.resize(nv, ne, nf);
        throw;
    }

    // Face f (halfedges h_k from v_k to v_k+1, new centre c) becomes triangles
    // 3f + k = (v_k, v_k+1, c). Spoke edge E + 3f + k joins v_k and c: its even halfedge runs
    // v_k -> c, its odd one c -> v_k. Old halfedges keep their index and target (boundary ones
    // keep everything). Faces are visited backwards: the children of f go to slots 3f + k >= f,
    // which only hold faces already rewritten, so face f is still intact when it is read.
    for (int f = nf - 1; f >= 0; --f) {
        int h[3];
        h[0] = mesh.halfedge_handle(FH(f)).idx();
        h[1] = mesh.next_halfedge_handle(HH(h[0])).idx();
        h[2] = mesh.next_halfedge_handle(HH(h[1])).idx();
        int corner[3];
        for (int k = 0; k < 3; ++k) corner[k] = mesh.to_vertex_handle(HH(h[(k + 2) % 3])).idx();
        const int c = nv + f, spoke = ne + 3 * f;
        if constexpr (WeightedFaceRule<Rule>) {
            // Corner k keeps its value on h_{k-1}; the centre gets the rule's weights of the
            // three, on the up spokes; the down spoke into v_k gets v_k's value.
            if (carry) {
                const auto w = rule.weights(core::to_vec3d(mesh.point(VH(corner[0]))),
                                            core::to_vec3d(mesh.point(VH(corner[1]))),
                                            core::to_vec3d(mesh.point(VH(corner[2]))));
                for (const auto& a : *opts.corners)
                    for (auto ph : a.channels) {
                        std::vector<float>& vals = mesh.property(ph).data_vector();
                        float cv[3];
                        for (int k = 0; k < 3; ++k)
                            cv[k] = vals[static_cast<std::size_t>(h[(k + 2) % 3])];
                        const auto centre = static_cast<float>(w[0] * cv[0] + w[1] * cv[1] +
                                                               w[2] * cv[2]);
                        for (int k = 0; k < 3; ++k) {
                            vals[static_cast<std::size_t>(2 * (spoke + k))] = centre;
                            vals[static_cast<std::size_t>(2 * (spoke + k) + 1)] = cv[k];
                        }
                    }
            }
        }
        for (int k = 0; k < 3; ++k) {
            const int k1 = (k + 1) % 3, child = 3 * f + k;
            const int up = 2 * (spoke + k1), down = 2 * (spoke + k) + 1;
            detail::put_halfedge(mesh, h[k], child, corner[k1], up, down);
            detail::put_halfedge(mesh, up, child, c, down, h[k]);
            detail::put_halfedge(mesh, down, child, corner[k], h[k], up);
            mesh.set_halfedge_handle(FH(child), HH(h[k]));
        }
        mesh.set_halfedge_handle(VH(c), HH(2 * spoke + 1));
    }
}

}  // namespace subdivkit::subdiv
