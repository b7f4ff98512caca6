#include "subdivkit/sphere/direct_normals.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/lanes.h"
#include "subdivkit/sphere/base.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/rules.h"

#include <initializer_list>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define SUBDIVKIT_DIRECT_NORMALS_AVX2 1
#endif

namespace subdivkit::sphere {

namespace {

using core::Vec3;

std::uint64_t vertices_at(shapes::Base base, int level) {
    return level_counts(subdiv::Scheme::midpoint, base, level).vertices;
}

/// The double points of levels 0 .. `upto` (≤ the triangles' level `levels`): the first
/// vertices_at(upto) points of direct_points.
std::vector<Vec3> points_through(const DirectOptions& opts,
                                 std::span<const std::uint32_t> triangles, int upto) {
    const int levels = opts.level;
    const subdiv::SphereProjection project(opts.sphere);
    std::vector<Vec3> pos(vertices_at(opts.base, upto));
    const auto base = base_mesh(opts.base, opts.sphere);
    for (auto v : base.vertices()) pos[v.idx()] = base.point(v);
    const std::uint32_t* idx = triangles.data();
    // Corner k of face f of level j < levels: corner 0 of its child k, down to the last
    // level, where it is the third index of its triangle.
    const auto corner = [&](int j, std::uint64_t f, int k) {
        const int d = 2 * (levels - j);
        return idx[3 * ((f << d) + (std::uint64_t(k) << (d - 2))) + 2];
    };
    std::uint64_t nv = base.n_vertices(), nf = base.n_faces();
    for (int l = 0; l < upto; ++l) {
        const std::uint64_t next_nv = vertices_at(opts.base, l + 1);
        const int down = 2 * (levels - l);  // level-l face f covers last-level faces f << down
        for (std::uint64_t f = 0; f < nf; ++f) {
            std::uint32_t r[3], m[3];
            for (int k = 0; k < 3; ++k) {
                r[k] = corner(l, f, k);
                // The midpoints m_k are the corners of the centre child 4f + 3; on the last
                // level its triangle is (m_1, m_2, m_0).
                m[k] = l + 1 < levels ? corner(l + 1, 4 * f + 3, k)
                                      : idx[3 * ((f << down) + 3) + std::size_t((k + 2) % 3)];
            }
            for (int k = 0; k < 3; ++k) {
                if (r[k] >= nv || m[k] < nv || m[k] >= next_nv)
                    core::fail<core::InvalidInput>("direct_points: face ", f, " of level ", l,
                                                   " has corner ", r[k], " and midpoint ", m[k],
                                                   ", not vertices of levels ", l, " and ", l + 1);
                const std::uint32_t a = r[k], b = r[(k + 1) % 3];
                if (a < b) pos[m[k]] = project(subdiv::EdgeMidpoint{}(pos[a], pos[b]));
            }
        }
        nv = next_nv;
        nf *= 4;
    }
    return pos;
}

/// The last level's four triangles of parent face h, t[0, 12): corner k = (m_k, m_k+2, r_k),
/// the centre (m_1, m_2, m_0). Its corners r and midpoints m, checked: the layout, the corners
/// vertices of the level before (below nv_prev), the midpoints new ones (below nv).
struct Parent {
    std::uint32_t r[3], m[3];
};

Parent read_parent(const std::uint32_t* t, std::uint64_t h, std::uint64_t nv_prev,
                   std::uint64_t nv) {
    const Parent p{{t[2], t[5], t[8]}, {t[0], t[3], t[6]}};
    const bool layout = t[1] == p.m[2] && t[4] == p.m[0] && t[7] == p.m[1] && t[9] == p.m[1] &&
                        t[10] == p.m[2] && t[11] == p.m[0];
    bool ranges = true;
    for (int k = 0; k < 3; ++k)
        ranges = ranges && p.r[k] < nv_prev && p.m[k] >= nv_prev && p.m[k] < nv;
    if (!layout || !ranges)
        core::fail<core::InvalidInput>("direct face average: the triangles of parent face ", h,
                                       " are not the 1->4 children of the direct path");
    return p;
}

/// The reference for one parent: its midpoints project(EdgeMidpoint(r_k, r_k+1)) (the
/// generic path's new points), then sum_unit_normals' operations for its four children in
/// order: (p1 − p0) × (p2 − p0), OpenMesh's norm(), one division, added to each corner.
void add_parent_scalar(const Parent& p, const std::uint32_t* t, const Vec3* pos,
                       const subdiv::SphereProjection& project, Vec3* sum) {
    const Vec3 r[3] = {pos[p.r[0]], pos[p.r[1]], pos[p.r[2]]};
    Vec3 m[3];
    for (int k = 0; k < 3; ++k) m[k] = project(subdiv::EdgeMidpoint{}(r[k], r[(k + 1) % 3]));
    const Vec3* child[4][3] = {
        {&m[0], &m[2], &r[0]}, {&m[1], &m[0], &r[1]}, {&m[2], &m[1], &r[2]}, {&m[1], &m[2], &m[0]}};
    for (int j = 0; j < 4; ++j) {
        const Vec3 c = OpenMesh::cross(*child[j][1] - *child[j][0], *child[j][2] - *child[j][0]);
        const double len = c.norm();
        if (!(len > 0.0)) continue;
        const Vec3 u = c * (1.0 / len);
        for (int k = 0; k < 3; ++k) sum[t[3 * j + k]] += u;
    }
}

#if defined(SUBDIVKIT_DIRECT_NORMALS_AVX2)
#define SUBDIVKIT_AVX2 __attribute__((target("avx2")))

/// One parent's four unit child normals, lane j child j, ready to add: (x, y) and z.
struct ParentNormals {
    __m128d uxy[4];
    alignas(32) double z[4];
    int nonzero;  // bit j: child j has non-zero area
};

/// add_parent_scalar's arithmetic with AVX2 (no FMA): the three midpoints in lanes 0-2, then
/// the four children in lanes 0-3, the same IEEE operations lane by lane. False when a
/// midpoint would throw or is not finite: the caller runs the scalar version, which throws
/// the same error.
[[gnu::always_inline]] SUBDIVKIT_AVX2 inline bool parent_normals_avx2(
    const Parent& p, const Vec3* pos, const subdiv::SphereProjection& project, ParentNormals& out) {
    const Vec3 &r0 = pos[p.r[0]], &r1 = pos[p.r[1]], &r2 = pos[p.r[2]];
    // Lane k: a = r_k, b = r_k+1; lane 3 repeats lane 0 (a harmless copy).
    __m256d a[3], b[3];
    for (int k = 0; k < 3; ++k) {
        a[k] = _mm256_setr_pd(r0[k], r1[k], r2[k], r0[k]);
        b[k] = _mm256_permute4x64_pd(a[k], _MM_SHUFFLE(1, 0, 2, 1));  // r1, r2, r0, r1
    }
    const __m256d half = _mm256_set1_pd(0.5), zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0),
                  rad = _mm256_set1_pd(project.sphere.radius);
    __m256d d[3], c[3];
    for (int k = 0; k < 3; ++k) {
        c[k] = _mm256_set1_pd(project.sphere.center[k]);
        d[k] = _mm256_sub_pd(_mm256_mul_pd(_mm256_add_pd(a[k], b[k]), half), c[k]);
    }
    const __m256d len = core::lanes::norm(d[0], d[1], d[2]);
    const __m256d inv = _mm256_div_pd(one, len);
    __m256d ok = _mm256_cmp_pd(len, zero, _CMP_GT_OQ);
    __m256d m[3];  // lane k: m_k
    for (int k = 0; k < 3; ++k) {
        m[k] = _mm256_add_pd(c[k], _mm256_mul_pd(_mm256_mul_pd(d[k], inv), rad));
        ok = _mm256_and_pd(ok, _mm256_cmp_pd(_mm256_sub_pd(m[k], m[k]), zero, _CMP_EQ_OQ));
    }
    if ((_mm256_movemask_pd(ok) & 7) != 7) return false;
    // Lane j: child j's corners p0, p1, p2.
    __m256d e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
        const __m256d p0 = _mm256_permute4x64_pd(m[k], _MM_SHUFFLE(1, 2, 1, 0));      // m0 m1 m2 m1
        const __m256d p1 = _mm256_permute4x64_pd(m[k], _MM_SHUFFLE(2, 1, 0, 2));      // m2 m0 m1 m2
        const __m256d p2 = _mm256_blend_pd(a[k], _mm256_permute4x64_pd(m[k], 0), 8);  // r0 r1 r2 m0
        e1[k] = _mm256_sub_pd(p1, p0);
        e2[k] = _mm256_sub_pd(p2, p0);
    }
    const __m256d cx = _mm256_sub_pd(_mm256_mul_pd(e1[1], e2[2]), _mm256_mul_pd(e1[2], e2[1]));
    const __m256d cy = _mm256_sub_pd(_mm256_mul_pd(e1[2], e2[0]), _mm256_mul_pd(e1[0], e2[2]));
    const __m256d cz = _mm256_sub_pd(_mm256_mul_pd(e1[0], e2[1]), _mm256_mul_pd(e1[1], e2[0]));
    const __m256d clen = core::lanes::norm(cx, cy, cz);
    out.nonzero = _mm256_movemask_pd(_mm256_cmp_pd(clen, zero, _CMP_GT_OQ));
    const __m256d cinv = _mm256_div_pd(one, clen);
    const __m256d ux = _mm256_mul_pd(cx, cinv), uy = _mm256_mul_pd(cy, cinv),
                  uz = _mm256_mul_pd(cz, cinv);
    const __m256d lo = _mm256_unpacklo_pd(ux, uy), hi = _mm256_unpackhi_pd(ux, uy);
    out.uxy[0] = _mm256_castpd256_pd128(lo);
    out.uxy[1] = _mm256_castpd256_pd128(hi);
    out.uxy[2] = _mm256_extractf128_pd(lo, 1);
    out.uxy[3] = _mm256_extractf128_pd(hi, 1);
    _mm256_store_pd(out.z, uz);
    return true;
}

