// Based on: the lecture's recursive divideTriangle on the tetrahedron, unrolled level by level
// over flat arrays, and the numbering of subdiv::split_1to4 (subdiv/split_numbering.h), which
// it replays exactly: old vertices keep their ids, edge e's midpoint is vertex V + e, face f's
// children are 4f + k (corner k) and 4f + 3 (centre), old edge e splits into 2e and 2e + 1,
// and face f's inner edges are 2E + 3f + k.
//
// A face record is six uint32: its corners v_k and its halfedges h_k = 2e + s (from v_k to
// v_k+1 along edge e, s = 1 when it runs against the edge's own direction). Level l's records
// sit at the end of the index array, [N − 6F_l, N); expanding them to level l + 1 in place is
// safe front to back, because the children of face f end before the record of face f + 1
// begins (24f + 24 − 24F ≤ 6f + 6 − 6F for f < F). The last level writes index triples from
// the front the same way (12f + 12 ≤ 6F + 6f + 6).

#include "subdivkit/sphere/direct.h"

#include "subdivkit/sphere/base.h"

#include "subdivkit/core/cpu.h"
#include "subdivkit/core/error.h"
#include "subdivkit/core/parallel.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/rules.h"
#include "subdivkit/subdiv/split.h"
#include "subdivkit/subdiv/split_numbering.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define SUBDIVKIT_DIRECT_AVX2 1
#endif

