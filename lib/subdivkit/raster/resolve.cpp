// The last stage: samples to an 8-bit image, box-filtering SSAA blocks; render() runs it tile by
// tile inside the fill (resolve_block), resolve() over a whole framebuffer.

#include "subdivkit/raster/image.h"

#include "subdivkit/core/error.h"
#include "subdivkit/raster/pipeline.h"

#include <cstdint>
#include <cstring>

#include <immintrin.h>

#include <glm/glm.hpp>

namespace subdivkit::raster {

namespace detail {

namespace {

/// to_8bit of `n` channels, four at a time in SSE2 with to_8bit's very operations: the float
/// widened to double, max(c, 0) (NaN → 0) and min(c, 1), 255·c + 0.5 truncated.
void channels_to_8bit_sse2(const float* src, std::size_t n, std::uint8_t* dst) {
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
    const __m128d scale = _mm_set1_pd(255.0), half = _mm_set1_pd(0.5);
    auto convert = [&](__m128d c) {
        c = _mm_min_pd(_mm_max_pd(c, zero), one);  // max: the second operand where c is NaN
        return _mm_cvttpd_epi32(_mm_add_pd(_mm_mul_pd(scale, c), half));
    };
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        const __m128 c = _mm_loadu_ps(src + i);
        const __m128i lo = convert(_mm_cvtps_pd(c));
        const __m128i hi = convert(_mm_cvtps_pd(_mm_movehl_ps(c, c)));
        const __m128i words = _mm_packs_epi32(_mm_unpacklo_epi64(lo, hi), _mm_setzero_si128());
        const int bytes = _mm_cvtsi128_si32(_mm_packus_epi16(words, words));
        std::memcpy(dst + i, &bytes, 4);
    }
    for (; i < n; ++i) dst[i] = to_8bit(src[i]);
}

// The AVX2 conversion, called only where the CPU has it.
SUBDIVKIT_TARGET_AVX2_BEGIN

/// channels_to_8bit_sse2, eight channels at a time (the same operations, the same bytes).
void channels_to_8bit_avx2(const float* src, std::size_t n, std::uint8_t* dst) {
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
    const __m256d scale = _mm256_set1_pd(255.0), half = _mm256_set1_pd(0.5);
    auto convert = [&](__m128 c) {
        const __m256d d = _mm256_min_pd(_mm256_max_pd(_mm256_cvtps_pd(c), zero), one);
        return _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(scale, d), half));
    };
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        const __m128i lo = convert(_mm_loadu_ps(src + i));
        const __m128i hi = convert(_mm_loadu_ps(src + i + 4));
        const __m128i words = _mm_packs_epi32(lo, hi);
        _mm_storel_epi64(reinterpret_cast<__m128i*>(dst + i), _mm_packus_epi16(words, words));
    }
    // The upper halves cleared before the SSE2 tail: GCC 12 left them dirty on this tail call,
    // and the SSE code after it (the next frame's vertex stage among it) ran up to 3× slower.
    _mm256_zeroupper();
    channels_to_8bit_sse2(src + i, n - i, dst + i);
}

SUBDIVKIT_TARGET_AVX2_END

void channels_to_8bit(const float* src, std::size_t n, std::uint8_t* dst) {
    if (simd_level() == Simd::avx2) channels_to_8bit_avx2(src, n, dst);
    else channels_to_8bit_sse2(src, n, dst);
}

}  // namespace

void resolve_block(const glm::vec3* color, std::size_t stride, int factor, int width, int height,
                   std::uint8_t* rgb, std::size_t rgb_stride) {
    if (factor == 1) {  // a row of samples is 3·width floats, a row of pixels 3·width bytes
        static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
        for (int y = 0; y < height; ++y)
            channels_to_8bit(&color[static_cast<std::size_t>(y) * stride].x,
                             3 * static_cast<std::size_t>(width),
                             rgb + static_cast<std::size_t>(y) * rgb_stride);
        return;
    }
    const double inv = 1.0 / (static_cast<double>(factor) * factor);
    for (int y = 0; y < height; ++y) {
        std::uint8_t* dst = rgb + static_cast<std::size_t>(y) * rgb_stride;
        for (int x = 0; x < width; ++x, dst += 3) {
            glm::dvec3 sum(0.0);
            for (int j = 0; j < factor; ++j) {
                const glm::vec3* src = color + static_cast<std::size_t>(factor * y + j) * stride +
                                       static_cast<std::size_t>(factor) * x;
                for (int i = 0; i < factor; ++i) sum += glm::clamp(glm::dvec3(src[i]), 0.0, 1.0);
            }
            const glm::dvec3 c = sum * inv;
            for (int k = 0; k < 3; ++k) dst[k] = to_8bit(c[k]);
        }
    }
}

}  // namespace detail

Image resolve(const Framebuffer& fb, int factor) {
    if (factor < 1 || fb.width() % factor != 0 || fb.height() % factor != 0)
        core::fail<core::InvalidInput>("resolve: framebuffer ", fb.width(), "x", fb.height(),
                                       " is not a multiple of the factor ", factor);
    Image out(fb.width() / factor, fb.height() / factor);
    detail::resolve_block(&fb.color(0, 0), static_cast<std::size_t>(fb.width()), factor, out.width,
                          out.height, out.rgb.data(), 3 * static_cast<std::size_t>(out.width));
    return out;
}

}  // namespace subdivkit::raster
