#include "gl_reference/image_compare.h"

#include "subdivkit/core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

using namespace subdivkit;
using gl_reference::RenderedImage;

namespace {

RenderedImage flat_image(int w, int h, std::uint8_t value) {
    RenderedImage im;
    im.width = w;
    im.height = h;
    im.rgb.assign(3 * static_cast<std::size_t>(w) * h, value);
    im.covered.assign(static_cast<std::size_t>(w) * h, 1);
    return im;
}

}  // namespace

TEST(CompareImages, EqualImagesHaveInfinitePsnr) {
    const auto a = flat_image(4, 3, 10);
    const auto c = gl_reference::compare_images(a, a, {});
    EXPECT_EQ(c.psnr_db, std::numeric_limits<double>::infinity());
    EXPECT_EQ(c.compared_pixels, 12u);
    EXPECT_EQ(c.differing_pixels, 0u);
}

// Every channel off by one: MSE = 1, PSNR = 10·log10(255²) = 48.13 dB, nothing over 2/255.
// Off by three in one channel of one pixel in four: MSE = 9/12, and a quarter of pixels differ.
TEST(CompareImages, PsnrAndDifferingShareMatchHandValues) {
    const auto a = flat_image(2, 2, 100);
    const auto b = flat_image(2, 2, 101);
    const auto c = gl_reference::compare_images(a, b, {});
    EXPECT_NEAR(c.psnr_db, 20.0 * std::log10(255.0), 1e-12);
    EXPECT_EQ(c.differing_pixels, 0u);
    EXPECT_EQ(c.max_difference, 1);

    auto d = a;
    d.rgb[4] = 97;  // pixel 1, green
    const auto e = gl_reference::compare_images(a, d, {});
    EXPECT_NEAR(e.psnr_db, 10.0 * std::log10(255.0 * 255.0 / (9.0 / 12.0)), 1e-12);
    EXPECT_EQ(e.differing_pixels, 1u);
    EXPECT_DOUBLE_EQ(e.differing_fraction(), 0.25);
    EXPECT_EQ(e.max_difference, 3);
}

// One covered pixel of four off by 2 in one channel: over the whole image MSE = 4/12, over the
// covered pixels (covered in either image: pixel 0 in a, pixel 1 in b) MSE = 4/6. Background
// pixels that agree no longer dilute the error. A pixel off by more than the tolerance leaves
// the covered PSNR and is counted instead.
TEST(CompareImages, CoveredPsnrCountsOnlyPixelsCoveredInEitherImage) {
    auto a = flat_image(2, 2, 50);
    auto b = a;
    a.covered = {1, 0, 0, 0};
    b.covered = {0, 1, 0, 0};
    b.rgb[3] = 52;  // pixel 1, red
    const auto c = gl_reference::compare_images(a, b, {});
    EXPECT_EQ(c.covered_pixels, 2u);
    EXPECT_NEAR(c.psnr_db, 10.0 * std::log10(255.0 * 255.0 / (4.0 / 12.0)), 1e-12);
    EXPECT_NEAR(c.covered_psnr_db, 10.0 * std::log10(255.0 * 255.0 / (4.0 / 6.0)), 1e-12);

    const auto masked = gl_reference::compare_images(a, b, {0, 1, 0, 0});
    EXPECT_EQ(masked.covered_pixels, 1u);
    EXPECT_EQ(masked.covered_psnr_db, std::numeric_limits<double>::infinity());

    b.rgb[3] = 53;  // now over the tolerance: counted, and out of the covered PSNR
    const auto d = gl_reference::compare_images(a, b, {}, 2);
    EXPECT_EQ(d.differing_pixels, 1u);
    EXPECT_EQ(d.covered_pixels, 1u);
    EXPECT_EQ(d.covered_psnr_db, std::numeric_limits<double>::infinity());
}

TEST(CompareImages, IgnoredPixelsCountForNothing) {
    const auto a = flat_image(2, 2, 0);
    auto b = a;
    b.rgb[0] = 255;
    const auto c = gl_reference::compare_images(a, b, {1, 0, 0, 0});
    EXPECT_EQ(c.compared_pixels, 3u);
    EXPECT_EQ(c.band_pixels, 1u);
    EXPECT_EQ(c.differing_pixels, 0u);
    EXPECT_EQ(c.psnr_db, std::numeric_limits<double>::infinity());
}

// A covered 4×4 block at (3..6, 3..6) in a 10×10 image: the band is every pixel whose 3×3
// neighbourhood straddles its border, i.e. the 6×6 block (2..7)² minus the inner 2×2 (4..5)²:
// 36 − 4 = 32 pixels.
TEST(SilhouetteBand, IsTheOnePixelRingOnBothSidesOfTheBorder) {
    auto a = flat_image(10, 10, 0);
    a.covered.assign(100, 0);
    for (int y = 3; y <= 6; ++y)
        for (int x = 3; x <= 6; ++x) a.covered[y * 10 + x] = 1;
    const auto band = gl_reference::silhouette_band(a, a);
    int count = 0;
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) {
            const bool in_ring = x >= 2 && x <= 7 && y >= 2 && y <= 7 &&
                                 !(x >= 4 && x <= 5 && y >= 4 && y <= 5);
            EXPECT_EQ(band[y * 10 + x] != 0, in_ring) << x << "," << y;
            count += band[y * 10 + x];
        }
    EXPECT_EQ(count, 32);

    auto b = a;  // the second image's coverage adds its own edges
    b.covered.assign(100, 0);
    const auto union_band = gl_reference::silhouette_band(a, b);
    EXPECT_EQ(union_band[0], 0);
    EXPECT_EQ(union_band[3 * 10 + 3], 1);
}

TEST(CompareImages, DifferentSizesAreAnError) {
    EXPECT_THROW(gl_reference::compare_images(flat_image(2, 2, 0), flat_image(2, 3, 0), {}),
                 core::InvalidInput);
}

TEST(ComparisonPng, WritesAFileAndLeavesNoTemporary) {
    const auto dir = std::filesystem::temp_directory_path() / "subdivkit_write_png_test";
    std::filesystem::create_directories(dir);
    const auto path = dir / "img.png";
    gl_reference::write_png(path, flat_image(3, 2, 77));
    EXPECT_TRUE(std::filesystem::exists(path));
    EXPECT_GT(std::filesystem::file_size(path), 8u);
    EXPECT_FALSE(std::filesystem::exists(dir / "img.png.tmp"));
    std::filesystem::remove_all(dir);
}
