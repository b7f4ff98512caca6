// The writer's array passes (gltf_scan.h). xyz triples are read four at a time as three
// vectors, a = (x0 y0 z0 x1), b = (y1 z1 x2 y2), c = (z2 x3 y3 z3): lane j of a, b, c always
// holds the same component, so per-lane minima and maxima need no shuffles until the end.

#include "subdivkit/io/gltf_scan.h"

#include <algorithm>
#include <cstddef>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <smmintrin.h>
#define SUBDIVKIT_SCAN_SSE41 1
#endif

namespace subdivkit::io::detail {

namespace {

#if defined(SUBDIVKIT_SCAN_SSE41)
// SSE4.1's unsigned maximum (pmaxud), where the processor has it: a third of the SSE2
// version's instructions. Compiled for SSE4.1 alone, called only after the CPUID check.
__attribute__((target("sse4.1"))) std::uint32_t largest_sse41(const std::uint32_t* p,
                                                              std::size_t n) {
    std::size_t i = 0;
    __m128i m0 = _mm_setzero_si128(), m1 = m0;
    for (; i + 8 <= n; i += 8) {
        m0 = _mm_max_epu32(m0, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i)));
        m1 = _mm_max_epu32(m1, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i + 4)));
    }
    alignas(16) std::uint32_t lanes[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(lanes), _mm_max_epu32(m0, m1));
    std::uint32_t best = std::max(std::max(lanes[0], lanes[1]), std::max(lanes[2], lanes[3]));
    for (; i < n; ++i) best = std::max(best, p[i]);
    return best;
}
#endif

}  // namespace

std::uint32_t largest(std::span<const std::uint32_t> values) {
    const std::uint32_t* p = values.data();
    const std::size_t n = values.size();
#if defined(SUBDIVKIT_SCAN_SSE41)
    static const bool sse41 = __builtin_cpu_supports("sse4.1");
    if (sse41) return largest_sse41(p, n);
#endif
    std::size_t i = 0;
    std::uint32_t best = 0;
#if defined(__SSE2__)
    if (n >= 8) {
        // Unsigned order as signed order of x ^ 2³¹ (SSE2 compares signed only).
        const __m128i bias = _mm_set1_epi32(static_cast<int>(0x80000000u));
        __m128i m0 = _mm_set1_epi32(static_cast<int>(0x80000000u)), m1 = m0;
        for (; i + 8 <= n; i += 8) {
            const __m128i x0 =
                _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i)), bias);
            const __m128i x1 =
                _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i + 4)), bias);
            const __m128i g0 = _mm_cmpgt_epi32(x0, m0), g1 = _mm_cmpgt_epi32(x1, m1);
            m0 = _mm_or_si128(_mm_and_si128(g0, x0), _mm_andnot_si128(g0, m0));
            m1 = _mm_or_si128(_mm_and_si128(g1, x1), _mm_andnot_si128(g1, m1));
        }
        alignas(16) std::uint32_t lanes[8];
        _mm_store_si128(reinterpret_cast<__m128i*>(lanes), _mm_xor_si128(m0, bias));
        _mm_store_si128(reinterpret_cast<__m128i*>(lanes + 4), _mm_xor_si128(m1, bias));
        for (const std::uint32_t v : lanes) best = std::max(best, v);
    }
#endif
    for (; i < n; ++i) best = std::max(best, p[i]);
    return best;
}

