#include "subdivkit/normals/face_average.h"

#include "subdivkit/core/cpu.h"
#include "subdivkit/core/error.h"
#include "subdivkit/core/lanes.h"

#include <algorithm>
#include <atomic>

#include <cmath>
#include <cstring>
#include <limits>
#include <ranges>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace subdivkit::normals {

std::string_view to_string(Weighting w) {
    switch (w) {
        case Weighting::uniform: return "uniform";
        case Weighting::area: return "area";
        case Weighting::angle: return "angle";
        case Weighting::max: return "max";
    }
    return "?";
}

Weighting parse_weighting(std::string_view name) {
    for (Weighting w : {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max})
        if (name == to_string(w)) return w;
    core::fail<core::InvalidInput>("unknown normal weighting '", name,
                                   "' (expected uniform, area, angle or max)");
}

namespace detail {

// Two lanes do what the scalar loops do, operation for operation: OpenMesh's norm() is
// sqrt((x² + y²) + z²) and a vector times a scalar multiplies each component, so each lane's
// bits are the scalar result's. The square roots and divisions are most of the time here.

void add_unit_normals(std::span<const FaceCross> faces, std::vector<core::Vec3>& sum) {
    std::size_t i = 0;
#if defined(__SSE2__)
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
    for (; i + 2 <= faces.size(); i += 2) {
        const FaceCross &f0 = faces[i], &f1 = faces[i + 1];
        __m128d c[3];
        for (int k = 0; k < 3; ++k) c[k] = _mm_set_pd(f1.cross[k], f0.cross[k]);
        __m128d sq = _mm_mul_pd(c[0], c[0]);
        sq = _mm_add_pd(sq, _mm_mul_pd(c[1], c[1]));
        sq = _mm_add_pd(sq, _mm_mul_pd(c[2], c[2]));
        const __m128d len = _mm_sqrt_pd(sq);
        const int nonzero = _mm_movemask_pd(_mm_cmpgt_pd(len, zero));
        const __m128d inv = _mm_div_pd(one, len);
        alignas(16) double u[3][2];
        for (int k = 0; k < 3; ++k) _mm_store_pd(u[k], _mm_mul_pd(c[k], inv));
        for (int lane = 0; lane < 2; ++lane) {
            if (!(nonzero & (1 << lane))) continue;
            const core::Vec3 unit(u[0][lane], u[1][lane], u[2][lane]);
            for (const int v : faces[i + lane].idx) sum[v] += unit;
        }
    }
#endif
    for (; i < faces.size(); ++i) {
        const double twice_area = faces[i].cross.norm();
        if (!(twice_area > 0.0)) continue;
        const core::Vec3 unit = faces[i].cross * (1.0 / twice_area);
        for (const int v : faces[i].idx) sum[v] += unit;
    }
}

namespace {

#if defined(__SSE2__)
/// Lanes (x, y, z of two vectors) divided by their norms, or 0 where the norm is 0 or not
/// finite (a NaN fails both tests): the scalar loop's operations.
inline void normalize_two(__m128d (&c)[3]) {
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0),
                  inf = _mm_set1_pd(std::numeric_limits<double>::infinity());
    const __m128d len = core::lanes::norm(c[0], c[1], c[2]);
    const __m128d keep = _mm_and_pd(_mm_cmpgt_pd(len, zero), _mm_cmplt_pd(len, inf));
    const __m128d inv = _mm_div_pd(one, len);
    for (int k = 0; k < 3; ++k) c[k] = _mm_and_pd(keep, _mm_mul_pd(c[k], inv));
}
#endif

inline core::Vec3 normalized_or_zero(const core::Vec3& n) {
    const double len = n.norm();
    return len > 0.0 && std::isfinite(len) ? n * (1.0 / len) : core::Vec3(0.0);
}

}  // namespace

