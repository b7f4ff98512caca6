#include "gl_reference/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <system_error>

#include <stb_image_write.h>

#include "subdivkit/core/error.h"

namespace subdivkit::gl_reference {

namespace {

void require_same_size(const RenderedImage& a, const RenderedImage& b, const char* who) {
    if (a.width != b.width || a.height != b.height)
        core::fail<core::InvalidInput>(who, ": images are ", a.width, "x", a.height, " and ",
                                       b.width, "x", b.height);
    const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
    if (a.rgb.size() != 3 * n || b.rgb.size() != 3 * n)
        core::fail<core::InvalidInput>(who, ": an RGB buffer does not match its size");
}

void mark_edges(const RenderedImage& image, std::vector<std::uint8_t>& band) {
    if (image.covered.size() != static_cast<std::size_t>(image.width) * image.height)
        core::fail<core::InvalidInput>("silhouette_band: coverage does not match the image size");
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            bool any_covered = false, any_background = false;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    if (nx < 0 || ny < 0 || nx >= image.width || ny >= image.height) continue;
                    (image.is_covered(nx, ny) ? any_covered : any_background) = true;
                }
            if (any_covered && any_background)
                band[static_cast<std::size_t>(y) * image.width + x] = 1;
        }
}

}  // namespace

std::vector<std::uint8_t> silhouette_band(const RenderedImage& a, const RenderedImage& b) {
    require_same_size(a, b, "silhouette_band");
    std::vector<std::uint8_t> band(static_cast<std::size_t>(a.width) * a.height, 0);
    mark_edges(a, band);
    mark_edges(b, band);
    return band;
}

Comparison compare_images(const RenderedImage& a, const RenderedImage& b,
                          const std::vector<std::uint8_t>& ignore, int tolerance) {
    require_same_size(a, b, "compare_images");
    const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
    if (!ignore.empty() && ignore.size() != n)
        core::fail<core::InvalidInput>("compare_images: mask of ", ignore.size(), " for ", n,
                                       " pixels");
    if (a.covered.size() != n || b.covered.size() != n)
        core::fail<core::InvalidInput>("compare_images: coverage does not match the image size");
    Comparison out;
    double squared_sum = 0.0, covered_squared_sum = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
        if (!ignore.empty() && ignore[p] != 0) {
            ++out.band_pixels;
            continue;
        }
        ++out.compared_pixels;
        int worst = 0;
        double squared = 0.0;
        for (int c = 0; c < 3; ++c) {
            const int d = std::abs(int{a.rgb[3 * p + c]} - int{b.rgb[3 * p + c]});
            squared += static_cast<double>(d) * d;
            worst = std::max(worst, d);
        }
        squared_sum += squared;
        if ((a.covered[p] != 0 || b.covered[p] != 0) && worst <= tolerance) {
            ++out.covered_pixels;
            covered_squared_sum += squared;
        }
        if (worst > tolerance) ++out.differing_pixels;
        out.max_difference = std::max(out.max_difference, worst);
    }
    const auto psnr = [](double sum, std::size_t pixels) {
        const double mse = pixels == 0 ? 0.0 : sum / (3.0 * static_cast<double>(pixels));
        return mse == 0.0 ? std::numeric_limits<double>::infinity()
                          : 10.0 * std::log10(255.0 * 255.0 / mse);
    };
    out.psnr_db = psnr(squared_sum, out.compared_pixels);
    out.covered_psnr_db = psnr(covered_squared_sum, out.covered_pixels);
    return out;
}

RenderedImage difference_image(const RenderedImage& a, const RenderedImage& b,
                               const std::vector<std::uint8_t>& ignore, int gain) {
    require_same_size(a, b, "difference_image");
    RenderedImage out;
    out.width = a.width;
    out.height = a.height;
    const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
    out.rgb.resize(3 * n);
    out.covered.assign(n, 1);
    for (std::size_t p = 0; p < n; ++p) {
        const bool ignored = !ignore.empty() && ignore[p] != 0;
        for (int c = 0; c < 3; ++c) {
            const int d = std::abs(int{a.rgb[3 * p + c]} - int{b.rgb[3 * p + c]});
            out.rgb[3 * p + c] = ignored ? static_cast<std::uint8_t>(c == 2 ? 64 : 0)
                                         : static_cast<std::uint8_t>(std::min(255, d * gain));
        }
    }
    return out;
}

void write_png(const std::filesystem::path& path, const RenderedImage& image) {
    if (image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * image.height ||
        image.width < 1 || image.height < 1)
        core::fail<core::InvalidInput>("write_png: ", path.string(), ": bad image size ",
                                       image.width, "x", image.height);
    std::filesystem::path tmp = path;
    tmp += ".tmp";
    if (!stbi_write_png(tmp.c_str(), image.width, image.height, 3, image.rgb.data(),
                        3 * image.width))
        core::fail<core::IOError>(tmp.string(), ": cannot write the PNG");
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        const std::string reason = ec.message();
        std::filesystem::remove(tmp, ec);
        core::fail<core::IOError>(path.string(), ": cannot rename the PNG into place: ", reason);
    }
}

}  // namespace subdivkit::gl_reference
