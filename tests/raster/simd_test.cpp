// The rasterizer's SIMD kernels against their scalar references: the powers of the Phong kernels
// (vector_pow, whole_pow) against std::pow, the AVX2 kernel against the SSE2 one (bit for bit), the fill's
// lane walk against its scalar walk (bit for bit, the top-left rule included), and the 8-bit
// conversion of the resolve against to_8bit.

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

#include <bit>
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

/// Bases over the range the kernels' powers see (specular and spot bases in (0, 1], a rounding
/// above 1), spread in log scale, with subnormals.
std::vector<double> pow_bases(unsigned seed) {
    std::vector<double> x;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < 4000; ++i) x.push_back(std::exp2(-40.0 * unit(rng)));
    for (int i = 0; i < 2000; ++i) x.push_back(1.0 - 1e-3 * unit(rng));
    for (const double v : {1.0, 1.0 + DBL_EPSILON, 0.5, 0x1p-1030, 4.9e-324, 1e-300, 0.999999999})
        x.push_back(v);
    return x;
}

TEST(RasterSimd, VectorPowIsWithinItsBoundOfStdPow) {
    // pow_bases, and the exponents of materials and spots.
    const std::vector<double> x = pow_bases(17);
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

TEST(RasterSimd, WholePowersAreWithinTheirBoundOfStdPow) {
    // The kernels' power of a whole exponent n in [1, 64] (the lecture's spot exponent 4 and
    // shininess 32 among them) is binary powering: at most n − 1 roundings, so within
    // (n + 1) · 2^−53 relative of std::pow (results below DBL_MIN: absolute, against DBL_MIN),
    // on the bases of the vector_pow test, in both widths, the same bits in both. Other
    // exponents are vector_pow's bits. The control: against pow(x, n · (1 + 10^−9)) the
    // bound fails.
    const std::vector<double> x = pow_bases(19);
    auto worst = [&](const std::vector<double>& got, double n, double reference) {
        double out = 0.0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double want = std::pow(x[i], reference);
            const double bound = (n + 1.0) * 0x1p-53 * std::max(want, DBL_MIN);
            out = std::max(out, std::fabs(got[i] - want) / bound);
        }
        return out;
    };
    std::vector<std::vector<double>> by_level;
    for (const detail::Simd level : levels()) {
        const SimdChoice choice(level);
        std::vector<double> all;
        for (int n = 1; n <= 64; ++n) {
            std::vector<double> got(x.size());
            detail::simd_power(x.data(), n, x.size(), got.data());
            EXPECT_LE(worst(got, n, n), 1.0) << "n " << n << ", level " << static_cast<int>(level);
            if (n == 4 || n == 32) {
                EXPECT_GT(worst(got, n, n * (1.0 + 1e-9)), 1.0) << "the control, n " << n;
            }
            all.insert(all.end(), got.begin(), got.end());
        }
        for (const double y : {0.0, 0.5, 2.5, 65.0, 100.0}) {
            std::vector<double> got(x.size()), vector(x.size());
            detail::simd_power(x.data(), y, x.size(), got.data());
            detail::simd_pow(x.data(), y, x.size(), vector.data());
            EXPECT_EQ(got, vector) << "y " << y;
        }
        by_level.push_back(all);
    }
    for (std::size_t l = 1; l < by_level.size(); ++l) EXPECT_EQ(by_level[l], by_level[0]);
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

/// Restores the fill's default walk (lanes where the mode has them) when a test ends.
struct ScalarFill {
    explicit ScalarFill(bool scalar) { detail::force_scalar_fill(scalar); }
    ~ScalarFill() { detail::force_scalar_fill(false); }
};

/// The bits of every sample's colour and depth after drawing `mesh` as `s` says.
std::vector<std::uint32_t> sample_bits(const core::MeshBuffers& mesh, const scene::Scene& s,
                                       int threads, int tile_size) {
    raster::Framebuffer fb(s.image.width, s.image.height);
    fb.clear(s.image.background);
    raster::draw(mesh, s, fb, {.threads = threads, .tile_size = tile_size});
    std::vector<std::uint32_t> out;
    for (int y = 0; y < fb.height(); ++y)
        for (int x = 0; x < fb.width(); ++x) {
            const glm::vec3 c = fb.color(x, y);
            for (const float v : {c.x, c.y, c.z, fb.depth(x, y)})
                out.push_back(std::bit_cast<std::uint32_t>(v));
        }
    return out;
}

TEST(RasterSimd, LaneFillEqualsTheScalarWalkBitForBit) {
    // The fill's lane walk (4 samples a step, where the CPU has AVX2; without it the scalar
    // walk) against the scalar walk:
    // coverage (the top-left rule), depth and the interpolated attributes must be the same
    // bits, so every sample's colour and depth are. Large triangles (a level-1 and a level-3
    // sphere, the camera inside one side of it: clipped at the near plane), tiles of 16 and
    // 64 samples (boxes cut at tile edges: partial lane groups), 1 and 3 threads, each mode,
    // perspective and linear. The control: the sphere moved by 10^-3 changes the samples.
    scene::Scene s = every_term_scene();
    s.image.width = 203;  // not a multiple of any lane count or tile size
    s.image.height = 150;
    int compared = 0;
    for (const int level : {1, 3}) {
        const auto sphere = simd_sphere(level);
        for (const auto shading : {scene::Shading::flat, scene::Shading::gouraud,
                                   scene::Shading::phong, scene::Shading::blinn_phong})
            for (const bool perspective : {true, false})
                for (const int tile : {16, 64}) {
                    s.shading = shading;
                    s.interpolation = perspective ? scene::Interpolation::perspective
                                                  : scene::Interpolation::linear;
                    SCOPED_TRACE(testing::Message()
                                 << "level " << level << ", " << scene::to_string(shading)
                                 << (perspective ? "" : ", linear") << ", tile " << tile);
                    std::vector<std::uint32_t> scalar;
                    {
                        const ScalarFill walk(true);
                        scalar = sample_bits(sphere, s, 1, tile);
                    }
                    for (const detail::Simd simd : levels())
                        for (const int threads : {1, 3}) {
                            const SimdChoice choice(simd);
                            EXPECT_EQ(sample_bits(sphere, s, threads, tile), scalar)
                                << "level " << static_cast<int>(simd) << ", " << threads
                                << " threads";
                            ++compared;
                        }
                    if (tile == 16 && perspective) {  // the control
                        scene::Scene moved = s;
                        moved.model_matrix = glm::translate(s.model_matrix, dvec3(1e-3, 0.0, 0.0));
                        EXPECT_NE(sample_bits(sphere, moved, 1, tile), scalar) << "the control";
                    }
                }
    }
    EXPECT_EQ(compared, 2 * 4 * 2 * 2 * 2 * static_cast<int>(levels().size()));
    // render(): the tiles resolved straight into the image, with and without SSAA.
    const auto sphere = simd_sphere(2);
    for (const int ssaa : {1, 3}) {
        s.ssaa = ssaa;
        s.shading = scene::Shading::phong;
        raster::Image scalar;
        {
            const ScalarFill walk(true);
            scalar = raster::render(sphere, s, {.threads = 2});
        }
        EXPECT_EQ(raster::render(sphere, s, {.threads = 2}), scalar) << "ssaa " << ssaa;
    }
}

/// Screen triangles straight into the fill (flat colour and Gouraud colours at the same index),
/// each binned to every tile: corners (x, y) in fixed point, depth and 1/w per corner.
struct FillScene {
    detail::SetupResult setup;
    int width, height, tile_size;
    explicit FillScene(int w, int h, int tile) : width(w), height(h), tile_size(tile) {
        setup.chunks.resize(1);
    }
    void add(std::array<std::int32_t, 3> x, std::array<std::int32_t, 3> y, std::array<double, 3> z,
             std::array<double, 3> inv_w, std::mt19937_64& rng) {
        detail::ScreenTriangle t;
        t.area = (std::int64_t{x[1]} - x[0]) * (std::int64_t{y[2]} - y[0]) -
                 (std::int64_t{y[1]} - y[0]) * (std::int64_t{x[2]} - x[0]);
        if (t.area == 0) return;
        if (t.area < 0) {
            std::swap(x[1], x[2]);
            std::swap(y[1], y[2]);
            t.area = -t.area;
        }
        t.x = x;
        t.y = y;
        t.z = z;
        t.inv_w = inv_w;
        // A box of whole samples around the corners, within the grid (the edge functions
        // decide the rest).
        auto lo = [](std::int32_t v, int n) { return std::clamp(v / 256 - 1, 0, n - 1); };
        auto hi = [](std::int32_t v, int n) { return std::clamp(v / 256 + 1, 0, n - 1); };
        t.x0 = lo(std::min({x[0], x[1], x[2]}), width);
        t.x1 = hi(std::max({x[0], x[1], x[2]}), width);
        t.y0 = lo(std::min({y[0], y[1], y[2]}), height);
        t.y1 = hi(std::max({y[0], y[1], y[2]}), height);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        auto& chunk = setup.chunks[0];
        chunk.screen.push_back(t);
        chunk.flat_color.push_back(glm::vec3(unit(rng), unit(rng), unit(rng)));
        chunk.color.push_back({dvec3(unit(rng), unit(rng), unit(rng)),
                               dvec3(unit(rng), unit(rng), unit(rng)),
                               dvec3(unit(rng), unit(rng), unit(rng))});
    }
    /// The bits of every sample's colour and depth after the fill of `mode`.
    std::vector<std::uint32_t> fill(detail::Mode mode, bool perspective) {
        const detail::TileGrid grid(width, height, tile_size);
        auto& chunk = setup.chunks[0];
        chunk.bins.assign(static_cast<std::size_t>(grid.count()), {});
        for (auto& bin : chunk.bins)
            for (std::uint32_t i = 0; i < chunk.screen.size(); ++i) bin.push_back(i);
        detail::DrawContext ctx;
        ctx.mode = mode;
        ctx.perspective = perspective;
        raster::Framebuffer fb(width, height);
        fb.clear(dvec3(0.5));
        const detail::FillPass pass{&setup, &ctx};
        detail::fill_tiles({&pass, 1}, grid, 2, {.fb = &fb});
        std::vector<std::uint32_t> out;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const glm::vec3 c = fb.color(x, y);
                for (const float v : {c.x, c.y, c.z, fb.depth(x, y)})
                    out.push_back(std::bit_cast<std::uint32_t>(v));
            }
        return out;
    }
};