void normalize_or_zero(std::vector<core::Vec3>& normals) {
    std::size_t i = 0;
#if defined(__SSE2__)
    for (; i + 2 <= normals.size(); i += 2) {
        core::Vec3 &n0 = normals[i], &n1 = normals[i + 1];
        __m128d c[3];
        for (int k = 0; k < 3; ++k) c[k] = _mm_set_pd(n1[k], n0[k]);
        normalize_two(c);
        alignas(16) double u[3][2];
        for (int k = 0; k < 3; ++k) _mm_store_pd(u[k], c[k]);
        n0 = core::Vec3(u[0][0], u[1][0], u[2][0]);
        n1 = core::Vec3(u[0][1], u[1][1], u[2][1]);
    }
#endif
    for (; i < normals.size(); ++i) normals[i] = normalized_or_zero(normals[i]);
}

void normalized_floats(std::span<const core::Vec3> sums, std::span<float> out) {
    std::size_t i = 0;
#if defined(__SSE2__)
    // Read once, written once: cvtpd2ps rounds as static_cast<float> (MXCSR, to nearest).
    for (; i + 2 <= sums.size(); i += 2) {
        const core::Vec3 &n0 = sums[i], &n1 = sums[i + 1];
        __m128d c[3];
        for (int k = 0; k < 3; ++k) c[k] = _mm_set_pd(n1[k], n0[k]);
        normalize_two(c);
        alignas(16) float f[3][4];
        for (int k = 0; k < 3; ++k) _mm_store_ps(f[k], _mm_cvtpd_ps(c[k]));
        float* o = out.data() + 3 * i;
        const float six[6] = {f[0][0], f[1][0], f[2][0], f[0][1], f[1][1], f[2][1]};
        std::memcpy(o, six, sizeof six);
    }
#endif
    for (; i < sums.size(); ++i) {
        const core::Vec3 n = normalized_or_zero(sums[i]);
        for (int k = 0; k < 3; ++k) out[3 * i + std::size_t(k)] = static_cast<float>(n[k]);
    }
}

}  // namespace detail

