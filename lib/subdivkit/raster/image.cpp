// 8-bit images, the framebuffer, SSAA resolve and PNG input/output through stb (Debian's
// libstb: stb_image_write for output, stb_image for reading golden images back).

#include "subdivkit/raster/image.h"

#include "subdivkit/core/atomic_file.h"
#include "subdivkit/core/error.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <system_error>

#include <stb_image.h>
#include <stb_image_write.h>

namespace subdivkit::raster {

Image::Image(int w, int h, glm::u8vec3 fill) : width(w), height(h) {
    if (w < 0 || h < 0) core::fail<core::InvalidInput>("Image: negative size ", w, "x", h);
    rgb.resize(3 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    for (std::size_t i = 0; i < rgb.size(); i += 3) {
        rgb[i] = fill.r;
        rgb[i + 1] = fill.g;
        rgb[i + 2] = fill.b;
    }
}

std::uint8_t to_8bit(double c) {
    if (!(c > 0.0)) return 0;  // also NaN
    if (c >= 1.0) return 255;
    // round half away from zero, as std::lround, without the library call: 255·c + 0.5 is
    // exact here except within one ulp of a half, where either neighbour is a correct rounding
    // of the value c approximates.
    return static_cast<std::uint8_t>(255.0 * c + 0.5);
}

Framebuffer::Framebuffer(int width, int height) : width_(width), height_(height) {
    if (width < 1 || height < 1)
        core::fail<core::InvalidInput>("Framebuffer: size ", width, "x", height, " is empty");
    const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    color_.resize(n);
    depth_.resize(n);
    clear({0.0, 0.0, 0.0});
}

void Framebuffer::clear(const glm::dvec3& background) {
    std::fill(color_.begin(), color_.end(), glm::vec3(background));
    std::fill(depth_.begin(), depth_.end(), 1.0f);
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

namespace {

void append_bytes(void* context, void* data, int size) {
    auto* out = static_cast<std::string*>(context);
    out->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}

}  // namespace

void write_png(const std::filesystem::path& path, const Image& image) {
    if (image.width < 1 || image.height < 1 ||
        image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * image.height)
        core::fail<core::InvalidInput>("write_png: image ", image.width, "x", image.height,
                                       " with ", image.rgb.size(), " bytes is empty or inconsistent");
    std::string bytes;
    if (!stbi_write_png_to_func(append_bytes, &bytes, image.width, image.height, 3, image.rgb.data(),
                                3 * image.width))
        core::fail<core::IOError>(path.string(), ": PNG encoding failed");
    core::write_file_atomically(path, bytes);
}

Image read_png(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) core::fail<core::IOError>(path.string(), ": cannot open the image");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    int w = 0, h = 0, channels = 0;
    unsigned char* data = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                                                static_cast<int>(bytes.size()), &w, &h, &channels, 3);
    if (!data) core::fail<core::IOError>(path.string(), ": not a readable image: ", stbi_failure_reason());
    Image out(w, h);
    std::copy(data, data + out.rgb.size(), out.rgb.begin());
    stbi_image_free(data);
    return out;
}

}  // namespace subdivkit::raster