namespace subdivkit::sphere {

namespace {

using core::Vec3;

struct LevelCounts {
    std::uint64_t v, e, f;
};

LevelCounts counts_at(shapes::Base base, int level) {
    const auto c = level_counts(subdiv::Scheme::midpoint, base, level);
    return {c.vertices, c.edges, c.faces};
}

void check(const DirectOptions& opts) {
    if (opts.level < 0)
        core::fail<core::InvalidInput>("direct_sphere: level ", opts.level, " is negative");
    if (opts.level > max_direct_level(opts.base))
        core::fail<core::InvalidInput>("direct_sphere: level ", opts.level, " from the ",
                                       shapes::to_string(opts.base),
                                       " has more vertices than "
                                       "uint32 indices address (deepest: ",
                                       max_direct_level(opts.base), ")");
}

/// One new vertex of the last level: the midpoint of pos[a] and pos[b] becomes vertex m.
struct NewVertex {
    std::uint32_t a, b, m;
};

/// For one new vertex, rounded to float, into slot v.m of the outputs (vertex id_base + v.m): its point project(rule(pos[a], pos[b])), the generic
/// path's bits, and its normal u = project.normal(rule(pos[a], pos[b])), the unit direction
/// that point was made from (project(q) is on_sphere(u)), so one square root and one division
/// give both. The generic path takes the normal of the projected point instead: the two
/// normals agree to 1 float ulp (tests/sphere/direct_test). The reference the paired
/// version below must match bit for bit.
void place_one(const NewVertex& v, const Vec3* pos, const subdiv::SphereProjection& project,
               float* out_pos, float* out_nrm, std::uint32_t id_base) {
    const Vec3 u = project.normal(subdiv::EdgeMidpoint{}(pos[v.a], pos[v.b]));
    const Vec3 p = project.on_sphere(u);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        core::fail<core::InvalidInput>("direct_sphere: new vertex ", id_base + v.m,
                                       " is not finite");
    float* q = out_pos + 3 * std::size_t(v.m);
    for (int k = 0; k < 3; ++k) q[k] = static_cast<float>(p[k]);
    if (out_nrm) {
        float* o = out_nrm + 3 * std::size_t(v.m);
        for (int k = 0; k < 3; ++k) o[k] = static_cast<float>(u[k]);
    }
}

#if defined(__SSE2__)
/// Lane 0 of the xyz vectors `c` rounded to float as the triple q0, lane 1 as q1: cvtpd2ps
/// rounds as static_cast<float> does (both by MXCSR, round to nearest), two lanes at a time.
void store_two(const __m128d (&c)[3], float* q0, float* q1) {
    const __m128 x = _mm_cvtpd_ps(c[0]), y = _mm_cvtpd_ps(c[1]), z = _mm_cvtpd_ps(c[2]);
    const __m128 xy = _mm_unpacklo_ps(x, y);  // x0 y0 x1 y1
    _mm_storel_pi(reinterpret_cast<__m64*>(q0), xy);
    _mm_storeh_pi(reinterpret_cast<__m64*>(q1), xy);
    _mm_store_ss(q0 + 2, z);
    _mm_store_ss(q1 + 2, _mm_shuffle_ps(z, z, _MM_SHUFFLE(1, 1, 1, 1)));
}

/// Two new vertices at once with SSE2: the very operations of EdgeMidpoint,
/// SphereProjection::normal and on_sphere, in their order (OpenMesh's norm() is
/// sqrt((x² + y²) + z²), a vector times a scalar multiplies each component), one lane per
/// vertex: the points `p` and unit directions `u`. IEEE arithmetic is exact per lane, so the
/// bits equal the scalar functions'. False for a pair that would throw (a point at the centre,
/// a non-finite result): the caller redoes it with them, which throw the same error. Inlined,
/// so that p and u stay in registers.
[[gnu::always_inline]] inline bool project_two(const NewVertex& v0, const NewVertex& v1,
                                               const Vec3* pos,
                                               const subdiv::SphereProjection& project,
                                               __m128d (&p)[3], __m128d (&u)[3]) {
    const Vec3 &a0 = pos[v0.a], &b0 = pos[v0.b], &a1 = pos[v1.a], &b1 = pos[v1.b];
    const __m128d half = _mm_set1_pd(0.5), zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
    const __m128d r = _mm_set1_pd(project.sphere.radius);
    __m128d c[3], d[3];
    for (int k = 0; k < 3; ++k) {
        c[k] = _mm_set1_pd(project.sphere.center[k]);
        const __m128d mid =
            _mm_mul_pd(_mm_add_pd(_mm_set_pd(a1[k], a0[k]), _mm_set_pd(b1[k], b0[k])), half);
        d[k] = _mm_sub_pd(mid, c[k]);
    }
    __m128d sq = _mm_mul_pd(d[0], d[0]);
    sq = _mm_add_pd(sq, _mm_mul_pd(d[1], d[1]));
    sq = _mm_add_pd(sq, _mm_mul_pd(d[2], d[2]));
    const __m128d len = _mm_sqrt_pd(sq);
    const __m128d inv = _mm_div_pd(one, len);
    __m128d finite = _mm_cmpgt_pd(len, zero);
    for (int k = 0; k < 3; ++k) {
        u[k] = _mm_mul_pd(d[k], inv);
        p[k] = _mm_add_pd(c[k], _mm_mul_pd(u[k], r));
        finite = _mm_and_pd(finite, _mm_cmpeq_pd(_mm_sub_pd(p[k], p[k]), zero));
    }
    return _mm_movemask_pd(finite) == 3;
}

/// place_one for two vertices, the same bits.
void place_two(const NewVertex& v0, const NewVertex& v1, const Vec3* pos,
               const subdiv::SphereProjection& project, float* out_pos, float* out_nrm,
               std::uint32_t id_base) {
    __m128d p[3], u[3];
    if (!project_two(v0, v1, pos, project, p, u)) {
        place_one(v0, pos, project, out_pos, out_nrm, id_base);
        place_one(v1, pos, project, out_pos, out_nrm, id_base);
        return;
    }
    store_two(p, out_pos + 3 * std::size_t(v0.m), out_pos + 3 * std::size_t(v1.m));
    if (out_nrm) store_two(u, out_nrm + 3 * std::size_t(v0.m), out_nrm + 3 * std::size_t(v1.m));
}
#endif

/// The last level's old vertices [begin, end), into `out_pos` (`out_nrm`) from vertex `begin`'s
/// slot on: their double points rounded to float and, with `out_nrm`, their normals
/// project.normal(p), two at a time with SSE2 (the same operations
/// lane by lane, so the same bits; a pair with a point at the centre is left to the scalar
/// loop, which throws project.normal's error).
void old_vertices(const Vec3* pos, std::uint32_t begin, std::uint32_t end,
                  const subdiv::SphereProjection& project, float* out_pos, float* out_nrm) {
    const std::uint32_t nv = end;
    std::uint32_t v = begin;
#if defined(__SSE2__)
    if (out_nrm) {
        const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
        __m128d c[3];
        for (int k = 0; k < 3; ++k) c[k] = _mm_set1_pd(project.sphere.center[k]);
        for (; v + 2 <= nv; v += 2) {
            const Vec3 &p0 = pos[v], &p1 = pos[v + 1];
            __m128d p[3], d[3], u[3];
            for (int k = 0; k < 3; ++k) {
                p[k] = _mm_set_pd(p1[k], p0[k]);
                d[k] = _mm_sub_pd(p[k], c[k]);
            }
            __m128d sq = _mm_mul_pd(d[0], d[0]);
            sq = _mm_add_pd(sq, _mm_mul_pd(d[1], d[1]));
            sq = _mm_add_pd(sq, _mm_mul_pd(d[2], d[2]));
            const __m128d len = _mm_sqrt_pd(sq);
            if (_mm_movemask_pd(_mm_cmpgt_pd(len, zero)) != 3) break;
            const __m128d inv = _mm_div_pd(one, len);
            for (int k = 0; k < 3; ++k) u[k] = _mm_mul_pd(d[k], inv);
            const std::size_t at = 3 * std::size_t(v - begin);
            store_two(p, out_pos + at, out_pos + at + 3);
            store_two(u, out_nrm + at, out_nrm + at + 3);
        }
    }
#endif
    for (; v < nv; ++v) {
        const std::size_t at = 3 * std::size_t(v - begin);
        for (int k = 0; k < 3; ++k) out_pos[at + k] = static_cast<float>(pos[v][k]);
        if (out_nrm) {
            const Vec3 n = project.normal(pos[v]);
            for (int k = 0; k < 3; ++k) out_nrm[at + k] = static_cast<float>(n[k]);
        }
    }
}

/// The new vertices `batch[0, n)`, in order: two at a time with SSE2.
void place_batch(const NewVertex* batch, int n, const Vec3* pos,
                 const subdiv::SphereProjection& project, float* out_pos, float* out_nrm,
                 std::uint32_t id_base) {
    int i = 0;
#if defined(__SSE2__)
    for (; i + 2 <= n; i += 2)
        place_two(batch[i], batch[i + 1], pos, project, out_pos, out_nrm, id_base);
#endif
    for (; i < n; ++i) place_one(batch[i], pos, project, out_pos, out_nrm, id_base);
}

#if defined(SUBDIVKIT_DIRECT_AVX2) && defined(__SSE2__)
// The AVX2 twin of place_batch: the functions marked AVX2 below are compiled for it (without
// FMA, so no contraction changes a bit) and called only where the CPU has it.
#define SUBDIVKIT_AVX2 __attribute__((target("avx2")))

/// The four xyz lanes of `w` rounded to float (vcvtpd2ps rounds as static_cast<float>, by
/// MXCSR), lane j to the triple of vertex v[j].m.
SUBDIVKIT_AVX2 void store_four(const __m256d (&w)[3], const NewVertex* v, float* out) {
    const __m128 x = _mm256_cvtpd_ps(w[0]), y = _mm256_cvtpd_ps(w[1]), z = _mm256_cvtpd_ps(w[2]);
    const __m128 lo = _mm_unpacklo_ps(x, y), hi = _mm_unpackhi_ps(x, y);
    float zs[4];
    _mm_storeu_ps(zs, z);
    float* q[4];
    for (int j = 0; j < 4; ++j) q[j] = out + 3 * std::size_t(v[j].m);
    _mm_storel_pi(reinterpret_cast<__m64*>(q[0]), lo);
    _mm_storeh_pi(reinterpret_cast<__m64*>(q[1]), lo);
    _mm_storel_pi(reinterpret_cast<__m64*>(q[2]), hi);
    _mm_storeh_pi(reinterpret_cast<__m64*>(q[3]), hi);
    for (int j = 0; j < 4; ++j) q[j][2] = zs[j];
}

/// place_batch four at a time: project_two's operations on four lanes (a + b is summed in
/// pairs of xy before the lanes are transposed: the same IEEE additions), the same bits. A
/// group of four that would throw goes to place_one in order, which throws the same error.
SUBDIVKIT_AVX2 void place_batch_avx2(const NewVertex* batch, int n, const Vec3* pos,
                                     const subdiv::SphereProjection& project, float* out_pos,
                                     float* out_nrm, std::uint32_t id_base) {
    const __m256d half = _mm256_set1_pd(0.5), zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0),
                  r = _mm256_set1_pd(project.sphere.radius);
    __m256d c[3];
    for (int k = 0; k < 3; ++k) c[k] = _mm256_set1_pd(project.sphere.center[k]);
    int i = 0;
    for (; i + 4 <= n; i += 4) {
        const NewVertex* v = batch + i;
        __m128d sxy[4];
        double sz[4];
        for (int j = 0; j < 4; ++j) {
            const Vec3 &a = pos[v[j].a], &b = pos[v[j].b];
            sxy[j] = _mm_add_pd(_mm_loadu_pd(a.data()), _mm_loadu_pd(b.data()));
            sz[j] = a[2] + b[2];
        }
        const __m256d s02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(sxy[0]), sxy[2], 1);
        const __m256d s13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(sxy[1]), sxy[3], 1);
        const __m256d sum[3] = {_mm256_unpacklo_pd(s02, s13), _mm256_unpackhi_pd(s02, s13),
                                _mm256_loadu_pd(sz)};
        __m256d d[3];
        for (int k = 0; k < 3; ++k) d[k] = _mm256_sub_pd(_mm256_mul_pd(sum[k], half), c[k]);
        __m256d sq = _mm256_mul_pd(d[0], d[0]);
        sq = _mm256_add_pd(sq, _mm256_mul_pd(d[1], d[1]));
        sq = _mm256_add_pd(sq, _mm256_mul_pd(d[2], d[2]));
        const __m256d len = _mm256_sqrt_pd(sq);
        const __m256d inv = _mm256_div_pd(one, len);
        __m256d finite = _mm256_cmp_pd(len, zero, _CMP_GT_OQ);
        __m256d u[3], p[3];
        for (int k = 0; k < 3; ++k) {
            u[k] = _mm256_mul_pd(d[k], inv);
            p[k] = _mm256_add_pd(c[k], _mm256_mul_pd(u[k], r));
            finite = _mm256_and_pd(finite,
                                   _mm256_cmp_pd(_mm256_sub_pd(p[k], p[k]), zero, _CMP_EQ_OQ));
        }
        if (_mm256_movemask_pd(finite) != 15) {
            for (int j = 0; j < 4; ++j) place_one(v[j], pos, project, out_pos, out_nrm, id_base);
            continue;
        }
        store_four(p, v, out_pos);
        if (out_nrm) store_four(u, v, out_nrm);
    }
    for (; i < n; ++i) place_one(batch[i], pos, project, out_pos, out_nrm, id_base);
}

