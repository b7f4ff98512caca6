// The last stage: samples to an 8-bit image, box-filtering SSAA blocks; render() runs it tile by
// tile inside the fill (resolve_block), resolve() over a whole framebuffer.

#include "subdivkit/raster/image.h"

#include "subdivkit/core/error.h"
#include "subdivkit/raster/pipeline.h"

#include <cstdint>

#include <glm/glm.hpp>

namespace subdivkit::raster {

namespace detail {

void resolve_block(const glm::vec3* color, std::size_t stride, int factor, int width, int height,
                   std::uint8_t* rgb, std::size_t rgb_stride) {
    if (factor == 1) {
        for (int y = 0; y < height; ++y) {
            const glm::vec3* src = color + static_cast<std::size_t>(y) * stride;
            std::uint8_t* dst = rgb + static_cast<std::size_t>(y) * rgb_stride;
            for (int x = 0; x < width; ++x, dst += 3) {
                dst[0] = to_8bit(src[x].r);
                dst[1] = to_8bit(src[x].g);
                dst[2] = to_8bit(src[x].b);
            }
        }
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