namespace {

using core::Vec3;

std::atomic<int> avx2_choice{-1};  // −1: the CPU's; 0: SSE2; 1: AVX2 (detail::force_avx2)

/// Throws for the first index of faces [begin, end) that is out of range, in face order.
void check_faces(const std::uint32_t* tri, std::size_t begin, std::size_t end, std::size_t nv) {
    for (std::size_t f = begin; f < end; ++f)
        for (int k = 0; k < 3; ++k)
            if (tri[3 * f + std::size_t(k)] >= nv)
                core::fail<core::InvalidInput>("vertex_normals: triangle ", f, " refers to vertex ",
                                               tri[3 * f + std::size_t(k)], " of ", nv);
}

/// Faces [begin, end), one at a time: the reference the lanes below match bit for bit
/// (sum_unit_normals' operations: (p1 − p0) × (p2 − p0), OpenMesh's norm(), one division, the
/// unit normal added to each corner in order, faces of zero area skipped).
void add_faces_scalar(const Vec3* pts, const std::uint32_t* tri, std::size_t begin, std::size_t end,
                      std::size_t nv, Vec3* sum) {
    check_faces(tri, begin, end, nv);
    for (std::size_t f = begin; f < end; ++f) {
        const std::uint32_t* t = tri + 3 * f;
        const Vec3 c = OpenMesh::cross(pts[t[1]] - pts[t[0]], pts[t[2]] - pts[t[0]]);
        const double len = c.norm();
        if (!(len > 0.0)) continue;
        const Vec3 u = c * (1.0 / len);
        for (int k = 0; k < 3; ++k) sum[t[k]] += u;
    }
}

/// How many faces ahead the loops below prefetch their corners' points and sums: the
/// triangles are read in order, the points and sums they index are scattered. Measured
/// (peers_bench, level 10 / level 8 against the direct path): none 1.62-1.69 / 1.65-1.69,
/// 32 1.48-1.49 / 1.58-1.59, 128 1.36-1.42 / 1.56.
constexpr std::size_t kAhead = 128;

#if defined(__SSE2__)
/// sum[v] += u for the x, y pair `xy` and the z `z`, in that order per component.
inline void add_to(Vec3& s, __m128d xy, double z) {
    _mm_storeu_pd(s.data(), _mm_add_pd(_mm_loadu_pd(s.data()), xy));
    s[2] += z;
}

/// Face j's unit normal (uxy[j], z[j]) added to its corners t[3j + k] in order, for each
/// face j of the N with bit j of `nonzero` set (non-zero area), in face order.
template <int N>
[[gnu::always_inline]] inline void add_units(Vec3* sum, const std::uint32_t* t,
                                             const __m128d (&uxy)[N], const double (&z)[N],
                                             int nonzero) {
    for (int j = 0; j < N; ++j)
        if (nonzero & (1 << j))
            for (int k = 0; k < 3; ++k) add_to(sum[t[3 * j + k]], uxy[j], z[j]);
}

inline void prefetch_face(const Vec3* pts, const Vec3* sum, const std::uint32_t* t) {
    for (int k = 0; k < 3; ++k) {
        _mm_prefetch(reinterpret_cast<const char*>(pts + t[k]), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(sum + t[k]), _MM_HINT_T0);
    }
}

/// add_faces_scalar two faces at a time: the same operations, one lane a face.
void add_faces_sse2(const Vec3* pts, const std::uint32_t* tri, std::size_t nf, std::size_t nv,
                    Vec3* sum) {
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
    std::size_t f = 0;
    for (; f + 2 <= nf; f += 2) {
        const std::uint32_t* t = tri + 3 * f;
        if (f + kAhead + 2 <= nf)
            prefetch_face(pts, sum, t + 3 * kAhead), prefetch_face(pts, sum, t + 3 * kAhead + 3);
        if (std::max({t[0], t[1], t[2], t[3], t[4], t[5]}) >= nv) check_faces(tri, f, f + 2, nv);
        __m128d exy[2][2], ez[2][2];  // [face][edge]
        for (int j = 0; j < 2; ++j) {
            const Vec3 &a = pts[t[3 * j]], &b = pts[t[3 * j + 1]], &c = pts[t[3 * j + 2]];
            const __m128d axy = _mm_loadu_pd(a.data());
            exy[j][0] = _mm_sub_pd(_mm_loadu_pd(b.data()), axy);
            exy[j][1] = _mm_sub_pd(_mm_loadu_pd(c.data()), axy);
            ez[j][0] = _mm_set_sd(b[2] - a[2]);
            ez[j][1] = _mm_set_sd(c[2] - a[2]);
        }
        // Lane j is face j.
        __m128d e[2][3];
        for (int i = 0; i < 2; ++i) {
            e[i][0] = _mm_unpacklo_pd(exy[0][i], exy[1][i]);
            e[i][1] = _mm_unpackhi_pd(exy[0][i], exy[1][i]);
            e[i][2] = _mm_unpacklo_pd(ez[0][i], ez[1][i]);
        }
        const __m128d cx = _mm_sub_pd(_mm_mul_pd(e[0][1], e[1][2]), _mm_mul_pd(e[0][2], e[1][1]));
        const __m128d cy = _mm_sub_pd(_mm_mul_pd(e[0][2], e[1][0]), _mm_mul_pd(e[0][0], e[1][2]));
        const __m128d cz = _mm_sub_pd(_mm_mul_pd(e[0][0], e[1][1]), _mm_mul_pd(e[0][1], e[1][0]));
        const __m128d len = core::lanes::norm(cx, cy, cz);
        const int nonzero = _mm_movemask_pd(_mm_cmpgt_pd(len, zero));
        const __m128d inv = _mm_div_pd(one, len);
        const __m128d ux = _mm_mul_pd(cx, inv), uy = _mm_mul_pd(cy, inv), uz = _mm_mul_pd(cz, inv);
        const __m128d uxy[2] = {_mm_unpacklo_pd(ux, uy), _mm_unpackhi_pd(ux, uy)};
        alignas(16) double z[2];
        _mm_store_pd(z, uz);
        add_units(sum, t, uxy, z, nonzero);
    }
    add_faces_scalar(pts, tri, f, nf, nv, sum);
}
#endif

#if defined(__x86_64__) || defined(__i386__)
#define SUBDIVKIT_NORMALS_AVX2 __attribute__((target("avx2")))

/// add_faces_sse2 four faces at a time (compiled for AVX2 without FMA, so no contraction
/// changes a bit; called only where the CPU has it): the same operations lane by lane.
SUBDIVKIT_NORMALS_AVX2 void add_faces_avx2(const Vec3* pts, const std::uint32_t* tri,
                                           std::size_t nf, std::size_t nv, Vec3* sum) {
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
    const __m128i top = _mm_set1_epi32(static_cast<int>(nv - 1));
    std::size_t f = 0;
    for (; f + 4 <= nf; f += 4) {
        const std::uint32_t* t = tri + 3 * f;
        if (f + kAhead + 4 <= nf)
            for (std::size_t j = 0; j < 4; ++j) prefetch_face(pts, sum, t + 3 * (kAhead + j));
        // Twelve indices, each ≤ nv − 1 (nv ≥ 1 here: a face has corners).
        const __m128i i0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(t)),
                      i1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(t + 4)),
                      i2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(t + 8));
        const __m128i hi = _mm_max_epu32(_mm_max_epu32(i0, i1), i2);
        if (_mm_movemask_epi8(_mm_cmpeq_epi32(_mm_max_epu32(hi, top), top)) != 0xFFFF)
            check_faces(tri, f, f + 4, nv);
        __m128d exy[4][2];
        double ez[2][4];
        for (int j = 0; j < 4; ++j) {
            const Vec3 &a = pts[t[3 * j]], &b = pts[t[3 * j + 1]], &c = pts[t[3 * j + 2]];
            const __m128d axy = _mm_loadu_pd(a.data());
            exy[j][0] = _mm_sub_pd(_mm_loadu_pd(b.data()), axy);
            exy[j][1] = _mm_sub_pd(_mm_loadu_pd(c.data()), axy);
            ez[0][j] = b[2] - a[2];
            ez[1][j] = c[2] - a[2];
        }
        // Lane j is face j: x and y transposed as in direct.cpp's place_batch_avx2.
        __m256d e[2][3];
        for (int i = 0; i < 2; ++i) {
            const __m256d s02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(exy[0][i]), exy[2][i],
                                                     1);
            const __m256d s13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(exy[1][i]), exy[3][i],
                                                     1);
            e[i][0] = _mm256_unpacklo_pd(s02, s13);
            e[i][1] = _mm256_unpackhi_pd(s02, s13);
            e[i][2] = _mm256_loadu_pd(ez[i]);
        }
        const __m256d cx = _mm256_sub_pd(_mm256_mul_pd(e[0][1], e[1][2]),
                                         _mm256_mul_pd(e[0][2], e[1][1]));
        const __m256d cy = _mm256_sub_pd(_mm256_mul_pd(e[0][2], e[1][0]),
                                         _mm256_mul_pd(e[0][0], e[1][2]));
        const __m256d cz = _mm256_sub_pd(_mm256_mul_pd(e[0][0], e[1][1]),
                                         _mm256_mul_pd(e[0][1], e[1][0]));
        const __m256d len = core::lanes::norm(cx, cy, cz);
        const int nonzero = _mm256_movemask_pd(_mm256_cmp_pd(len, zero, _CMP_GT_OQ));
        const __m256d inv = _mm256_div_pd(one, len);
        const __m256d ux = _mm256_mul_pd(cx, inv), uy = _mm256_mul_pd(cy, inv),
                      uz = _mm256_mul_pd(cz, inv);
        // Back to faces: (x, y) of faces 0 and 2 in lo, of 1 and 3 in hi.
        const __m256d lo = _mm256_unpacklo_pd(ux, uy), hi2 = _mm256_unpackhi_pd(ux, uy);
        const __m128d uxy[4] = {_mm256_castpd256_pd128(lo), _mm256_castpd256_pd128(hi2),
                                _mm256_extractf128_pd(lo, 1), _mm256_extractf128_pd(hi2, 1)};
        alignas(32) double z[4];
        _mm256_store_pd(z, uz);
        add_units(sum, t, uxy, z, nonzero);
    }
    add_faces_scalar(pts, tri, f, nf, nv, sum);
}

