// The last stage: the framebuffer's samples to an 8-bit image, box-filtering SSAA blocks.

#include "subdivkit/raster/image.h"

#include "subdivkit/core/error.h"

#include <cstdint>

#include <glm/glm.hpp>

namespace subdivkit::raster {

std::uint8_t to_8bit(double c) {
    if (!(c > 0.0)) return 0;  // also NaN
    if (c >= 1.0) return 255;
    // round half away from zero, as std::lround, without the library call: 255·c + 0.5 is
    // exact here except within one ulp of a half, where either neighbour is a correct rounding
    // of the value c approximates.
    return static_cast<std::uint8_t>(255.0 * c + 0.5);
}

Image resolve(const Framebuffer& fb, int factor) {
    if (factor < 1 || fb.width() % factor != 0 || fb.height() % factor != 0)
        core::fail<core::InvalidInput>("resolve: framebuffer ", fb.width(), "x", fb.height(),
                                       " is not a multiple of the factor ", factor);
    Image out(fb.width() / factor, fb.height() / factor);
    if (factor == 1) {
        std::uint8_t* dst = out.rgb.data();
        for (int y = 0; y < fb.height(); ++y)
            for (int x = 0; x < fb.width(); ++x, dst += 3) {
                const glm::vec3& c = fb.color(x, y);
                dst[0] = to_8bit(c.r);
                dst[1] = to_8bit(c.g);
                dst[2] = to_8bit(c.b);
            }
        return out;
    }
    const double inv = 1.0 / (static_cast<double>(factor) * factor);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            glm::dvec3 sum(0.0);
            for (int j = 0; j < factor; ++j)
                for (int i = 0; i < factor; ++i)
                    sum += glm::clamp(glm::dvec3(fb.color(factor * x + i, factor * y + j)), 0.0, 1.0);
            const glm::dvec3 c = sum * inv;
            auto* p = out.at(x, y);
            for (int k = 0; k < 3; ++k) p[k] = to_8bit(c[k]);
        }
    return out;
}

}  // namespace subdivkit::raster