#undef SUBDIVKIT_AVX2
#endif

/// The placement of the last level's new vertices detail::uses_avx2() chose.
using PlaceBatch = void (*)(const NewVertex*, int, const Vec3*, const subdiv::SphereProjection&,
                            float*, float*, std::uint32_t);
PlaceBatch chosen_place_batch() {
#if defined(SUBDIVKIT_DIRECT_AVX2) && defined(__SSE2__)
    if (detail::uses_avx2()) return place_batch_avx2;
#endif
    return place_batch;
}

/// A new vertex of a level but the last, in double: pos[m] = project(rule(pos[a], pos[b])),
/// the generic path's point.
void place_one_double(const NewVertex& v, Vec3* pos, const subdiv::SphereProjection& project) {
    const Vec3 p = project(subdiv::EdgeMidpoint{}(pos[v.a], pos[v.b]));
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        core::fail<core::InvalidInput>("direct_sphere: new vertex ", v.m, " is not finite");
    pos[v.m] = p;
}

/// place_one_double for `batch[0, n)`, in order, two at a time with SSE2 (project(q) is
/// on_sphere(normal(q)) bit for bit, project_two's operations).
void place_batch_double(const NewVertex* batch, int n, Vec3* pos,
                        const subdiv::SphereProjection& project) {
    int i = 0;
#if defined(__SSE2__)
    for (; i + 2 <= n; i += 2) {
        __m128d p[3], u[3];
        if (!project_two(batch[i], batch[i + 1], pos, project, p, u)) {
            place_one_double(batch[i], pos, project);
            place_one_double(batch[i + 1], pos, project);
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            _mm_storel_pd(&pos[batch[i].m][k], p[k]);
            _mm_storeh_pd(&pos[batch[i + 1].m][k], p[k]);
        }
    }
#endif
    for (; i < n; ++i) place_one_double(batch[i], pos, project);
}

