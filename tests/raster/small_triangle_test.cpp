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

#include <algorithm>
#include <array>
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

/// Session 6's snap_corners (floor and ceiling by integer division, early returns), the
/// reference the branch-free one must reproduce.
bool reference_snap(const std::array<std::int64_t, 3>& x, const std::array<std::int64_t, 3>& y,
                    bool is_back, const detail::TileGrid& grid, detail::Snapped& t, bool truncate) {
    const auto floor_div = [truncate](std::int64_t a, std::int64_t b) {
        const std::int64_t q = a / b;
        if (truncate) return q;  // the control: division towards zero
        return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
    };
    const auto ceil_div = [&](std::int64_t a, std::int64_t b) { return -floor_div(-a, b); };
    t.x = x;
    t.y = y;
    t.area = detail::snapped_area(t.x, t.y);
    if (t.area == 0 || (t.area < 0) == is_back) return false;
    t.swapped = t.area < 0;
    if (t.swapped) {
        std::swap(t.x[1], t.x[2]);
        std::swap(t.y[1], t.y[2]);
        t.area = -t.area;
    }
    const auto [min_x, max_x] = std::minmax({t.x[0], t.x[1], t.x[2]});
    const auto [min_y, max_y] = std::minmax({t.y[0], t.y[1], t.y[2]});
    constexpr std::int64_t s = detail::subpixel, half = detail::half_subpixel;
    t.x0 = static_cast<int>(std::max<std::int64_t>(ceil_div(min_x - half, s), 0));
    t.x1 = static_cast<int>(std::min<std::int64_t>(floor_div(max_x - half, s), grid.width - 1));
    t.y0 = static_cast<int>(std::max<std::int64_t>(ceil_div(min_y - half, s), 0));
    t.y1 = static_cast<int>(std::min<std::int64_t>(floor_div(max_y - half, s), grid.height - 1));
    if (t.x0 > t.x1 || t.y0 > t.y1) return false;
    if (t.x0 == t.x1 && t.y0 == t.y1)
        for (int k = 0; k < 3; ++k) {
            const detail::EdgeFunction e(t.x, t.y, k, std::int64_t{t.x0} * s + half,
                                         std::int64_t{t.y0} * s + half);
            if (e.value + e.bias < 0) return false;
        }
    return true;
}

TEST(RasterSmallTriangles, BranchFreeSnapIsTheDivisionRule) {
    // Small triangles around the samples of a 40 × 24 grid and across its borders (negative
    // coordinates included), corners on and next to sample centres and on the half-sample
    // lines between them, both facings: the branch-free snap_corners must decide and order
    // exactly as the division rule does.
    const detail::TileGrid grid(40, 24, 16);
    std::mt19937_64 rng(42);
    constexpr std::int64_t s = detail::subpixel;
    std::uniform_int_distribution<std::int64_t> sample_x(-3, 43), sample_y(-3, 27);
    std::uniform_int_distribution<std::int64_t> offset(-2 * s, 2 * s);
    const std::int64_t special[] = {0, 1, -1, s / 2, s / 2 - 1, s / 2 + 1, -s / 2, s - 1};
    std::uniform_int_distribution<int> pick(0, 7), kind(0, 2);
    std::size_t drawn = 0, compared = 0, truncation_differs = 0;
    for (int i = 0; i < 400000; ++i) {
        std::array<std::int64_t, 3> x, y;
        const std::int64_t cx = sample_x(rng) * s, cy = sample_y(rng) * s;
        for (int k = 0; k < 3; ++k) {
            const int how = kind(rng);  // anywhere near, or on a special offset
            x[k] = cx + (how == 0 ? offset(rng) : special[pick(rng)] + (how == 2 ? s : 0));
            y[k] = cy + (how == 0 ? offset(rng) : special[pick(rng)] - (how == 2 ? s : 0));
        }
        for (const bool is_back : {false, true}) {
            detail::Snapped want, got, truncated;
            const bool expected = reference_snap(x, y, is_back, grid, want, false);
            const std::array<std::int32_t, 3> x32{static_cast<std::int32_t>(x[0]),
                                                  static_cast<std::int32_t>(x[1]),
                                                  static_cast<std::int32_t>(x[2])};
            const std::array<std::int32_t, 3> y32{static_cast<std::int32_t>(y[0]),
                                                  static_cast<std::int32_t>(y[1]),
                                                  static_cast<std::int32_t>(y[2])};
            const bool result = detail::snap_corners(x32, y32, is_back, grid, got);
            ++compared;
            ASSERT_EQ(result, expected) << i;
            truncation_differs += reference_snap(x, y, is_back, grid, truncated, true) != expected;
            if (!expected) continue;
            ++drawn;
            ASSERT_EQ(got.x, want.x) << i;
            ASSERT_EQ(got.y, want.y) << i;
            ASSERT_EQ(got.area, want.area) << i;
            ASSERT_EQ(got.swapped, want.swapped) << i;
            ASSERT_EQ((std::array{got.x0, got.x1, got.y0, got.y1}),
                      (std::array{want.x0, want.x1, want.y0, want.y1}))
                << i;
        }
    }
    // Not vacuous: many triangles drawn and many rejected; the control (division towards zero,
    // which differs from floor for the negative coordinates) tells the rules apart.
    EXPECT_GT(drawn, compared / 10);
    EXPECT_LT(drawn, compared / 2);
    EXPECT_GT(truncation_differs, 1000u);
}

