// Phong and Blinn-Phong shading of a tile's visible samples in SIMD: two doubles a lane group in
// SSE2 (the x86-64 baseline), eight (two registers of four) in AVX2 where the CPU has it (chosen
// at run time, compiled for that target in this file only). The lighting program of lighting.h (specialised per
// light, the terms it kept) is evaluated lane by lane with exactly the operations, in exactly
// the order, of its scalar functions and of glm (dot = (x·x + y·y) + z·z, length = sqrt(dot),
// normalize = v · (1 / length), safe_normalize = v / length, max(a, 0) = a < 0 ? 0 : a), no
// FMA, so both widths give the same bits. The one difference from LightingProgram::shade is
// the power (the specular exponent, the spot exponent): std::pow has no SIMD twin, so
// whole_pow (a whole exponent up to 64, by binary powering) or vector_pow (shade_lanes.inc)
// computes it within a few ulp; raster_test bounds the difference.

#include "subdivkit/raster/pipeline.h"

#include "subdivkit/core/error.h"

#include <atomic>

#include <immintrin.h>

namespace subdivkit::raster::detail {

namespace sse2 {

/// Two doubles, one a lane.
struct D {
    __m128d v;
};
constexpr int lanes = 2;
inline D splat(double a) { return {_mm_set1_pd(a)}; }
inline D operator+(D a, D b) { return {_mm_add_pd(a.v, b.v)}; }
inline D operator-(D a, D b) { return {_mm_sub_pd(a.v, b.v)}; }
inline D operator*(D a, D b) { return {_mm_mul_pd(a.v, b.v)}; }
inline D operator/(D a, D b) { return {_mm_div_pd(a.v, b.v)}; }
inline D operator-(D a) { return {_mm_xor_pd(a.v, _mm_set1_pd(-0.0))}; }
inline D sqrt(D a) { return {_mm_sqrt_pd(a.v)}; }
/// std::max(a, 0.0): a < 0 ? 0 : a (NaN and −0 kept, as std::max keeps them).
inline D max0(D a) { return {_mm_max_pd(_mm_setzero_pd(), a.v)}; }
inline D min(D a, D b) { return {_mm_min_pd(a.v, b.v)}; }
/// mask ? a : b, lane by lane (mask all ones or all zeros).
inline D select(D mask, D a, D b) {
    return {_mm_or_pd(_mm_and_pd(mask.v, a.v), _mm_andnot_pd(mask.v, b.v))};
}
inline D cmpgt(D a, D b) { return {_mm_cmpgt_pd(a.v, b.v)}; }
inline D cmplt(D a, D b) { return {_mm_cmplt_pd(a.v, b.v)}; }
inline D cmple(D a, D b) { return {_mm_cmple_pd(a.v, b.v)}; }
inline D cmpnlt(D a, D b) { return {_mm_cmpnlt_pd(a.v, b.v)}; }
inline D gather(const double* a, const std::uint32_t* at) {
    return {_mm_set_pd(a[at[1]], a[at[0]])};
}
inline void store(double* out, D a) { _mm_store_pd(out, a.v); }
/// The unbiased exponent of a positive normal x, as a double (exact).
inline D exponent_of(D x) {
    const __m128i e = _mm_srli_epi64(_mm_castpd_si128(x.v), 52);
    const __m128d big = _mm_castsi128_pd(_mm_add_epi64(e, _mm_set1_epi64x(0x4330000000000000)));
    return {_mm_sub_pd(big, _mm_set1_pd(0x1p52 + 1023.0))};
}
/// The significand of x in [1, 2).
inline D mantissa_of(D x) {
    const __m128i bits = _mm_and_si128(_mm_castpd_si128(x.v), _mm_set1_epi64x(0x000FFFFFFFFFFFFF));
    return {_mm_castsi128_pd(_mm_or_si128(bits, _mm_set1_epi64x(0x3FF0000000000000)))};
}
/// 2^k from k + 1.5 · 2^52 (k an integer in [−1022, 1023]).
inline D power_of_two(D shifted) {
    const __m128i k = _mm_add_epi64(_mm_castpd_si128(shifted.v),
                                    _mm_set1_epi64x(1023 - 0x4338000000000000));
    return {_mm_castsi128_pd(_mm_slli_epi64(k, 52))};
}

#include "shade_lanes.inc"

}  // namespace sse2

// The AVX2 kernel: everything from here to the pop compiled for AVX2 (without FMA, so no
// contraction changes a bit), called only where the CPU has it.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif

namespace avx2 {

/// Eight doubles, one a lane, in two registers: the kernel's long dependency chains (the
/// power's polynomials, the divisions) of the two halves interleave (the Part 2 scene's Phong
/// frame at 1024² on one thread 3–4 % shorter than with one register of four).
struct D {
    __m256d a, b;
};
constexpr int lanes = 8;
inline D splat(double x) { return {_mm256_set1_pd(x), _mm256_set1_pd(x)}; }
#define SUBDIVKIT_AVX2_BINARY(op, f) \
    inline D operator op(D x, D y) { return {f(x.a, y.a), f(x.b, y.b)}; }
SUBDIVKIT_AVX2_BINARY(+, _mm256_add_pd)
SUBDIVKIT_AVX2_BINARY(-, _mm256_sub_pd)
SUBDIVKIT_AVX2_BINARY(*, _mm256_mul_pd)
SUBDIVKIT_AVX2_BINARY(/, _mm256_div_pd)
#undef SUBDIVKIT_AVX2_BINARY
inline D operator-(D x) {
    const __m256d sign = _mm256_set1_pd(-0.0);
    return {_mm256_xor_pd(x.a, sign), _mm256_xor_pd(x.b, sign)};
}
inline D sqrt(D x) { return {_mm256_sqrt_pd(x.a), _mm256_sqrt_pd(x.b)}; }
inline D max0(D x) {
    return {_mm256_max_pd(_mm256_setzero_pd(), x.a), _mm256_max_pd(_mm256_setzero_pd(), x.b)};
}
inline D min(D x, D y) { return {_mm256_min_pd(x.a, y.a), _mm256_min_pd(x.b, y.b)}; }
inline D select(D mask, D x, D y) {
    return {_mm256_blendv_pd(y.a, x.a, mask.a), _mm256_blendv_pd(y.b, x.b, mask.b)};
}
// The predicates of SSE2's cmpgt, cmplt, cmple (ordered) and cmpnlt (unordered: NaN true).
template <int P>
inline D compare(D x, D y) {
    return {_mm256_cmp_pd(x.a, y.a, P), _mm256_cmp_pd(x.b, y.b, P)};
}
inline D cmpgt(D x, D y) { return compare<_CMP_GT_OS>(x, y); }
inline D cmplt(D x, D y) { return compare<_CMP_LT_OS>(x, y); }
inline D cmple(D x, D y) { return compare<_CMP_LE_OS>(x, y); }
inline D cmpnlt(D x, D y) { return compare<_CMP_NLT_US>(x, y); }
inline D gather(const double* x, const std::uint32_t* at) {
    return {_mm256_set_pd(x[at[3]], x[at[2]], x[at[1]], x[at[0]]),
            _mm256_set_pd(x[at[7]], x[at[6]], x[at[5]], x[at[4]])};
}
inline void store(double* out, D x) {
    _mm256_store_pd(out, x.a);
    _mm256_store_pd(out + 4, x.b);
}
inline __m256d exponent_of(__m256d x) {
    const __m256i e = _mm256_srli_epi64(_mm256_castpd_si256(x), 52);
    const __m256d big =
        _mm256_castsi256_pd(_mm256_add_epi64(e, _mm256_set1_epi64x(0x4330000000000000)));
    return _mm256_sub_pd(big, _mm256_set1_pd(0x1p52 + 1023.0));
}
inline D exponent_of(D x) { return {exponent_of(x.a), exponent_of(x.b)}; }
inline __m256d mantissa_of(__m256d x) {
    const __m256i bits = _mm256_and_si256(_mm256_castpd_si256(x),
                                          _mm256_set1_epi64x(0x000FFFFFFFFFFFFF));
    return _mm256_castsi256_pd(_mm256_or_si256(bits, _mm256_set1_epi64x(0x3FF0000000000000)));
}
inline D mantissa_of(D x) { return {mantissa_of(x.a), mantissa_of(x.b)}; }
inline __m256d power_of_two(__m256d shifted) {
    const __m256i k = _mm256_add_epi64(_mm256_castpd_si256(shifted),
                                       _mm256_set1_epi64x(1023 - 0x4338000000000000));
    return _mm256_castsi256_pd(_mm256_slli_epi64(k, 52));
}
inline D power_of_two(D shifted) { return {power_of_two(shifted.a), power_of_two(shifted.b)}; }

#include "shade_lanes.inc"

}  // namespace avx2

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif

namespace {

std::atomic<int> forced_simd{-1};  // −1: the CPU's best

}  // namespace

Simd simd_level() {
    const int forced = forced_simd.load(std::memory_order_relaxed);
    if (forced >= 0) return static_cast<Simd>(forced);
    return cpu_has_avx2() ? Simd::avx2 : Simd::sse2;
}

void force_simd(std::optional<Simd> level) {
    if (level == Simd::avx2 && !cpu_has_avx2())
        core::fail<core::InvalidInput>("raster: this CPU has no AVX2");
    forced_simd.store(level ? static_cast<int>(*level) : -1, std::memory_order_relaxed);
}

void shade_phong(const LightingProgram& program, const DrawContext& ctx, std::size_t count,
                 const std::uint32_t* sample, const PhongInputs& in, glm::vec3* out) {
    if (count == 0) return;
    if (simd_level() == Simd::avx2) avx2::shade(program, ctx, count, sample, in, out);
    else sse2::shade(program, ctx, count, sample, in, out);
}

void simd_pow(const double* x, double y, std::size_t count, double* out) {
    if (count == 0) return;
    if (simd_level() == Simd::avx2) avx2::pow_batch<true>(x, y, count, out);
    else sse2::pow_batch<true>(x, y, count, out);
}

void simd_power(const double* x, double y, std::size_t count, double* out) {
    if (count == 0) return;
    if (simd_level() == Simd::avx2) avx2::pow_batch<false>(x, y, count, out);
    else sse2::pow_batch<false>(x, y, count, out);
}

void shade_vertices(const LightingProgram& program, const DrawContext& ctx, std::size_t count,
                    const std::uint32_t* vertex, const dvec3* p_world, const dvec3* n_world,
                    bool negate, dvec3* out) {
    if (count == 0) return;
    if (simd_level() == Simd::avx2)
        avx2::shade_vertices(program, ctx, count, vertex, p_world, n_world, negate, out);
    else sse2::shade_vertices(program, ctx, count, vertex, p_world, n_world, negate, out);
}

}  // namespace subdivkit::raster::detail
