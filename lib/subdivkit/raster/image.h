#pragma once
// Images in and out of the rasterizer: an 8-bit RGB image (row 0 at the top, as PNG stores
// it) and the Framebuffer a render draws into (linear colour and depth, kept the same size).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

namespace subdivkit::raster {

/// 8-bit RGB, row-major, row 0 the top of the picture; 3 bytes per pixel.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;

    Image() = default;
    Image(int w, int h, glm::u8vec3 fill = {0, 0, 0});
    std::uint8_t* at(int x, int y) {
        return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x);
    }
    const std::uint8_t* at(int x, int y) const {
        return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x);
    }
    bool operator==(const Image&) const = default;
};

/// 8-bit value of a linear colour channel: round(255 · clamp(c, 0, 1)).
inline std::uint8_t to_8bit(double c) {
    if (!(c > 0.0)) return 0;  // also NaN
    if (c >= 1.0) return 255;
    // round half away from zero, as std::lround, without the library call: 255·c + 0.5 is
    // exact here except within one ulp of a half, where either neighbour is a correct rounding
    // of the value c approximates.
    return static_cast<std::uint8_t>(255.0 * c + 0.5);
}

/// Colour (linear RGB, float) and depth (window z in [0, 1], cleared to 1) of every sample.
/// Keeps the invariant that both planes have width × height entries.
class Framebuffer {
public:
    Framebuffer(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }
    /// Sets every colour to `background` and every depth to 1 (the far plane).
    void clear(const glm::dvec3& background);

    glm::vec3& color(int x, int y) { return color_[index(x, y)]; }
    const glm::vec3& color(int x, int y) const { return color_[index(x, y)]; }
    float& depth(int x, int y) { return depth_[index(x, y)]; }
    float depth(int x, int y) const { return depth_[index(x, y)]; }

private:
    std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width_ + x; }
    int width_, height_;
    std::vector<glm::vec3> color_;
    std::vector<float> depth_;
};

/// Box-filters `factor` × `factor` blocks of samples into one pixel (the average of the
/// clamped colours), then converts to 8 bits. factor 1 converts sample by sample.
/// \throw core::InvalidInput when the framebuffer size is not a multiple of `factor`.
Image resolve(const Framebuffer& fb, int factor = 1);

/// Writes `image` as an 8-bit RGB PNG (stb_image_write), via a temporary file renamed into
/// place. \throw core::InvalidInput for an empty image; core::IOError naming the path.
void write_png(const std::filesystem::path& path, const Image& image);

/// Reads a PNG (any channel count, converted to RGB). \throw core::IOError naming the path.
Image read_png(const std::filesystem::path& path);

}  // namespace subdivkit::raster
