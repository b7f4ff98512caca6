// The rasterizer's SIMD kernels against their scalar references: the power of the Phong kernels
// (vector_pow) against std::pow, the AVX2 kernel against the SSE2 one (bit for bit), and the
// 8-bit conversion of the resolve against to_8bit.

#include "subdivkit/core/buffers.h"
#include "subdivkit/lighting/lighting.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/raster/pipeline.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/scene/scene.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

namespace subdivkit {
namespace {

using glm::dvec3;
namespace detail = raster::detail;

/// Restores the CPU's own choice of kernel when a test ends.
struct SimdChoice {
    explicit SimdChoice(detail::Simd level) { detail::force_simd(level); }
    ~SimdChoice() { detail::force_simd(std::nullopt); }
};

std::vector<detail::Simd> levels() {
    std::vector<detail::Simd> out{detail::Simd::sse2};
    if (detail::cpu_has_avx2()) out.push_back(detail::Simd::avx2);
    return out;
}

/// The worst error of simd_pow against std::pow over `x`, in units of the bound
/// (4 + |y · ln x|) · 2^−52 relative (results below DBL_MIN: absolute, against DBL_MIN).
double worst_pow_error(const std::vector<double>& x, double y, double y_reference) {
    std::vector<double> got(x.size());
    detail::simd_pow(x.data(), y, x.size(), got.data());
    double worst = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double want = std::pow(x[i], y_reference);
        const double bound = (4.0 + std::fabs(y * std::log(x[i]))) * DBL_EPSILON *
                             std::max(want, DBL_MIN);
        worst = std::max(worst, std::fabs(got[i] - want) / bound);
    }
    return worst;
}

TEST(RasterSimd, VectorPowIsWithinItsBoundOfStdPow) {
    // Bases over the range the kernels see (specular and spot bases in (0, 1], a rounding
    // above 1), spread in log scale, with subnormals; the exponents of materials and spots.
    std::vector<double> x;
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < 4000; ++i) x.push_back(std::exp2(-40.0 * unit(rng)));
    for (int i = 0; i < 2000; ++i) x.push_back(1.0 - 1e-3 * unit(rng));
    for (const double v : {1.0, 1.0 + DBL_EPSILON, 0.5, 0x1p-1030, 4.9e-324, 1e-300, 0.999999999})
        x.push_back(v);
    for (const detail::Simd level : levels()) {
        const SimdChoice choice(level);
        for (const double y : {0.0, 0.5, 1.0, 2.5, 4.0, 32.0, 100.0, 1000.0}) {
            const double worst = worst_pow_error(x, y, y);
            EXPECT_LE(worst, 1.0) << "y " << y << ", level " << static_cast<int>(level);
            // The control: an exponent off by one part in 10^9 is outside the bound.
            if (y >= 1.0) {
                EXPECT_GT(worst_pow_error(x, y, y * (1.0 + 1e-9)), 1.0) << "the control, y " << y;
            }
        }
    }
}

core::MeshBuffers simd_sphere(int level) {
    auto mesh = shapes::make_solid(shapes::Base::tetrahedron);
    const subdiv::SphereProjection projection(core::Sphere{{0, 0, 0}, 1.0});
    subdiv::subdivide(mesh, subdiv::Scheme::midpoint, level, projection);
    return core::to_indexed_buffers(mesh, normals::analytic_normals(mesh, projection));
}

/// A scene exercising every term: two-sided, a positional and a directional light, an
/// attenuated spotlight with an exponent, a spot without one.
scene::Scene every_term_scene() {
    scene::Scene s;
    s.image.width = 80;
    s.image.height = 64;
    s.cull = scene::Cull::none;
    s.two_sided = true;
    s.global_ambient = {0.05, 0.05, 0.05};
    s.back_material = scene::Material{.kd = {0.2, 0.7, 0.3}};
    s.lights = {scene::Light{.position = {1, 2, 3, 1}, .ambient = dvec3(0.1)},
                scene::Light{.position = {-1, 1, 2, 0}, .diffuse = {0.2, 0.3, 0.9}},
                scene::Light{.position = {0, 2, 2, 1},
                             .attenuation = {0.5, 0.2, 0.1},
                             .spot_direction = {0, -1, -1},
                             .spot_cutoff = 25,
                             .spot_exponent = 4},
                scene::Light{.position = {0.3, -0.2, 2, 1},
                             .ambient = dvec3(0.05),
                             .spot_direction = {0, 0, -1},
                             .spot_cutoff = 30}};
    s.model_matrix = glm::translate(glm::dmat4(1.0), dvec3(0, 0, 1.2));  // the camera sees inside
    return s;
}