/// An edge of the level before the last: the ends of its own (even) halfedge, whose midpoint
/// is the last level's vertex V + e.
struct Edge {
    std::uint32_t a, b;
};

/// The last level's new vertices V + e for edges [e0, e1), into `out_pos` (`out_nrm`) from
/// vertex V + e0's slot on, a batch at a time in vertex order (the same arithmetic whatever
/// the order: each vertex is its own).
void new_vertices(const Edge* ends, std::uint32_t e0, std::uint32_t e1, std::uint32_t nv,
                  const Vec3* pos, const subdiv::SphereProjection& project, float* out_pos,
                  float* out_nrm) {
    constexpr std::uint32_t kBatch = 256;
    NewVertex batch[kBatch];
    const PlaceBatch place = chosen_place_batch();
    for (std::uint32_t e = e0; e < e1;) {
        const std::uint32_t n = std::min(kBatch, e1 - e);
        for (std::uint32_t i = 0; i < n; ++i) batch[i] = {ends[e + i].a, ends[e + i].b, i};
        const std::size_t at = 3 * std::size_t(e - e0);
        place(batch, static_cast<int>(n), pos, project, out_pos + at,
              out_nrm ? out_nrm + at : nullptr, nv + e);
        e += n;
    }
}

/// The last level's index triples for faces [begin, end) of the level before, four
/// triangles a face, into `out` from face `begin`'s first triple on. `records` points at face
/// `begin`'s record; each is read before its face's triangles are written, so `out` may run
/// over the records behind it (direct_sphere's in-place last level). `bypass_cache`: store
/// past the cache where `out` is 16-byte aligned (an array not read again soon), else plain
/// stores (a chunk about to be written to a file from the cache).
void last_triangles(const std::uint32_t* records, std::uint32_t begin, std::uint32_t end,
                    std::uint32_t nv, std::uint32_t* out, bool bypass_cache) {
#if defined(__SSE2__)
    const bool stream = bypass_cache && (reinterpret_cast<std::uintptr_t>(out) & 15) == 0;
#else
    (void)bypass_cache;
#endif
    for (std::uint32_t f = begin; f < end; ++f, records += 6) {
        std::uint32_t r[6];
        std::memcpy(r, records, sizeof r);  // before the children overwrite it
        const std::uint32_t m[3] = {subdiv::split_numbering::midpoint(nv, r[3]),
                                    subdiv::split_numbering::midpoint(nv, r[4]),
                                    subdiv::split_numbering::midpoint(nv, r[5])};
        // Triangles as OpenMesh's face-vertex circulator lists them: from the target of the
        // face's halfedge. Corner k = (v_k, m_k, m_k+2) starts at v_k, the centre at m_0.
        std::uint32_t* t = out + 12 * std::size_t(f - begin);
#if defined(__SSE2__)
        if (stream) {
            // Straight to memory, not read first: 48 bytes, three aligned 16-byte stores.
            __m128i* q = reinterpret_cast<__m128i*>(t);
            _mm_stream_si128(q, _mm_setr_epi32(int(m[0]), int(m[2]), int(r[0]), int(m[1])));
            _mm_stream_si128(q + 1, _mm_setr_epi32(int(m[0]), int(r[1]), int(m[2]), int(m[1])));
            _mm_stream_si128(q + 2, _mm_setr_epi32(int(r[2]), int(m[1]), int(m[2]), int(m[0])));
            continue;
        }
#endif
        const std::uint32_t tri[12] = {m[0], m[2], r[0], m[1], m[0], r[1],
                                       m[2], m[1], r[2], m[1], m[2], m[0]};
        std::memcpy(t, tri, sizeof tri);
    }
#if defined(__SSE2__)
    if (stream) _mm_sfence();  // the streamed stores are seen before whatever this thread does next
#endif
}

