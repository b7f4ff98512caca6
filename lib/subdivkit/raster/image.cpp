// 8-bit images, the framebuffer and PNG input/output through stb (Debian's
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
                                       " with ", image.rgb.size(),
                                       " bytes is empty or inconsistent");
    std::string bytes;
    if (!stbi_write_png_to_func(append_bytes, &bytes, image.width, image.height, 3,
                                image.rgb.data(), 3 * image.width))
        core::fail<core::IOError>(path.string(), ": PNG encoding failed");
    core::write_file_atomically(path, bytes);
}

Image read_png(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) core::fail<core::IOError>(path.string(), ": cannot open the image");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    int w = 0, h = 0, channels = 0;
    unsigned char* data =
        stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                              static_cast<int>(bytes.size()), &w, &h, &channels, 3);
    if (!data)
        core::fail<core::IOError>(path.string(), ": not a readable image: ", stbi_failure_reason());
    Image out(w, h);
    std::copy(data, data + out.rgb.size(), out.rgb.begin());
    stbi_image_free(data);
    return out;
}

}  // namespace subdivkit::raster