void vec3_bounds(std::span<const float> xyz, std::array<float, 3>& lo, std::array<float, 3>& hi) {
    const float* p = xyz.data();
    const std::size_t n = xyz.size() / 3 * 3;
    lo = {p[0], p[1], p[2]};
    hi = lo;
    std::size_t i = 3;
#if defined(__SSE2__)
    if (n >= 15) {
        // minps(x, m) is x < m ? x : m, std::min(m, x) lane by lane (maxps likewise), so each
        // lane folds its own subsequence exactly as the scalar loop would.
        const __m128 a0 = _mm_setr_ps(p[0], p[1], p[2], p[0]);
        const __m128 b0 = _mm_setr_ps(p[1], p[2], p[0], p[1]);
        const __m128 c0 = _mm_setr_ps(p[2], p[0], p[1], p[2]);
        __m128 la = a0, lb = b0, lc = c0, ha = a0, hb = b0, hc = c0;
        for (; i + 12 <= n; i += 12) {
            const __m128 a = _mm_loadu_ps(p + i), b = _mm_loadu_ps(p + i + 4),
                         c = _mm_loadu_ps(p + i + 8);
            la = _mm_min_ps(a, la), lb = _mm_min_ps(b, lb), lc = _mm_min_ps(c, lc);
            ha = _mm_max_ps(a, ha), hb = _mm_max_ps(b, hb), hc = _mm_max_ps(c, hc);
        }
        alignas(16) float l[12], h[12];
        _mm_store_ps(l, la), _mm_store_ps(l + 4, lb), _mm_store_ps(l + 8, lc);
        _mm_store_ps(h, ha), _mm_store_ps(h + 4, hb), _mm_store_ps(h + 8, hc);
        for (int j = 0; j < 12; ++j) {
            lo[j % 3] = std::min(lo[j % 3], l[j]);
            hi[j % 3] = std::max(hi[j % 3], h[j]);
        }
    }
#endif
    for (; i < n; i += 3)
        for (std::size_t k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[i + k]);
            hi[k] = std::max(hi[k], p[i + k]);
        }
    // Lanes fold different subsequences: where a bound is a zero, which zero came first is
    // decided again in order (rare: a sphere's bounds are ±r).
    for (std::size_t k = 0; k < 3; ++k) {
        if (lo[k] == 0.0f) {
            float m = p[k];
            for (std::size_t j = k; j < n; j += 3) m = std::min(m, p[j]);
            lo[k] = m;
        }
        if (hi[k] == 0.0f) {
            float m = p[k];
            for (std::size_t j = k; j < n; j += 3) m = std::max(m, p[j]);
            hi[k] = m;
        }
    }
}

bool all_squared_lengths_within(std::span<const float> xyz, float lo, float hi) {
    const float* p = xyz.data();
    const std::size_t n = xyz.size() / 3 * 3;
    std::size_t i = 0;
    bool ok = true;
#if defined(__SSE2__)
    const __m128 vlo = _mm_set1_ps(lo), vhi = _mm_set1_ps(hi);
    __m128 good = _mm_castsi128_ps(_mm_set1_epi32(-1));
    for (; i + 12 <= n; i += 12) {
        const __m128 a = _mm_loadu_ps(p + i), b = _mm_loadu_ps(p + i + 4),
                     c = _mm_loadu_ps(p + i + 8);
        // x = (a0 a3 b2 c1), y = (a1 b0 b3 c2), z = (a2 b1 c0 c3).
        const __m128 bc_x = _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 1, 2, 2));  // b2 b2 c1 c1
        const __m128 x = _mm_shuffle_ps(a, bc_x, _MM_SHUFFLE(2, 0, 3, 0));
        const __m128 ab_y = _mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1));  // a1 a1 b0 b0
        const __m128 bc_y = _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3));  // b3 b3 c2 c2
        const __m128 y = _mm_shuffle_ps(ab_y, bc_y, _MM_SHUFFLE(2, 0, 2, 0));
        const __m128 ab_z = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2));  // a2 a2 b1 b1
        const __m128 z = _mm_shuffle_ps(ab_z, c, _MM_SHUFFLE(3, 0, 2, 0));
        const __m128 sq = _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)),
                                     _mm_mul_ps(z, z));
        good = _mm_and_ps(good, _mm_and_ps(_mm_cmpge_ps(sq, vlo), _mm_cmple_ps(sq, vhi)));
    }
    ok = _mm_movemask_ps(good) == 0xF;
#endif
    for (; i < n; i += 3) {
        const float sq = (p[i] * p[i] + p[i + 1] * p[i + 1]) + p[i + 2] * p[i + 2];
        ok &= sq >= lo && sq <= hi;
    }
    return ok;
}

}  // namespace subdivkit::io::detail

#undef SUBDIVKIT_SCAN_SSE41
