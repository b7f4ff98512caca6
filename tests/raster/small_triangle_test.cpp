// The set-up's small-triangle path (pipeline.h, SamplePoint): triangles whose box holds at most
// a few samples are interpolated in set-up and handed to the tiles as the samples they cover.
// The image must be the one of the full set-up and fill, bit for bit, in every mode, with and
// without SSAA, on any thread count, with the points and the screen triangles of one tile in
// mesh order; and the corner snapping's inline rounding must be std::llround's.

#include "subdivkit/core/buffers.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/raster/pipeline.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/scene/scene.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace subdivkit {
namespace {

namespace detail = raster::detail;

/// Restores the default small-triangle box when a test ends.
struct PointBox {
    explicit PointBox(int samples) { detail::force_point_box(samples); }
    ~PointBox() { detail::force_point_box(std::nullopt); }
};

core::MeshBuffers dense_sphere(int level) {
    auto mesh = shapes::make_solid(shapes::Base::tetrahedron);
    const subdiv::SphereProjection sphere(core::Sphere{{0, 0, 0}, 1.0});
    subdiv::subdivide(mesh, subdiv::Scheme::midpoint, level, sphere);
    return core::to_indexed_buffers(mesh, normals::analytic_normals(mesh, sphere));
}

raster::Image render_with_box(int box, const core::MeshBuffers& mesh, const scene::Scene& s,
                              const raster::RenderOptions& opts) {
    const PointBox choice(box);
    return raster::render(mesh, s, opts);
}

TEST(RasterSmallTriangles, PointsGiveTheImageOfTheFullFill) {
    // A level-7 sphere (65 536 triangles) at 96 × 80: most triangles cover one sample or none,
    // some (near the limb, and at SSAA 3) are larger; the points must not change a bit.
    const auto sphere = dense_sphere(7);
    scene::Scene s;
    s.image.width = 96;
    s.image.height = 80;
    s.image.background = {0.2, 0.3, 0.4};
    for (const auto shading : {scene::Shading::flat, scene::Shading::gouraud, scene::Shading::phong,
                               scene::Shading::blinn_phong})
        for (const bool perspective : {true, false})
            for (const int ssaa : {1, 3}) {
                s.shading = shading;
                s.ssaa = ssaa;
                s.interpolation = perspective ? scene::Interpolation::perspective
                                              : scene::Interpolation::linear;
                SCOPED_TRACE(testing::Message() << scene::to_string(shading) << ", ssaa " << ssaa
                                                << (perspective ? "" : ", linear"));
                raster::RenderStats none, some;
                const auto reference = render_with_box(0, sphere, s,
                                                       {.threads = 1, .stats = &none});
                EXPECT_EQ(none.points, 0u);
                for (const int threads : {1, 3}) {
                    EXPECT_EQ(render_with_box(detail::max_point_box, sphere, s,
                                              {.threads = threads, .stats = &some}),
                              reference)
                        << threads << " threads";
                    // Not vacuous: fragments from points (without SSAA all of them here), at
                    // SSAA 3 from triangles too (no sample of the convex sphere is covered
                    // twice, so every point is a fragment).
                    EXPECT_GT(some.points, some.fragments / (ssaa == 1 ? 2 : 8));
                    if (ssaa == 1) EXPECT_LE(some.points, some.fragments);
                    else EXPECT_LT(some.points, some.fragments);
                    EXPECT_EQ(some.fragments, none.fragments);
                }
                // Immediate Phong (every term evaluated) shades in the fill: no points.
                if (shading == scene::Shading::phong) {
                    raster::RenderStats all_terms;
                    EXPECT_EQ(render_with_box(detail::max_point_box, sphere, s,
                                              {.skip_inactive_terms = false, .stats = &all_terms}),
                              render_with_box(0, sphere, s, {.skip_inactive_terms = false}));
                    EXPECT_EQ(all_terms.points, 0u);
                }
            }
}

TEST(RasterSmallTriangles, PointsAndTrianglesKeepMeshOrderAtEqualDepth) {
    // The sphere twice, the second copy's vertices duplicated and coloured differently: at each
    // sample both copies have the same depth and the first drawn wins (depth test LESS), so the
    // image must show the first copy alone, whether a tile's entries are points, triangles or
    // both. The control: with the copies in the other order the image is the other colour.
    const auto one = dense_sphere(6);
    core::MeshBuffers twice = one;
    const auto nv = static_cast<std::uint32_t>(one.vertex_count());
    twice.positions.insert(twice.positions.end(), one.positions.begin(), one.positions.end());
    twice.normals.insert(twice.normals.end(), one.normals.begin(), one.normals.end());
    for (const auto i : one.indices) twice.indices.push_back(i + nv);
    core::MeshBuffers swapped = twice;
    for (auto& i : swapped.indices) i = i < nv ? i + nv : i - nv;
    std::vector<float> colors;
    for (std::uint32_t v = 0; v < 2 * nv; ++v) {
        const float a = v < nv ? 1.0f : 0.0f;
        colors.insert(colors.end(), {a, 0.25f + 0.5f * static_cast<float>(v % 2), 1.0f - a});
    }
    scene::Scene s;
    s.image.width = 160;  // level 6 at 160²: boxes of 1 to about 12 samples, both paths
    s.image.height = 120;
    raster::RenderStats stats;
    const raster::RenderOptions opts{.threads = 2, .vertex_colors = colors};
    const auto first = render_with_box(detail::max_point_box, twice, s, opts);
    EXPECT_EQ(first, render_with_box(0, twice, s, opts));
    const auto only = render_with_box(
        detail::max_point_box, one, s,
        {.stats = &stats, .vertex_colors = std::span(colors).first(3 * std::size_t{nv})});
    EXPECT_EQ(first, only);
    EXPECT_GT(stats.points, 0u);               // points
    EXPECT_LT(stats.points, stats.fragments);  // and triangles
    EXPECT_NE(render_with_box(detail::max_point_box, swapped, s, opts), first) << "the control";
}

TEST(RasterSmallTriangles, InlineRoundingIsLlround) {
    // Around every half-integer the inline rounding must give std::llround's integer (half away
    // from zero), at ±2^52 and beyond it too (where it defers to std::llround).
    std::vector<double> values{0.0, -0.0, 0x1p52, -0x1p52, 0x1p53 + 2, -0x1p60, 0x1p-1074};
    for (double h = -4096.5; h <= 4096.5; h += 1.0)
        for (const double v : {h, std::nextafter(h, 0.0), std::nextafter(h, 1e9 * h)})
            values.push_back(v);
    for (const double big : {0x1p52, 0x1p51 + 0.5, 0x1p40 + 0.5})
        for (const double v : {big, std::nextafter(big, 0.0), -big, std::nextafter(-big, 0.0)})
            values.push_back(v);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> coordinate(-(1 << 28), 1 << 28);
    for (int i = 0; i < 100000; ++i) values.push_back(coordinate(rng));
    std::size_t wrong = 0, half_even_differs = 0, truncation_differs = 0;
    for (const double v : values) {
        wrong += detail::round_to_integer(v) != std::llround(v);
        half_even_differs += static_cast<long long>(std::nearbyint(v)) != std::llround(v);
        truncation_differs += static_cast<long long>(v) != std::llround(v);
    }
    EXPECT_EQ(wrong, 0u);
    // The controls: the values tell roundings apart.
    EXPECT_GT(half_even_differs, 1000u);
    EXPECT_GT(truncation_differs, 10000u);
}

}  // namespace
}  // namespace subdivkit