std::vector<glm::vec3> framebuffer_colours(const core::MeshBuffers& mesh, const scene::Scene& s,
                                           bool skip_inactive_terms = true) {
    raster::Framebuffer fb(s.image.width, s.image.height);
    fb.clear(s.image.background);
    raster::draw(mesh, s, fb,
                 {.threads = 2, .tile_size = 16, .skip_inactive_terms = skip_inactive_terms});
    std::vector<glm::vec3> out;
    for (int y = 0; y < fb.height(); ++y)
        for (int x = 0; x < fb.width(); ++x) out.push_back(fb.color(x, y));
    return out;
}

/// The largest difference of any channel of two framebuffers' colours.
float max_difference(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    float worst = 0.0f;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(a[i][k] - b[i][k]));
    return worst;
}

TEST(RasterSimd, Avx2KernelEqualsSse2BitForBit) {
    if (!detail::cpu_has_avx2()) GTEST_SKIP() << "no AVX2 on this CPU";
    const auto sphere = simd_sphere(3);
    scene::Scene s = every_term_scene();
    int variants = 0;
    for (const auto shading :
         {scene::Shading::phong, scene::Shading::blinn_phong, scene::Shading::gouraud})
        for (int bits = 0; bits < 8; ++bits) {
            s.shading = shading;
            s.specular_gate = (bits & 1) != 0;
            s.local_viewer = (bits & 2) == 0;
            s.attenuate_ambient = (bits & 4) == 0;
            std::vector<glm::vec3> sse2, avx2;
            {
                const SimdChoice choice(detail::Simd::sse2);
                EXPECT_EQ(detail::simd_level(), detail::Simd::sse2);
                sse2 = framebuffer_colours(sphere, s);
            }
            {
                const SimdChoice choice(detail::Simd::avx2);
                EXPECT_EQ(detail::simd_level(), detail::Simd::avx2);
                avx2 = framebuffer_colours(sphere, s);
            }
            EXPECT_EQ(avx2, sse2) << scene::to_string(shading) << " variant " << bits;
            ++variants;
            if (bits == 0) {  // the control: a shininess 1e-9 larger changes the AVX2 colours
                scene::Scene control = s;
                control.material.shininess *= 1.0 + 1e-9;
                const SimdChoice choice(detail::Simd::avx2);
                EXPECT_NE(framebuffer_colours(sphere, control), sse2) << "the control";
            }
        }
    EXPECT_EQ(variants, 24);
}

TEST(RasterSimd, DeferredPhongIsWithinAFloatUlpOfTheScalarShading) {
    // Phong and Blinn-Phong shade each tile's visible samples in SIMD after the tile's last
    // triangle; with every term evaluated (skip_inactive_terms false) every fragment is shaded
    // by the scalar generic light function as it passes. The two differ only in the powers
    // (vector_pow against std::pow, a few ulp of a double), so the float framebuffers must
    // agree within one float ulp below 1 (2^-24) in every variant of the light model; a
    // shininess 1e-4 larger must not (the control).
    const auto sphere = simd_sphere(3);
    scene::Scene s = every_term_scene();
    s.image.width = s.image.height = 48;
    auto colours = [&](const scene::Scene& scene, bool skip) {
        return framebuffer_colours(sphere, scene, skip);
    };
    int variants = 0;
    for (const auto shading : {scene::Shading::phong, scene::Shading::blinn_phong})
        for (int bits = 0; bits < 16; ++bits) {
            s.shading = shading;
            s.specular_gate = (bits & 1) != 0;
            s.local_viewer = (bits & 2) == 0;
            s.attenuate_ambient = (bits & 4) == 0;
            s.interpolation = (bits & 8) ? scene::Interpolation::linear
                                         : scene::Interpolation::perspective;
            const auto simd = colours(s, true);
            EXPECT_LE(max_difference(simd, colours(s, false)), 0x1p-24)
                << scene::to_string(shading) << " variant " << bits;
            ++variants;
            if (bits == 0) {
                scene::Scene control = s;
                control.material.shininess *= 1.0 + 1e-4;
                EXPECT_GT(max_difference(colours(control, true), simd), 0x1p-24)
                    << "the control: " << scene::to_string(shading);
            }
        }
    EXPECT_EQ(variants, 32);
}