/// s += the normals of `children` of q, one after the other.
[[gnu::always_inline]] SUBDIVKIT_AVX2 inline void add_in_order(
    Vec3& s, const ParentNormals& q, std::initializer_list<int> children) {
    __m128d xy = _mm_loadu_pd(s.data());
    double z = s[2];
    for (const int j : children) {
        xy = _mm_add_pd(xy, q.uxy[j]);
        z += q.z[j];
    }
    _mm_storeu_pd(s.data(), xy);
    s[2] = z;
}

/// Parents [0, n) of `triangles` in order with AVX2, each one's normals added before the
/// next one's are made (measured: making four before adding them is slower, 53 against
/// 49.5 ms at level 10: the adds to memory, not the square roots, are the time).
SUBDIVKIT_AVX2 void add_parents_avx2(const std::uint32_t* tri, std::uint64_t n,
                                     std::uint64_t nv_prev, std::uint64_t nv, const Vec3* pos,
                                     const subdiv::SphereProjection& project, Vec3* sum) {
    // The sums and points a parent reads are scattered; its triangles are read in order, so
    // those of a parent kAhead on say what to fetch (measured at level 10: 47.6 -> 45.4 ms
    // for the normals, 16-64 ahead alike).
    constexpr std::uint64_t kAhead = 64;
    for (std::uint64_t h = 0; h < n; ++h) {
        const std::uint32_t* t = tri + 12 * h;
        if (h + kAhead < n) {
            const std::uint32_t* u = t + 12 * kAhead;
            for (const int k : {0, 2, 3, 5, 6, 8})
                _mm_prefetch(reinterpret_cast<const char*>(sum + u[k]), _MM_HINT_T0);
            for (const int k : {2, 5, 8})
                _mm_prefetch(reinterpret_cast<const char*>(pos + u[k]), _MM_HINT_T0);
        }
        const Parent p = read_parent(t, h, nv_prev, nv);
        ParentNormals q;
        if (!parent_normals_avx2(p, pos, project, q)) {
            add_parent_scalar(p, t, pos, project, sum);
            continue;
        }
        if (q.nonzero == 15) {
            // The six vertices are distinct; each sum is read once and gets its children's
            // normals in face order (m_0: children 0, 1, 3; m_1: 1, 2, 3; m_2: 0, 2, 3), the
            // additions of the loop below.
            add_in_order(sum[p.r[0]], q, {0});
            add_in_order(sum[p.r[1]], q, {1});
            add_in_order(sum[p.r[2]], q, {2});
            add_in_order(sum[p.m[0]], q, {0, 1, 3});
            add_in_order(sum[p.m[1]], q, {1, 2, 3});
            add_in_order(sum[p.m[2]], q, {0, 2, 3});
            continue;
        }
        for (int j = 0; j < 4; ++j) {
            if (!(q.nonzero & (1 << j))) continue;
            for (int k = 0; k < 3; ++k) add_in_order(sum[t[3 * j + k]], q, {j});
        }
    }
}