#undef SUBDIVKIT_NORMALS_AVX2
#endif

/// The uniform face loop over the flat arrays, on the lanes detail::uses_avx2() chose.
void add_unit_normals_flat(const Vec3* pts, const std::uint32_t* tri, std::size_t nf,
                           std::size_t nv, Vec3* sum) {
#if defined(__x86_64__) || defined(__i386__)
    if (detail::uses_avx2()) return add_faces_avx2(pts, tri, nf, nv, sum);
#endif
#if defined(__SSE2__)
    add_faces_sse2(pts, tri, nf, nv, sum);
#else
    add_faces_scalar(pts, tri, 0, nf, nv, sum);
#endif
}

/// The unnormalised sums of `weighting` over the flat arrays, checked.
std::vector<Vec3> flat_sums(std::span<const Vec3> points, std::span<const std::uint32_t> triangles,
                            Weighting weighting) {
    if (triangles.size() % 3 != 0)
        core::fail<core::InvalidInput>("vertex_normals: ", triangles.size(),
                                       " indices is not a multiple of 3");
    if (points.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        core::fail<core::InvalidInput>("vertex_normals: ", points.size(),
                                       " vertices are more than int indexes");
    std::vector<Vec3> sum(points.size(), Vec3(0.0));
    const std::size_t nf = triangles.size() / 3;
    if (weighting == Weighting::uniform) {
        add_unit_normals_flat(points.data(), triangles.data(), nf, points.size(), sum.data());
        return sum;
    }
    const auto corners = [&](std::size_t f, int(&idx)[3], Vec3(&p)[3]) {
        check_faces(triangles.data(), f, f + 1, points.size());
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = triangles[3 * f + static_cast<std::size_t>(k)];
            idx[k] = static_cast<int>(v);
            p[k] = points[v];
        }
    };
    const auto faces = std::views::iota(std::size_t{0}, nf);
    switch (weighting) {
        case Weighting::uniform: break;
        case Weighting::area:
            detail::sum_weighted_normals<Weighting::area>(faces, corners, sum);
            break;
        case Weighting::angle:
            detail::sum_weighted_normals<Weighting::angle>(faces, corners, sum);
            break;
        case Weighting::max:
            detail::sum_weighted_normals<Weighting::max>(faces, corners, sum);
            break;
    }
    return sum;
}

}  // namespace

namespace detail {

bool uses_avx2() {
    const int choice = avx2_choice.load(std::memory_order_relaxed);
    return choice < 0 ? core::cpu_has_avx2() : choice == 1;
}

void force_avx2(std::optional<bool> on) {
    if (on.value_or(false) && !core::cpu_has_avx2())
        core::fail<core::InvalidInput>("normals: this CPU has no AVX2");
    avx2_choice.store(on ? int(*on) : -1, std::memory_order_relaxed);
}

}  // namespace detail

std::vector<core::Vec3> vertex_normals(std::span<const core::Vec3> points,
                                       std::span<const std::uint32_t> triangles,
                                       Weighting weighting) {
    auto sum = flat_sums(points, triangles, weighting);
    detail::normalize_or_zero(sum);
    return sum;
}

void vertex_normals(std::span<const core::Vec3> points, std::span<const std::uint32_t> triangles,
                    Weighting weighting, std::span<float> out) {
    if (out.size() != 3 * points.size())
        core::fail<core::InvalidInput>("vertex_normals: ", out.size(), " floats for ",
                                       points.size(), " vertices");
    detail::normalized_floats(flat_sums(points, triangles, weighting), out);
}

}  // namespace subdivkit::normals