TEST(RasterSimd, GouraudVertexLightingIsWithinAFloatUlpOfTheScalarShading) {
    // Gouraud lights its vertices in SIMD (shade_vertices) with the specialised program; with
    // every term evaluated (skip_inactive_terms false) by the scalar generic light function.
    // The colours differ only in the powers, a few ulp of a double, so the interpolated float
    // framebuffers must agree within one float ulp below 1 (2^-24) in every variant of the light
    // model, front and back sides; a shininess 1e-4 larger must not (the control).
    const auto sphere = simd_sphere(3);
    scene::Scene s = every_term_scene();
    s.image.width = s.image.height = 48;
    s.shading = scene::Shading::gouraud;
    auto colours = [&](const scene::Scene& scene, bool skip) {
        return framebuffer_colours(sphere, scene, skip);
    };
    int variants = 0;
    for (const detail::Simd level : levels()) {
        const SimdChoice choice(level);
        for (int bits = 0; bits < 32; ++bits) {
            s.specular_gate = (bits & 1) != 0;
            s.local_viewer = (bits & 2) == 0;
            s.attenuate_ambient = (bits & 4) == 0;
            s.interpolation = (bits & 8) ? scene::Interpolation::linear
                                         : scene::Interpolation::perspective;
            s.specular = (bits & 16) ? scene::SpecularModel::halfway
                                     : scene::SpecularModel::reflect;
            const auto simd = colours(s, true);
            EXPECT_LE(max_difference(simd, colours(s, false)), 0x1p-24)
                << "variant " << bits << ", level " << static_cast<int>(level);
            ++variants;
            if (bits == 0) {
                scene::Scene control = s;
                control.material.shininess *= 1.0 + 1e-4;
                EXPECT_GT(max_difference(colours(control, true), simd), 0x1p-24) << "the control";
            }
        }
    }
    EXPECT_EQ(variants, 32 * static_cast<int>(levels().size()));
}

TEST(RasterSimd, VertexSnapIsProjectBitForBit) {
    // snap_positions (SSE2, two points at a time) against project()'s x and y: random points
    // inside the guard band of a 4K grid, corners landing exactly on a half sample (the rounding
    // boundary, both signs), odd and even counts. The control: the same points through a
    // rounding half-to-even, which differs at the half samples.
    const int width = 3840, height = 2160;
    const double guard = detail::TileGrid(width, height, 64).guard();
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> ndc(-guard, guard), w_of(0.01, 50.0);
    std::vector<glm::dvec4> points;
    for (int i = 0; i < 4000; ++i) {
        const double w = w_of(rng);
        points.push_back({ndc(rng) * w, ndc(rng) * w, 0.3 * w, w});
    }
    // x_screen·256 = k + ½ exactly: ndc x = ((k + ½) / 256 / width) · 2 − 1 with w = 1, and
    // as far outside the view on both sides.
    for (int k = -3'000'000; k < 3'000'000; k += 7001) {
        const double x = ((k + 0.5) / 256.0 / width) * 2.0 - 1.0;
        const double y = 1.0 - ((k + 0.5) / 256.0 / height) * 2.0;
        points.push_back({x, y, 0.0, 1.0});
    }
    int halves = 0;
    for (const std::size_t count : {points.size(), points.size() - 1}) {
        std::vector<detail::SnappedXY> got(count);
        detail::snap_positions(points.data(), count, width, height, got.data());
        int mismatches = 0, even_mismatches = 0;
        for (std::size_t i = 0; i < count; ++i) {
            const detail::ScreenVertex want = detail::project(points[i], width, height);
            mismatches += got[i].x != want.x || got[i].y != want.y;
            const double sx = (points[i].x / points[i].w * 0.5 + 0.5) * width * 256.0;
            even_mismatches += got[i].x != static_cast<std::int64_t>(std::nearbyint(sx));
            halves += sx == std::floor(sx) + 0.5;
        }
        EXPECT_EQ(mismatches, 0) << count;
        EXPECT_GT(even_mismatches, 100) << "the control, " << count;
    }
    EXPECT_GT(halves, 500) << "not vacuous: the rounding boundary hit";
}