#undef SUBDIVKIT_AVX2
#endif

/// The uniform sums of the last level, parent by parent (faces in order), from the points of
/// the level before.
void add_last_level(std::span<const std::uint32_t> triangles, const std::vector<Vec3>& pos,
                    std::uint64_t nv, const subdiv::SphereProjection& project,
                    std::vector<Vec3>& sum) {
    const std::uint64_t parents = triangles.size() / 12, nv_prev = pos.size();
#if defined(SUBDIVKIT_DIRECT_NORMALS_AVX2)
    if (normals::detail::uses_avx2())
        return add_parents_avx2(triangles.data(), parents, nv_prev, nv, pos.data(), project,
                                sum.data());
#endif
    for (std::uint64_t h = 0; h < parents; ++h) {
        const std::uint32_t* t = triangles.data() + 12 * h;
        add_parent_scalar(read_parent(t, h, nv_prev, nv), t, pos.data(), project, sum.data());
    }
}

}  // namespace

std::vector<core::Vec3> direct_points(const DirectOptions& opts,
                                      std::span<const std::uint32_t> triangles) {
    if (opts.level < 0)
        core::fail<core::InvalidInput>("direct_points: level ", opts.level, " is negative");
    const auto last = level_counts(subdiv::Scheme::midpoint, opts.base, opts.level);
    if (triangles.size() != 3 * last.faces)
        core::fail<core::InvalidInput>("direct_points: ", triangles.size(), " indices for a level ",
                                       opts.level, " sphere of ", last.faces, " faces");
    return points_through(opts, triangles, opts.level);
}