/// One level but the last, for faces [begin, end) of a level with `nv` vertices and `ne`
/// edges: new double points (vertex V + e from the face that holds edge e's own halfedge 2e,
/// as project(rule(from, to))) and the children's records, written at `next` + 24f. `records` points
/// at face `begin`'s record. With `ends` (the level before the last), also the next level's
/// edges: old edge e's halves 2e (a → m) and 2e + 1 (m → b) from the face holding 2e, and the
/// face's inner edges 2E + 3f + k (m_k → m_k+2), each the ends of its even halfedge.
void expand_faces(const std::uint32_t* records, std::uint32_t begin, std::uint32_t end,
                  std::uint32_t nv, std::uint32_t ne, Vec3* pos,
                  const subdiv::SphereProjection& project, std::uint32_t* next, Edge* ends) {
#if defined(__SSE2__)
    const bool stream = (reinterpret_cast<std::uintptr_t>(next) & 15) == 0;
#endif
    // New vertices are gathered (no branch) and placed a batch at a time, as on the last level.
    constexpr int kBatch = 256;
    NewVertex batch[kBatch + 3];
    int n = 0;
    for (std::uint32_t f = begin; f < end; ++f, records += 6) {
        std::uint32_t r[6];
        std::memcpy(r, records, sizeof r);
        std::uint32_t m[3], first[3], second[3], even[3];
        for (int k = 0; k < 3; ++k) {
            const auto side = subdiv::split_numbering::side(nv, ne, f, k, r[3 + k]);
            m[k] = side.m;
            first[k] = side.first;
            second[k] = side.second;
            even[k] = side.even;
            batch[n] = {r[k], r[(k + 1) % 3], m[k]};
            n += static_cast<int>(~r[3 + k] & 1);
        }
        if (ends) {
            // Odd sides write their halves to a scratch pair (no branch on the coin toss).
            Edge scratch[2];
            for (int k = 0; k < 3; ++k) {
                Edge* halves = (r[3 + k] & 1) ? scratch : ends + 2 * std::size_t(r[3 + k] >> 1);
                halves[0] = {r[k], m[k]};
                halves[1] = {m[k], r[(k + 1) % 3]};
            }
            Edge* inner = ends + 2 * std::size_t(ne) + 3 * std::size_t(f);
            for (int k = 0; k < 3; ++k) inner[k] = {m[k], m[(k + 2) % 3]};
        }
        if (n >= kBatch) {
            place_batch_double(batch, n, pos, project);
            n = 0;
        }
        // Corner k: (v_k, m_k, m_k+2) with halfedges first_k, even_k, second_k+2; the
        // centre: (m_0, m_1, m_2) with the inner edges' odd halfedges.
        const std::uint32_t children[24] = {
            r[0],    m[0],      m[2],    first[0],  even[0], second[2],   r[1],        m[1],
            m[0],    first[1],  even[1], second[0], r[2],    m[2],        m[1],        first[2],
            even[2], second[1], m[0],    m[1],      m[2],    even[1] + 1, even[2] + 1, even[0] + 1};
#if defined(__SSE2__)
        if (stream) {
            // Straight to memory, not read first: 96 bytes, six aligned 16-byte stores.
            __m128i* q = reinterpret_cast<__m128i*>(next + 24 * std::size_t(f));
            for (int j = 0; j < 6; ++j)
                _mm_stream_si128(q + j,
                                 _mm_loadu_si128(reinterpret_cast<const __m128i*>(children) + j));
            continue;
        }
#endif
        std::memcpy(next + 24 * std::size_t(f), children, sizeof children);
    }
    place_batch_double(batch, n, pos, project);
#if defined(__SSE2__)
    _mm_sfence();
#endif
}