TEST(RasterSmallTriangles, AnEarlierRenderLeavesNothingInTheNext) {
    // The vertex stage's arrays are not zeroed (VertexArray) and Gouraud lights only the
    // vertices of the faces set-up draws: what a render leaves in freed memory must not reach
    // the next. B (back faces culled, seen from +z) is rendered first, then after A1 and after
    // A2 (seen from the other side, two-sided, every face drawn, other light colours), on 1
    // and 3 threads: every B must be the first, bit for bit in colour and depth.
    const auto sphere = dense_sphere(6);
    scene::Scene b;
    b.image.width = 120;
    b.image.height = 100;
    b.shading = scene::Shading::gouraud;
    scene::Scene a1 = b;
    a1.camera.eye = {0.4, -0.3, -2.6};
    a1.cull = scene::Cull::none;
    a1.two_sided = true;
    a1.lights.front().diffuse = {0.2, 0.9, 0.1};
    scene::Scene a2 = a1;
    a2.lights.front().diffuse = {0.9, 0.1, 0.6};
    a2.shading = scene::Shading::phong;
    const auto draw = [&](const scene::Scene& s, int threads) {
        raster::Framebuffer fb(s.image.width, s.image.height);
        fb.clear(s.image.background);
        raster::draw(sphere, s, fb, {.threads = threads});
        std::vector<float> out;
        for (int y = 0; y < fb.height(); ++y)
            for (int x = 0; x < fb.width(); ++x) {
                const glm::vec3 c = fb.color(x, y);
                out.insert(out.end(), {c.x, c.y, c.z, fb.depth(x, y)});
            }
        return out;
    };
    for (const int threads : {1, 3}) {
        const auto first = draw(b, threads);
        const auto image_a1 = draw(a1, threads);
        const auto after_a1 = draw(b, threads);
        const auto image_a2 = draw(a2, threads);
        const auto after_a2 = draw(b, threads);
        EXPECT_EQ(after_a1, first) << threads;
        EXPECT_EQ(after_a2, first) << threads;
        // The controls: the renders in between drew other values (other colours, other
        // vertices lit), so what they left behind would show.
        EXPECT_NE(image_a1, first);
        EXPECT_NE(image_a2, image_a1);
        // The same through render() (no framebuffer, the tiles resolved in place).
        const auto fresh = raster::render(sphere, b, {.threads = threads});
        raster::render(sphere, a1, {.threads = threads});
        EXPECT_EQ(raster::render(sphere, b, {.threads = threads}).rgb, fresh.rgb) << threads;
    }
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