TEST(RasterSimd, KernelShadesOddCountsAndScatteredSamplesAsTheScalarProgram) {
    // shade_phong straight on scattered samples of random points and normals, every count
    // from 1 to 11 (the tails of both widths): within 2^-40 of LightingProgram::shade, and the
    // same bits for both widths.
    const scene::Scene s = every_term_scene();
    const auto program = lighting::prepare_lighting(s, s.material);
    detail::DrawContext ctx;
    ctx.eye = s.camera.eye;
    ctx.local_viewer = true;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> coord(-1.0, 1.0);
    constexpr std::size_t n = 64;
    std::vector<double> plane[6];
    for (auto& p : plane)
        for (std::size_t i = 0; i < n; ++i) p.push_back(coord(rng));
    const detail::PhongInputs in{plane[0].data(), plane[1].data(), plane[2].data(),
                                 plane[3].data(), plane[4].data(), plane[5].data()};
    for (std::size_t count = 1; count <= 11; ++count) {
        std::vector<std::uint32_t> sample;
        for (std::size_t i = 0; i < count; ++i)
            sample.push_back(static_cast<std::uint32_t>((7 * i + 3) % n));
        std::vector<std::vector<glm::vec3>> by_level;
        for (const detail::Simd level : levels()) {
            const SimdChoice choice(level);
            std::vector<glm::vec3> out(count);
            detail::shade_phong(program, ctx, count, sample.data(), in, out.data());
            for (std::size_t i = 0; i < count; ++i) {
                const std::uint32_t j = sample[i];
                const dvec3 p(plane[0][j], plane[1][j], plane[2][j]);
                const dvec3 nn = glm::normalize(dvec3(plane[3][j], plane[4][j], plane[5][j]));
                const glm::vec3 want(program.shade(p, nn, glm::normalize(ctx.eye - p)));
                for (int k = 0; k < 3; ++k)
                    EXPECT_NEAR(out[i][k], want[k], 0x1p-40) << count << " " << i;
            }
            by_level.push_back(out);
        }
        for (std::size_t l = 1; l < by_level.size(); ++l)
            EXPECT_EQ(by_level[l], by_level[0]) << count;
    }
}

TEST(RasterSimd, ResolveConvertsEveryValueAsTo8bit) {
    // Values at and around each level's rounding boundary (k + ½) / 255, the clamps, −0, NaN,
    // infinities: the SSE2 conversion of a row (four channels at a time, then the tail) must
    // give to_8bit's byte for each. A row of 7 pixels: 21 channels, one tail of 1.
    std::vector<float> values{0.0f,
                              -0.0f,
                              -1.0f,
                              1.0f,
                              2.0f,
                              std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity(),
                              1e-30f,
                              0.99999994f};
    for (int k = 0; k < 255; ++k) {
        const float boundary = static_cast<float>((k + 0.5) / 255.0);
        values.push_back(boundary);
        values.push_back(std::nextafter(boundary, 0.0f));
        values.push_back(std::nextafter(boundary, 1.0f));
    }
    while (values.size() % 21 != 0) values.push_back(0.5f);
    const int width = 7, height = static_cast<int>(values.size() / 21);
    raster::Framebuffer fb(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float* v = &values[3 * (static_cast<std::size_t>(y) * width + x)];
            fb.color(x, y) = {v[0], v[1], v[2]};
        }
    const raster::Image image = raster::resolve(fb);
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < values.size(); ++i)
        wrong += image.rgb[i] != raster::to_8bit(values[i]);
    EXPECT_EQ(wrong, 0u);
    // The control: the values tell conversions apart; rounding in float arithmetic instead
    // of double differs from to_8bit at some of them.
    std::size_t float_differs = 0;
    for (const float v : values)
        if (v > 0.0f && v < 1.0f)
            float_differs += static_cast<std::uint8_t>(255.0f * v + 0.5f) != raster::to_8bit(v);
    EXPECT_GT(float_differs, 0u);
}

}  // namespace
}  // namespace subdivkit