/// Two threads over a level whose faces are split at `half`, where the second half, run in
/// place, overwrites the first half's records (6·half uint32 at `records`): chunk 0 copies
/// them to `copy`, says so, and runs `front(copy)`; chunk 1 runs `back(wait_for_copy)`, which
/// calls wait_for_copy() before its first write over those records. So the copy is no serial
/// step. Either thread may take either chunk; a thread alone runs chunk 0 first, so the wait
/// cannot block.
template <class Front, class Back>
void two_halves(const std::uint32_t* records, std::uint32_t half, std::uint32_t* copy,
                const Front& front, const Back& back) {
    std::atomic<bool> copied{false};
    core::parallel_for(2, 1, 2, [&](std::size_t chunk, std::size_t) {
        if (chunk == 0) {
            std::memcpy(copy, records, 6 * sizeof(std::uint32_t) * half);
            copied.store(true, std::memory_order_release);
            copied.notify_one();
            front(static_cast<const std::uint32_t*>(copy));
        } else {
            back([&] { copied.wait(false, std::memory_order_acquire); });
        }
    });
}

std::atomic<int> avx2_choice{-1};  // −1: the CPU's; 0: SSE2; 1: AVX2 (force_avx2)

}  // namespace

namespace detail {

bool cpu_has_avx2() {
#if defined(SUBDIVKIT_DIRECT_AVX2)
    return core::cpu_has_avx2();
#else
    return false;
#endif
}

bool uses_avx2() {
    const int choice = avx2_choice.load(std::memory_order_relaxed);
    return choice < 0 ? cpu_has_avx2() : choice == 1;
}

void force_avx2(std::optional<bool> on) {
    if (on.value_or(false) && !cpu_has_avx2())
        core::fail<core::InvalidInput>("direct_sphere: this CPU has no AVX2");
    avx2_choice.store(on ? int(*on) : -1, std::memory_order_relaxed);
}

}  // namespace detail

int max_direct_level(shapes::Base base) {
    int level = 0;
    while (counts_at(base, level + 1).v <= 0xFFFFFFFFull) ++level;
    return level;
}

DirectSize direct_size(const DirectOptions& opts) {
    if (opts.level < 0)
        core::fail<core::InvalidInput>("direct_sphere: level ", opts.level, " is negative");
    const auto c = counts_at(opts.base, opts.level);
    DirectSize s;
    s.vertices = c.v;
    s.faces = c.f;
    s.output_bytes = c.v * 12 * (opts.normals ? 2 : 1) + c.f * 12;
    const auto prev = counts_at(opts.base, opts.level > 0 ? opts.level - 1 : 0);
    s.peak_bytes = s.output_bytes + prev.v * sizeof(Vec3) + prev.e * sizeof(Edge) +
                   (opts.threads > 1 ? prev.f / 2 * 24 : 0);
    return s;
}

struct DirectLastLevel::State {
    DirectOptions opts;
    subdiv::SphereProjection project;
    LevelCounts last{}, before{};  // level L and L − 1 (for L = 0 both the base's)
    bool two = false;              // the last two levels on two threads (direct_sphere)
    std::vector<Vec3> pos;         // double points of level L − 1 (for L = 0 the base's)
    // Edges of level L − 1 (L ≥ 1) and, without a caller's buffer, the face records: every
    // element is written before it is read, so neither is cleared first (new T[n]).
    std::unique_ptr<Edge[]> ends;
    std::unique_ptr<std::uint32_t[]> own_records;
    std::vector<std::uint32_t> copy;
    const std::uint32_t* records = nullptr;     // face records of level L − 1 (L ≥ 1)
    std::vector<std::uint32_t> base_triangles;  // L = 0: the base's index triples
    std::unique_ptr<core::ProgressStage> progress;

