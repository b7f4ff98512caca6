#pragma once
// Comparing two renders of one scene: PSNR over the pixels the mesh covers and the count of
// pixels that differ by more than a tolerance, both outside a one-pixel band along the
// silhouettes, plus the images a failing comparison leaves behind for a person to look at.

#include "gl_reference/reference_renderer.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace subdivkit::gl_reference {

/// 1 for every pixel whose 3×3 neighbourhood (clipped at the image border) holds both covered
/// and background pixels in `a` or in `b`. Row-major, one byte per pixel.
/// \throw core::InvalidInput when the two images differ in size.
std::vector<std::uint8_t> silhouette_band(const RenderedImage& a, const RenderedImage& b);

struct Comparison {
    double psnr_db = 0.0;  // 10·log10(255² / MSE) over every channel compared; +inf if equal
    std::size_t compared_pixels = 0;   // pixels outside the silhouette band
    std::size_t band_pixels = 0;       // pixels ignored
    std::size_t differing_pixels = 0;  // compared pixels with some channel off by > tolerance
    int max_difference = 0;            // largest channel difference among compared pixels, 0…255
    /// The same PSNR over the compared pixels that `a` or `b` marks as covered and that agree
    /// within `tolerance` (those that do not are `differing_pixels`, judged by their count):
    /// the background, equal in both by construction, does not dilute the error, and one
    /// pixel off by 80 does not hide (or stand for) the agreement of the other 20 000;
    /// +inf if equal or if no such pixel.
    double covered_psnr_db = 0.0;
    std::size_t covered_pixels = 0;  // compared pixels covered in a or in b and within tolerance
    double differing_fraction() const {
        return compared_pixels == 0
                   ? 0.0
                   : static_cast<double>(differing_pixels) / static_cast<double>(compared_pixels);
    }
};

/// Compares the RGB of `a` and `b` at the pixels where `ignore` is 0 (`ignore` empty: all).
/// A pixel differs when any channel differs by more than `tolerance` (in 1/255 steps).
/// \throw core::InvalidInput when sizes differ (of the images or of their coverage).
Comparison compare_images(const RenderedImage& a, const RenderedImage& b,
                          const std::vector<std::uint8_t>& ignore, int tolerance = 2);

/// |a − b| per channel, scaled by `gain` and capped at 255; ignored pixels are drawn dark blue
/// so the band is visible.
RenderedImage difference_image(const RenderedImage& a, const RenderedImage& b,
                               const std::vector<std::uint8_t>& ignore, int gain = 16);

/// Writes an 8-bit RGB PNG (row 0 = top) to a temporary file beside `path`, then renames it
/// into place. \throw core::IOError naming the path.
void write_png(const std::filesystem::path& path, const RenderedImage& image);

}  // namespace subdivkit::gl_reference