TEST(RasterSimd, LaneFillKeepsTheTopLeftRule) {
    // Samples exactly on edges: a grid of quads whose corners are sample centres, each cut
    // into two triangles along a diagonal, all at one depth (the first drawn wins a tie), so a
    // sample on a shared edge takes the colour of the triangle the top-left rule gives it;
    // then random triangles over them, corners anywhere in the sub-sample grid. Flat and
    // Gouraud, perspective and linear: the lane walk must give the scalar walk's bits. The
    // control: a walk that takes every sample on an edge (bias 0) differs on the grid.
    std::mt19937_64 rng(11);
    FillScene scene(70, 45, 16);
    auto centre = [](int s) { return static_cast<std::int32_t>(256 * s + 128); };
    for (int qy = 0; qy + 5 <= 45; qy += 5)
        for (int qx = 0; qx + 7 <= 70; qx += 7) {
            const std::int32_t x0 = centre(qx), x1 = centre(qx + 7), y0 = centre(qy),
                               y1 = centre(qy + 5);
            const std::array<double, 3> z{0.5, 0.5, 0.5}, w{1.0, 0.5, 2.0};
            scene.add({x0, x1, x1}, {y0, y0, y1}, z, w, rng);
            scene.add({x0, x1, x0}, {y0, y1, y1}, z, w, rng);
        }
    const std::size_t grid_triangles = scene.setup.chunks[0].screen.size();
    std::uniform_int_distribution<std::int32_t> px(-300, 71 * 256), py(-300, 46 * 256);
    std::uniform_real_distribution<double> depth(0.0, 1.0), inv_w(0.1, 4.0);
    for (int i = 0; i < 60; ++i)
        scene.add({px(rng), px(rng), px(rng)}, {py(rng), py(rng), py(rng)},
                  {depth(rng), depth(rng), depth(rng)}, {inv_w(rng), inv_w(rng), inv_w(rng)}, rng);
    for (const auto mode : {detail::Mode::flat, detail::Mode::gouraud})
        for (const bool perspective : {true, false}) {
            std::vector<std::uint32_t> scalar;
            {
                const ScalarFill walk(true);
                scalar = scene.fill(mode, perspective);
            }
            for (const detail::Simd simd : levels()) {
                const SimdChoice choice(simd);
                EXPECT_EQ(scene.fill(mode, perspective), scalar)
                    << static_cast<int>(mode) << (perspective ? "" : " linear") << ", level "
                    << static_cast<int>(simd);
            }
        }
    // The grid alone, flat: each sample the colour of the first triangle covering it by the
    // top-left rule, evaluated here sample by sample; the control: taking every sample on an
    // edge (bias 0) gives another image, so the grid tells the rules apart.
    FillScene grid(70, 45, 16);
    grid.setup.chunks[0] = scene.setup.chunks[0];
    grid.setup.chunks[0].screen.resize(grid_triangles);
    auto by_rule = [&](bool top_left) {
        const auto& chunk = grid.setup.chunks[0];
        std::vector<std::uint32_t> out;
        for (int y = 0; y < grid.height; ++y)
            for (int x = 0; x < grid.width; ++x) {
                glm::vec3 c(0.5f);
                float z = 1.0f;
                for (std::size_t i = 0; i < chunk.screen.size(); ++i) {
                    const auto& t = chunk.screen[i];
                    bool inside = true;
                    for (int k = 0; k < 3; ++k) {
                        const detail::EdgeFunction e(t.x, t.y, k, 256 * x + 128, 256 * y + 128);
                        inside = inside && e.value + (top_left ? e.bias : 0) >= 0;
                    }
                    if (inside) {
                        c = chunk.flat_color[i];
                        z = 0.5f;
                        break;
                    }
                }
                for (const float v : {c.x, c.y, c.z, z})
                    out.push_back(std::bit_cast<std::uint32_t>(v));
            }
        return out;
    };
    const auto rule = by_rule(true);
    EXPECT_EQ(grid.fill(detail::Mode::flat, false), rule);
    EXPECT_NE(by_rule(false), rule) << "the control";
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
    // infinities: the conversion of a row (SSE2 four channels at a time, then the tail) must
    // give to_8bit's byte for each. A row of 7 pixels: 21 channels, one tail of 1 (AVX2, eight
    // channels a step: a tail of 5, four of them in SSE2).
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
    for (const detail::Simd level : levels()) {  // SSE2 four channels a step, AVX2 eight
        const SimdChoice choice(level);
        const raster::Image image = raster::resolve(fb);
        std::size_t wrong = 0;
        for (std::size_t i = 0; i < values.size(); ++i)
            wrong += image.rgb[i] != raster::to_8bit(values[i]);
        EXPECT_EQ(wrong, 0u) << "level " << static_cast<int>(level);
    }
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