    /// Levels 0 .. L − 1 with the face records in `rec_buf`'s last 6·F(L − 1) uint32 (its
    /// own storage when null), the level before the last also making `ends`.
    State(const DirectOptions& o, std::uint32_t* rec_buf, std::size_t rec_n)
        : opts(o), project(o.sphere) {
        check(opts);
        const int levels = opts.level;
        last = counts_at(opts.base, levels);
        before = counts_at(opts.base, levels > 0 ? levels - 1 : 0);
        std::uint64_t faces_made = 0;
        for (int level = 1; opts.progress && level <= levels; ++level)
            faces_made += counts_at(opts.base, level).f;
        progress = std::make_unique<core::ProgressStage>(opts.progress, "faces made", faces_made);

        // Level 0 from the OpenMesh base (four to twenty faces), so that its halfedge
        // numbering is OpenMesh's own.
        const auto base = base_mesh(opts.base, opts.sphere);
        pos.resize(before.v);
        for (auto v : base.vertices()) pos[v.idx()] = base.point(v);
        if (levels == 0) {
            for (auto f : base.faces())
                for (auto v : base.fv_range(f))
                    base_triangles.push_back(static_cast<std::uint32_t>(v.idx()));
            return;
        }
        if (!rec_buf) {
            rec_n = 6 * std::size_t(before.f);
            own_records.reset(new std::uint32_t[rec_n]);
            rec_buf = own_records.get();
        }
        ends.reset(new Edge[before.e]);

        // Level 0 records at the end of the buffer.
        LevelCounts c = counts_at(opts.base, 0);
        std::uint32_t* rec = rec_buf + rec_n - 6 * c.f;
        for (auto f : base.faces()) {
            const auto h0 = base.halfedge_handle(f);
            const auto h1 = base.next_halfedge_handle(h0);
            const auto h2 = base.next_halfedge_handle(h1);
            std::uint32_t* r = rec + 6 * f.idx();
            r[0] = static_cast<std::uint32_t>(base.from_vertex_handle(h0).idx());
            r[1] = static_cast<std::uint32_t>(base.from_vertex_handle(h1).idx());
            r[2] = static_cast<std::uint32_t>(base.from_vertex_handle(h2).idx());
            r[3] = static_cast<std::uint32_t>(h0.idx());
            r[4] = static_cast<std::uint32_t>(h1.idx());
            r[5] = static_cast<std::uint32_t>(h2.idx());
        }
        if (levels == 1)
            for (auto e : base.edges()) {
                const auto h = base.halfedge_handle(e, 0);
                ends[e.idx()] = {static_cast<std::uint32_t>(base.from_vertex_handle(h).idx()),
                                 static_cast<std::uint32_t>(base.to_vertex_handle(h).idx())};
            }

        // A second thread pays for its start only on large levels (measured: slower up to
        // level 8 from the tetrahedron, 65536 faces before the last); it then shares the last
        // two levels.
        const auto nf_last = static_cast<std::uint32_t>(before.f);
        two = opts.threads > 1 && nf_last >= (1u << 17);
        // The records a first half reads while the second half's output overwrites them
        // (direct_sphere's last level's first half is the largest).
        copy.resize(two ? 6 * std::size_t(nf_last / 2) : 0);

        // Levels 1 .. L − 1.
        for (int level = 1; level < levels; ++level) {
            const auto nv = static_cast<std::uint32_t>(c.v), ne = static_cast<std::uint32_t>(c.e);
            const auto nf = static_cast<std::uint32_t>(c.f);
            std::uint32_t* next = rec_buf + rec_n - 24 * std::size_t(nf);
            Edge* e = level == levels - 1 ? ends.get() : nullptr;
            if (two && level == levels - 1) {
                // Face f's children end at next + 24(f + 1), the first half's records begin at
                // next + 18 nf: faces below 3nf/4 overwrite none of them.
                const std::uint32_t half = nf / 2, safe_end = nf / 4 * 3;
                two_halves(
                    rec, half, copy.data(),
                    [&](const std::uint32_t* r) {
                        expand_faces(r, 0, half, nv, ne, pos.data(), project, next, e);
                    },
                    [&](const auto& wait_for_copy) {
                        const std::uint32_t* r = rec + 6 * std::size_t(half);
                        expand_faces(r, half, safe_end, nv, ne, pos.data(), project, next, e);
                        wait_for_copy();
                        expand_faces(r + 6 * std::size_t(safe_end - half), safe_end, nf, nv, ne,
                                     pos.data(), project, next, e);
                    });
            } else {
                expand_faces(rec, 0, nf, nv, ne, pos.data(), project, next, e);
            }
            rec = next;
            c = counts_at(opts.base, level);
            progress->advance(c.f);
        }
        records = rec;
    }

    /// Vertices [begin, end) into `out_pos` (`out_nrm`) from vertex begin's slot on.
    void vertices(std::uint64_t begin, std::uint64_t end, float* out_pos, float* out_nrm) const {
        if (!opts.normals) out_nrm = nullptr;
        const auto nv = static_cast<std::uint32_t>(before.v);
        const auto b = static_cast<std::uint32_t>(begin), e = static_cast<std::uint32_t>(end);
        if (opts.level == 0 || b < nv) {
            const std::uint32_t old_end = opts.level == 0 ? e : std::min(e, nv);
            old_vertices(pos.data(), b, old_end, project, out_pos, out_nrm);
        }
        if (opts.level > 0 && e > nv) {
            const std::uint32_t first = std::max(b, nv);
            const std::size_t at = 3 * std::size_t(first - b);
            new_vertices(ends.get(), first - nv, e - nv, nv, pos.data(), project, out_pos + at,
                         out_nrm ? out_nrm + at : nullptr);
        }
    }

