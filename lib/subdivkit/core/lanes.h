#pragma once
// Lane arithmetic the SIMD kernels share: OpenMesh's norm(), sqrt((x² + y²) + z²), on two
// (SSE2) or four (AVX2) vectors at once, lane j the scalar operations' bits. The AVX2 overload
// is compiled for AVX2 (without FMA, so no contraction changes a bit) and may be called only
// from code that runs where the CPU has it (core::cpu_has_avx2).

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace subdivkit::core::lanes {

#if defined(__SSE2__)
/// ‖(x, y, z)‖ of two vectors, one a lane.
[[gnu::always_inline]] inline __m128d norm(__m128d x, __m128d y, __m128d z) {
    __m128d sq = _mm_mul_pd(x, x);
    sq = _mm_add_pd(sq, _mm_mul_pd(y, y));
    sq = _mm_add_pd(sq, _mm_mul_pd(z, z));
    return _mm_sqrt_pd(sq);
}
#endif

#if defined(__x86_64__) || defined(__i386__)
/// ‖(x, y, z)‖ of four vectors, one a lane.
[[gnu::always_inline]] __attribute__((target("avx2"))) inline __m256d norm(__m256d x, __m256d y,
                                                                           __m256d z) {
    __m256d sq = _mm256_mul_pd(x, x);
    sq = _mm256_add_pd(sq, _mm256_mul_pd(y, y));
    sq = _mm256_add_pd(sq, _mm256_mul_pd(z, z));
    return _mm256_sqrt_pd(sq);
}
#endif

}  // namespace subdivkit::core::lanes