std::uint64_t face_average_bytes(std::uint64_t vertices) {
    return vertices * (3 * sizeof(float) + 2 * sizeof(core::Vec3));
}

void add_face_average_normals(const DirectOptions& opts, normals::Weighting weighting,
                              core::MeshBuffers& out) {
    if (weighting != normals::Weighting::uniform || opts.level == 0) {
        const auto points = direct_points(opts, out.indices);
        out.normals.resize(3 * points.size());
        normals::vertex_normals(points, out.indices, weighting, out.normals);
        return;
    }
    // Uniform: the last level's points are never stored; each parent face's midpoints are
    // made where its four children's normals are (each edge's twice, by its two faces, with
    // the same bits).
    const auto last = level_counts(subdiv::Scheme::midpoint, opts.base, opts.level);
    if (out.indices.size() != 3 * last.faces)
        core::fail<core::InvalidInput>("direct face average: ", out.indices.size(),
                                       " indices for a level ", opts.level, " sphere of ",
                                       last.faces, " faces");
    const auto before = points_through(opts, out.indices, opts.level - 1);
    std::vector<Vec3> sum(last.vertices, Vec3(0.0));
    add_last_level(out.indices, before, last.vertices, subdiv::SphereProjection(opts.sphere), sum);
    out.normals.resize(3 * sum.size());
    normals::detail::normalized_floats(sum, out.normals);
}

}  // namespace subdivkit::sphere