    /// The triangles of faces [begin, end) of the level before, from `recs` (face begin's
    /// record) into `out` (face begin's first triple), in chunks for the progress reports.
    void faces(const std::uint32_t* recs, std::uint32_t begin, std::uint32_t end,
               std::uint32_t* out, bool bypass_cache) const {
        if (opts.level == 0) {
            std::memcpy(out, base_triangles.data() + 12 * std::size_t(begin),
                        12 * sizeof(std::uint32_t) * (end - begin));
            return;
        }
        const auto nv = static_cast<std::uint32_t>(before.v);
        const std::uint32_t chunk = opts.progress ? std::max(1u << 16, uint32_t(before.f / 64))
                                                  : uint32_t(before.f);
        for (std::uint32_t b = begin; b < end;) {
            const std::uint32_t e = end - b > chunk ? b + chunk : end;
            last_triangles(recs + 6 * std::size_t(b - begin), b, e, nv,
                           out + 12 * std::size_t(b - begin), bypass_cache);
            progress->advance(4 * std::uint64_t(e - b));
            b = e;
        }
    }
};

DirectLastLevel::DirectLastLevel(const DirectOptions& opts)
    : s_(std::make_unique<State>(opts, nullptr, 0)) {}

DirectLastLevel::~DirectLastLevel() = default;

std::uint64_t DirectLastLevel::vertex_count() const { return s_->last.v; }
std::uint64_t DirectLastLevel::triangle_count() const { return s_->last.f; }
bool DirectLastLevel::has_normals() const { return s_->opts.normals; }

void DirectLastLevel::vertices(std::uint64_t begin, std::uint64_t end, float* positions,
                               float* normals) const {
    if (begin > end || end > s_->last.v)
        core::fail<core::InvalidInput>("DirectLastLevel: vertices [", begin, ", ", end, ") of ",
                                       s_->last.v);
    s_->vertices(begin, end, positions, normals);
}

void DirectLastLevel::triangles(std::uint64_t begin, std::uint64_t end,
                                std::uint32_t* indices) const {
    if (begin > end || end > s_->last.f || begin % triangle_step || end % triangle_step)
        core::fail<core::InvalidInput>("DirectLastLevel: triangles [", begin, ", ", end, ") of ",
                                       s_->last.f, " (multiples of 4)");
    const auto b = static_cast<std::uint32_t>(begin / 4), e = static_cast<std::uint32_t>(end / 4);
    s_->faces(s_->opts.level == 0 ? nullptr : s_->records + 6 * std::size_t(b), b, e, indices,
              false);
}

void direct_sphere(const DirectOptions& opts, core::MeshBuffers& out) {
    check(opts);
    const LevelCounts last = counts_at(opts.base, opts.level);
    const std::size_t n_idx = 3 * std::size_t(last.f);
    // Resized only when the size differs: a reused buffer is not cleared again.
    if (out.positions.size() != 3 * last.v) out.positions.resize(3 * last.v);
    if (opts.normals) {
        if (out.normals.size() != 3 * last.v) out.normals.resize(3 * last.v);
    } else {
        out.normals.clear();
    }
    if (out.indices.size() != n_idx) out.indices.resize(n_idx);
    float* out_pos = out.positions.data();
    float* out_nrm = opts.normals ? out.normals.data() : nullptr;
    std::uint32_t* idx = out.indices.data();

    // The face records live in the tail of the index array, which the last level's triangles
    // then overwrite front to back (12f + 12 ≤ 6F + 6f + 6: face f's triangles end before the
    // record of face f + 1 begins).
    DirectLastLevel::State s(opts, idx, n_idx);
    const auto nv = static_cast<std::uint32_t>(s.before.v);
    const auto nf = static_cast<std::uint32_t>(s.before.f);
    const auto v_all = static_cast<std::uint32_t>(last.v);
    if (!s.two) {
        s.vertices(0, v_all, out_pos, out_nrm);
        s.faces(s.records, 0, opts.level == 0 ? std::uint32_t(last.f / 4) : nf, idx, true);
        return;
    }
    // Two threads, each half of the old and half of the new vertices, then half of the faces:
    // the first half writes the front half of the index array, which holds no records,
    // reading a copy of its records (the second half's output overwrites them from its first
    // face on); the second half runs in place.
    const std::uint32_t half = nf / 2, old_half = nv / 2, new_half = nv + (v_all - nv) / 2;
    const auto vertices = [&](std::uint32_t b, std::uint32_t e) {
        s.vertices(b, e, out_pos + 3 * std::size_t(b),
                   out_nrm ? out_nrm + 3 * std::size_t(b) : nullptr);
    };
    two_halves(
        s.records, half, s.copy.data(),
        [&](const std::uint32_t* r) {
            vertices(0, old_half);
            vertices(nv, new_half);
            s.faces(r, 0, half, idx, true);
        },
        [&](const auto& wait_for_copy) {
            vertices(old_half, nv);
            vertices(new_half, v_all);
            wait_for_copy();
            s.faces(s.records + 6 * std::size_t(half), half, nf, idx + 12 * std::size_t(half),
                    true);
        });
}

}  // namespace subdivkit::sphere
