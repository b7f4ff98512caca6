// The rasterizer against closed-form facts: pixel values from the lighting formula written out
// by hand, coverage of shared edges, the depth test, clipping, the spotlight cone, attenuation,
// perspective-correct interpolation, and determinism across threads and tiles.

#include "subdivkit/raster/render.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/subdivide.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

namespace subdivkit {
namespace {

using glm::dvec3;

core::MeshBuffers make_buffers(std::vector<float> positions, std::vector<float> normals,
                               std::vector<std::uint32_t> indices) {
    core::MeshBuffers b;
    b.positions = std::move(positions);
    b.normals = std::move(normals);
    b.indices = std::move(indices);
    return b;
}

core::MeshBuffers sphere_buffers(int level, shapes::Base base = shapes::Base::tetrahedron) {
    auto mesh = shapes::make_solid(base);
    const subdiv::SphereProjection sphere(core::Sphere{{0, 0, 0}, 1.0});
    subdiv::subdivide(mesh, subdiv::Scheme::midpoint, level, sphere);
    return core::to_indexed_buffers(mesh, normals::analytic_normals(mesh, sphere));
}

std::uint8_t expected_8bit(double c) {
    return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(c, 0.0, 1.0)));
}

glm::u8vec3 pixel(const raster::Image& img, int x, int y) {
    const auto* p = img.at(x, y);
    return {p[0], p[1], p[2]};
}

/// World x (or y) on the plane z = 0 seen at a sample coordinate, for a camera on the z axis at
/// distance `d` looking at the origin with vertical field of view `fovy` (degrees), square image.
double world_at(double sample, int size, double d, double fovy) {
    const double ndc = 2.0 * sample / size - 1.0;
    return ndc * d * std::tan(glm::radians(fovy) / 2.0);
}

scene::Scene emissive_scene(int size) {
    scene::Scene s;
    s.image.width = s.image.height = size;
    s.cull = scene::Cull::none;
    s.material = {
        .ka = dvec3(0.0), .kd = dvec3(0.0), .ks = dvec3(0.0), .shininess = 1.0, .ke = dvec3(1.0)};
    s.lights.clear();
    return s;
}

// One triangle, lit once at its centroid:
//
//        C (0, 1, 0)
//       / \          normal +z, facing the camera at (0, 0, 3)
//      /   \         centroid (0, −1/3, 0)
//     A-----B        A = (−1, −1, 0), B = (1, −1, 0)
TEST(Render, FlatLitTrianglePixelEqualsTheFormula) {
    scene::Scene s;
    s.image.width = s.image.height = 64;
    s.shading = scene::Shading::flat;
    s.specular = scene::SpecularModel::reflect;
    s.global_ambient = {0.1, 0.2, 0.3};
    s.lights[0].ambient = {0.2, 0.2, 0.2};
    const auto mesh = make_buffers({-1, -1, 0, 1, -1, 0, 0, 1, 0}, {}, {0, 1, 2});

    const dvec3 p(0.0, -1.0 / 3.0, 0.0), n(0, 0, 1), light(1, 2, 3), eye(0, 0, 3);
    const dvec3 l = glm::normalize(light - p), v = glm::normalize(eye - p);
    const double n_dot_l = glm::dot(n, l);
    const dvec3 r = 2.0 * n_dot_l * n - l;
    const double spec = std::pow(std::max(glm::dot(r, v), 0.0), 32.0);
    dvec3 c(0.0);
    for (int k = 0; k < 3; ++k)
        c[k] = 0.1 * s.global_ambient[k] + 0.1 * 0.2 + 0.8 * std::max(n_dot_l, 0.0) + 0.5 * spec;

    const auto img = raster::render(mesh, s, {.threads = 1});
    const glm::u8vec3 want(expected_8bit(c.x), expected_8bit(c.y), expected_8bit(c.z));
    EXPECT_EQ(pixel(img, 32, 32), want);
    int covered = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            if (pixel(img, x, y) != glm::u8vec3(0)) {
                EXPECT_EQ(pixel(img, x, y), want) << x << "," << y;
                ++covered;
            }
    // The triangle's area on screen: base 2 and height 2 at distance 3, over 2·3·tan(22.5°) per 64 px.
    const double px_per_unit = 64.0 / (2.0 * 3.0 * std::tan(glm::radians(22.5)));
    EXPECT_NEAR(covered, 2.0 * px_per_unit * px_per_unit, 0.03 * 2.0 * px_per_unit * px_per_unit);
}

TEST(Render, NearerTriangleWinsWhateverTheDrawOrder) {
    // Near: z = 0.5, normal towards the light. Far: z = 0, larger, normal perpendicular to it.
    const std::vector<float> near_p{-0.5f, -0.5f, 0.5f, 0.5f, -0.5f, 0.5f, 0.0f, 0.5f, 0.5f};
    const std::vector<float> near_n{0, 0, 1, 0, 0, 1, 0, 0, 1};
    const std::vector<float> far_p{-1, -1, 0, 1, -1, 0, 0, 1, 0};
    const std::vector<float> far_n{1, 0, 0, 1, 0, 0, 1, 0, 0};
    auto concat = [](std::vector<float> a, const std::vector<float>& b) {
        a.insert(a.end(), b.begin(), b.end());
        return a;
    };
    scene::Scene s;
    s.image.width = s.image.height = 48;
    s.image.background = {0.5, 0.5, 0.5};
    s.shading = scene::Shading::gouraud;
    s.local_viewer = false;
    s.global_ambient = {0.2, 0.2, 0.2};
    s.material.kd = dvec3(0.5);
    s.material.ks = dvec3(0.25);
    s.lights[0].position = {0, 0, 1, 0};
    const auto near_first = make_buffers(concat(near_p, far_p), concat(near_n, far_n),
                                         {0, 1, 2, 3, 4, 5});
    const auto far_first = make_buffers(concat(far_p, near_p), concat(far_n, near_n),
                                        {0, 1, 2, 3, 4, 5});
    for (const auto shading :
         {scene::Shading::flat, scene::Shading::gouraud, scene::Shading::phong}) {
        s.shading = shading;
        const auto a = raster::render(near_first, s), b = raster::render(far_first, s);
        EXPECT_EQ(a, b) << scene::to_string(shading);
    }
    s.shading = scene::Shading::gouraud;
    const auto img = raster::render(far_first, s);
    // Near triangle: ga·ka + kd·1 + ks·(N·H)^32 with H = (0, 0, 1): 0.02 + 0.5 + 0.25.
    EXPECT_EQ(pixel(img, 24, 24), glm::u8vec3(expected_8bit(0.02 + 0.5 + 0.25)));
    // Far triangle where the near one does not cover it: ambient only.
    EXPECT_EQ(pixel(img, 24, 40), glm::u8vec3(expected_8bit(0.02)));
}

/// A planar n × n grid in z = 0, centred, with normals +z, as buffers.
core::MeshBuffers planar_grid(int n, double half_size) {
    core::MeshBuffers b;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            b.positions.push_back(static_cast<float>(-half_size + 2.0 * half_size * i / n));
            b.positions.push_back(static_cast<float>(-half_size + 2.0 * half_size * j / n));
            b.positions.push_back(0.0f);
            b.normals.insert(b.normals.end(), {0.0f, 0.0f, 1.0f});
        }
    auto at = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            b.indices.insert(b.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j),
                                               at(i + 1, j + 1), at(i, j + 1)});
    return b;
}

TEST(Render, GouraudWithAllVertexNormalsEqualEqualsFlat) {
    const auto grid = planar_grid(4, 1.0);
    scene::Scene s;
    s.image.width = s.image.height = 64;
    s.local_viewer = false;
    s.specular = scene::SpecularModel::halfway;
    s.lights[0].position = {1, 2, 3, 0};
    s.shading = scene::Shading::flat;
    const auto flat = raster::render(grid, s);
    s.shading = scene::Shading::gouraud;
    const auto gouraud = raster::render(grid, s);
    EXPECT_EQ(flat, gouraud);
    EXPECT_NE(pixel(flat, 32, 32), glm::u8vec3(0));
}

TEST(Render, SpotlightConeEdgeLandsWhereTheCutoffSays) {
    // Spot 2 above the plane z = 0, pointing down, cutoff 30°: lit exactly where the distance
    // from the axis is below 2·tan 30°.
    const int size = 201;
    const double d = 5.0, fovy = 60.0, h = 2.0, cutoff = 30.0;
    scene::Scene s;
    s.image.width = s.image.height = size;
    s.camera.eye = {0, 0, d};
    s.camera.fovy = fovy;
    s.material = {
        .ka = dvec3(0.0), .kd = dvec3(1.0), .ks = dvec3(0.0), .shininess = 1.0, .ke = dvec3(0.0)};
    s.lights[0] =
        scene::Light{.position = {0, 0, h, 1}, .spot_direction = {0, 0, -1}, .spot_cutoff = cutoff};
    const auto img = raster::render(planar_grid(8, 4.0), s);
    const double radius = h * std::tan(glm::radians(cutoff));
    const double pixel_size = world_at(1.0, size, d, fovy) - world_at(0.0, size, d, fovy);
    const int row = size / 2;  // its centres lie on y = 0
    int checked = 0;
    for (int x = 0; x < size; ++x) {
        const double rho = std::abs(world_at(x + 0.5, size, d, fovy));
        if (std::abs(rho - radius) < 0.01 * pixel_size) continue;  // too close to call
        const bool lit = pixel(img, x, row).x > 0;
        EXPECT_EQ(lit, rho < radius)
            << "x " << x << " at " << rho << " from the axis, edge at " << radius;
        ++checked;
    }
    EXPECT_GT(checked, size - 3);
}

TEST(Render, AttenuationHalvesTheLightAtTheDistanceTheFormulaSays) {
    // Light 2 above the point the centre pixel sees, N·L = 1, kd·Ld = 0.8: unattenuated 0.8, and
    // 1 / (1 + c·d²) = 1/2 at d = 2 for c = 1/4 (and 1 / (1 + b·d) for b = 1/2).
    const int size = 101;
    scene::Scene s;
    s.image.width = s.image.height = size;
    s.material.ka = dvec3(0.0);
    s.material.ks = dvec3(0.0);
    s.lights[0].position = {0, 0, 2, 1};
    const auto grid = planar_grid(2, 2.0);
    auto centre_with = [&](dvec3 attenuation) {
        s.lights[0].attenuation = attenuation;
        return pixel(raster::render(grid, s), size / 2, size / 2);
    };
    EXPECT_EQ(centre_with({1, 0, 0}), glm::u8vec3(expected_8bit(0.8)));
    EXPECT_EQ(centre_with({1, 0, 0.25}), glm::u8vec3(expected_8bit(0.4)));
    EXPECT_EQ(centre_with({1, 0.5, 0}), glm::u8vec3(expected_8bit(0.4)));
    EXPECT_EQ(centre_with({0, 0.5, 0}), glm::u8vec3(expected_8bit(0.8)));
}

TEST(Render, SharedEdgesThroughPixelCentresAreDrawnExactlyOnce) {
    // A 4 × 4 grid whose vertices project exactly onto pixel centres 10.5, 18.5, …, 42.5: every
    // edge (horizontal, vertical, diagonal) runs through pixel centres. Drawn one triangle at
    // a time, each pixel centre in [10.5, 42.5)² is covered by exactly one triangle (top-left
    // rule: the left and top borders belong to the square, the right and bottom do not).
    const int size = 64;
    auto s = emissive_scene(size);
    const double d = 3.0, fovy = 45.0;
    core::MeshBuffers grid;
    for (int j = 0; j <= 4; ++j)
        for (int i = 0; i <= 4; ++i) {
            grid.positions.push_back(static_cast<float>(world_at(10.5 + 8 * i, size, d, fovy)));
            grid.positions.push_back(static_cast<float>(-world_at(10.5 + 8 * j, size, d, fovy)));
            grid.positions.push_back(0.0f);
        }
    for (std::uint32_t j = 0; j < 4; ++j)
        for (std::uint32_t i = 0; i < 4; ++i) {
            const std::uint32_t a = j * 5 + i, b = a + 1, c = a + 6, e = a + 5;
            // Alternate the diagonal so both orientations of shared diagonals occur.
            if ((i + j) % 2) grid.indices.insert(grid.indices.end(), {a, c, b, a, e, c});
            else grid.indices.insert(grid.indices.end(), {a, e, b, b, e, c});
        }
    std::vector<int> count(size * size, 0);
    for (std::size_t t = 0; t < grid.triangle_count(); ++t) {
        auto one = grid;
        one.indices.assign(grid.indices.begin() + 3 * t, grid.indices.begin() + 3 * t + 3);
        const auto img = raster::render(one, s);
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) count[y * size + x] += img.at(x, y)[0] > 0 ? 1 : 0;
    }
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const bool inside = x >= 10 && x < 42 && y >= 10 && y < 42;
            EXPECT_EQ(count[y * size + x], inside ? 1 : 0) << "pixel " << x << "," << y;
        }
}

TEST(Render, ClosedMeshHasNoCracksAndNoPixelDrawnTwice) {
    // A rotated level-2 geodesic sphere (convex: its faces are those of its vertices' convex
    // hull), its front faces drawn one at a time: inside the silhouette every pixel is covered
    // exactly once. (The tetrahedron-based spheres are not convex at low levels: their
    // projections legitimately overlap near the silhouette.)
    const auto sphere = sphere_buffers(2, shapes::Base::icosahedron);
    auto s = emissive_scene(96);
    s.cull = scene::Cull::back;
    s.model_matrix = glm::rotate(glm::rotate(glm::dmat4(1.0), 0.7, dvec3(1, 0, 0)), 0.4,
                                 dvec3(0, 1, 1));
    const auto whole = raster::render(sphere, s);
    std::vector<int> count(96 * 96, 0);
    for (std::size_t t = 0; t < sphere.triangle_count(); ++t) {
        auto one = sphere;
        one.indices.assign(sphere.indices.begin() + 3 * t, sphere.indices.begin() + 3 * t + 3);
        const auto img = raster::render(one, s);
        for (int i = 0; i < 96 * 96; ++i) count[i] += img.rgb[3 * i] > 0 ? 1 : 0;
    }
    int inside = 0;
    for (int i = 0; i < 96 * 96; ++i) {
        const bool covered = whole.rgb[3 * i] > 0;
        inside += covered;
        EXPECT_EQ(count[i], covered ? 1 : 0) << "pixel " << i % 96 << "," << i / 96;
    }
    // The silhouette of the unit sphere from distance 3: radius tan(asin(1/3)) / tan(22.5°) · 48 px.
    const double r = std::tan(std::asin(1.0 / 3.0)) / std::tan(glm::radians(22.5)) * 48.0;
    EXPECT_GT(inside, 0.6 * M_PI * r * r);  // the inscribed polyhedron's silhouette is smaller
    EXPECT_LT(inside, 1.02 * M_PI * r * r);
}

TEST(Render, TriangleCrossingTheNearPlaneIsClippedNotDropped) {
    // A floor y = −1 from z = −10 to z = 10, the camera at z = 3: the floor runs behind the
    // camera. Rows well below the horizon see it; rows above the horizon do not.
    const int size = 64;
    auto s = emissive_scene(size);
    const auto floor = make_buffers({-10, -1, -10, 10, -1, -10, 10, -1, 10, -10, -1, 10}, {},
                                    {0, 3, 2, 0, 2, 1});
    raster::RenderStats stats;
    const auto img = raster::render(floor, s, {.stats = &stats});
    EXPECT_EQ(stats.clipped, 2u);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const bool covered = img.at(x, y)[0] > 0;
            if (y < size / 2) {
                EXPECT_FALSE(covered) << x << "," << y;
            } else if (y >= 40) {
                EXPECT_TRUE(covered) << x << "," << y;  // floor at z > −10 there (see the comment)
            }
        }
}

TEST(Render, PerspectiveCorrectColourMatchesTheWorldPointUnderThePixel) {
    // Gouraud colours 0.8·(N·L) at the corners of a triangle tilted in depth: 0.8, 0, 0. The
    // colour at a pixel equals 0.8 × the world barycentric weight of corner A at the point
    // the pixel's ray hits; screen-linear interpolation does not.
    const int size = 96;
    const dvec3 a(-1, -1, 1), b(1, -1, 1), c(0, 1, -6), eye(0, 0, 3);
    scene::Scene s;
    s.image.width = s.image.height = size;
    s.shading = scene::Shading::gouraud;
    s.material = {
        .ka = dvec3(0.0), .kd = dvec3(0.8), .ks = dvec3(0.0), .shininess = 1.0, .ke = dvec3(0.0)};
    s.lights[0].position = {0, 0, 1, 0};
    const auto tri = make_buffers({-1, -1, 1, 1, -1, 1, 0, 1, -6}, {0, 0, 1, 1, 0, 0, 0, 1, 0},
                                  {0, 1, 2});
    const auto persp = raster::render(tri, s);
    s.interpolation = scene::Interpolation::linear;
    const auto linear = raster::render(tri, s);
    const dvec3 normal = glm::cross(b - a, c - a);
    int checked = 0, linear_off = 0;
    for (int y = 0; y < size; y += 3)
        for (int x = 0; x < size; x += 3) {
            const dvec3 dir(world_at(x + 0.5, size, 1.0, 45.0), -world_at(y + 0.5, size, 1.0, 45.0),
                            -1.0);
            const double t = glm::dot(a - eye, normal) / glm::dot(dir, normal);
            const dvec3 p = eye + t * dir;
            // Barycentric weight of A at p: area(p, B, C) / area(A, B, C).
            const double wa = glm::dot(glm::cross(b - p, c - p), normal) / glm::dot(normal, normal);
            const double wb = glm::dot(glm::cross(c - p, a - p), normal) / glm::dot(normal, normal);
            if (wa < 0.02 || wb < 0.02 || 1 - wa - wb < 0.02) continue;  // stay off the edges
            const int want = expected_8bit(0.8 * wa);
            EXPECT_NEAR(persp.at(x, y)[0], want, 1) << x << "," << y;
            linear_off += std::abs(linear.at(x, y)[0] - want) > 3;
            ++checked;
        }
    EXPECT_GT(checked, 50);
    EXPECT_GT(linear_off, checked / 4);  // the comparison mode really is different
}

TEST(Render, TwoSidedLightingUsesTheBackMaterialAndTheFlippedNormal) {
    // The grid (normal +z) seen from behind, lit from behind: with two_sided, −N faces the
    // light and the viewer, so c = kd_b + ks_b; one-sided, N·L = −1 and only ambient is left.
    scene::Scene s;
    s.image.width = s.image.height = 32;
    s.shading = scene::Shading::flat;
    s.camera.eye = {0, 0, -3};
    s.cull = scene::Cull::none;
    s.local_viewer = false;
    s.global_ambient = {0.4, 0.4, 0.4};
    s.lights[0].position = {0, 0, -1, 0};
    s.material = {
        .ka = dvec3(0.2), .kd = dvec3(0.9), .ks = dvec3(0.9), .shininess = 8.0, .ke = dvec3(0.0)};
    s.back_material = scene::Material{.ka = dvec3(0.0),
                                      .kd = {0.4, 0.1, 0.1},
                                      .ks = dvec3(0.25),
                                      .shininess = 8.0,
                                      .ke = dvec3(0.0)};
    const auto grid = planar_grid(2, 1.0);
    s.two_sided = true;
    EXPECT_EQ(pixel(raster::render(grid, s), 16, 16),
              glm::u8vec3(expected_8bit(0.65), expected_8bit(0.35), expected_8bit(0.35)));
    s.two_sided = false;
    EXPECT_EQ(pixel(raster::render(grid, s), 16, 16), glm::u8vec3(expected_8bit(0.4 * 0.2)));
    s.cull = scene::Cull::back;
    EXPECT_EQ(pixel(raster::render(grid, s), 16, 16), glm::u8vec3(0));
}

TEST(Render, SkippingInactiveTermsGivesTheIdenticalImage) {
    // A light that contributes nothing, ks = 0 for the front, attenuation (1, 0, 0), a spot,
    // two-sided with a back material that has a specular term: every shading mode.
    const auto sphere = sphere_buffers(3);
    scene::Scene s;
    s.image.width = s.image.height = 64;
    s.cull = scene::Cull::none;
    s.two_sided = true;
    s.global_ambient = {0.05, 0.05, 0.05};
    s.material.ks = dvec3(0.0);
    s.back_material = scene::Material{};
    s.lights = {
        scene::Light{.position = {1, 2, 3, 1}, .ambient = dvec3(0.1)},
        scene::Light{.position = {0, 0, 5, 1}, .diffuse = dvec3(0.0), .specular = dvec3(0.0)},
        scene::Light{.position = {-1, 1, 2, 0}, .diffuse = {0.2, 0.3, 0.9}},
        scene::Light{.position = {0, 2, 2, 1},
                     .attenuation = {0.5, 0.2, 0.1},
                     .spot_direction = {0, -1, -1},
                     .spot_cutoff = 25,
                     .spot_exponent = 4}};
    s.model_matrix = glm::translate(glm::dmat4(1.0), dvec3(0, 0, 1.2));  // the camera sees inside
    for (const auto shading : {scene::Shading::flat, scene::Shading::gouraud, scene::Shading::phong,
                               scene::Shading::blinn_phong}) {
        for (const bool gate : {false, true}) {
            s.shading = shading;
            s.specular_gate = gate;
            const auto fast = raster::render(sphere, s);
            const auto generic = raster::render(sphere, s, {.skip_inactive_terms = false});
            EXPECT_EQ(fast, generic) << scene::to_string(shading) << " gate " << gate;
        }
    }
}

TEST(Render, CulledBackFacesCostNoVertexLighting) {
    // Gouraud lights only the vertices of drawn triangles: from distance 3 less than half of a
    // sphere's vertices are on front faces; without culling every vertex is used.
    const auto sphere = sphere_buffers(4);
    scene::Scene s;
    s.image.width = s.image.height = 64;
    s.shading = scene::Shading::gouraud;
    raster::RenderStats stats;
    (void)raster::render(sphere, s, {.stats = &stats});
    EXPECT_GT(stats.lit_vertices, 0u);
    EXPECT_LT(stats.lit_vertices, sphere.vertex_count() / 2 + sphere.vertex_count() / 10);
    EXPECT_EQ(stats.culled + stats.rasterized + stats.rejected, sphere.triangle_count());
    s.cull = scene::Cull::none;
    (void)raster::render(sphere, s, {.stats = &stats});
    EXPECT_EQ(stats.lit_vertices, sphere.vertex_count());
    EXPECT_EQ(stats.culled, 0u);
}

TEST(Render, OutputDoesNotDependOnThreadsOrTiles) {
    const auto sphere = sphere_buffers(4);
    scene::Scene s;
    s.image.width = 100;
    s.image.height = 70;
    s.ssaa = 2;
    s.wireframe = true;
    const auto reference = raster::render(sphere, s, {.threads = 1, .tile_size = 64});
    for (const int threads : {2, 3, 8})
        for (const int tile : {8, 16, 256})
            EXPECT_EQ(raster::render(sphere, s, {.threads = threads, .tile_size = tile}), reference)
                << threads << " threads, tile " << tile;
}

TEST(Render, TileByTileRenderEqualsDrawThenResolve) {
    // render() without the wireframe clears, fills and resolves each tile on its own (and sets
    // up a mesh of 16 384 triangles in one chunk a thread): the image must be resolve(draw())'s,
    // bit for bit, for every mode, with and without SSAA (3 does not divide the tile size),
    // on any thread count and tile size.
    const auto sphere = sphere_buffers(6);
    scene::Scene s;
    s.image.width = 72;
    s.image.height = 48;
    s.image.background = {0.2, 0.3, 0.4};
    for (const auto shading : {scene::Shading::flat, scene::Shading::gouraud, scene::Shading::phong,
                               scene::Shading::blinn_phong})
        for (const int ssaa : {1, 3}) {
            s.shading = shading;
            s.ssaa = ssaa;
            raster::Framebuffer fb(s.image.width * ssaa, s.image.height * ssaa);
            fb.clear(s.image.background);
            raster::draw(sphere, s, fb, {.threads = 1});
            const raster::Image reference = raster::resolve(fb, ssaa);
            for (const auto& [threads, tile] :
                 {std::pair{1, 64}, std::pair{2, 8}, std::pair{3, 64}})
                EXPECT_EQ(raster::render(sphere, s, {.threads = threads, .tile_size = tile}),
                          reference)
                    << scene::to_string(shading) << ", ssaa " << ssaa << ", " << threads
                    << " threads, tile " << tile;
        }
}

TEST(Render, SeveralDrawsTileByTileEqualOneFramebuffer) {
    // render(draws) fills each tile with every draw in turn: the image must be that of one
    // framebuffer cleared once, draw() of each, resolve(), bit for bit. Two interpenetrating
    // spheres of different materials and shading (the depth test decides between draws), with
    // and without SSAA, on 1 and 3 threads; the control: the first draw alone differs.
    const auto sphere = sphere_buffers(4);
    scene::Scene a;
    a.image.width = 80;
    a.image.height = 60;
    a.image.background = {0.1, 0.2, 0.3};
    a.model_matrix = glm::translate(glm::dmat4(1.0), dvec3(-0.4, 0, 0));
    scene::Scene b = a;
    b.model_matrix = glm::translate(glm::dmat4(1.0), dvec3(0.4, 0.1, 0.2));
    b.material.kd = {0.9, 0.2, 0.1};
    for (const auto shading :
         {scene::Shading::flat, scene::Shading::gouraud, scene::Shading::blinn_phong})
        for (const int ssaa : {1, 2}) {
            a.shading = shading;
            a.ssaa = b.ssaa = ssaa;
            b.shading = scene::Shading::phong;
            raster::Framebuffer fb(a.image.width * ssaa, a.image.height * ssaa);
            fb.clear(a.image.background);
            raster::draw(sphere, a, fb, {.threads = 1});
            raster::draw(sphere, b, fb, {.threads = 1});
            const raster::Image reference = raster::resolve(fb, ssaa);
            for (const int threads : {1, 3})
                EXPECT_EQ(raster::render({{&sphere, a}, {&sphere, b}}, {.threads = threads}),
                          reference)
                    << scene::to_string(shading) << ", ssaa " << ssaa << ", " << threads
                    << " threads";
            EXPECT_NE(raster::render({{&sphere, a}}), reference) << "the control";
        }
}

TEST(Render, SupersamplingAveragesTheSamplesOfAPixel) {
    // A quad whose left edge runs down the middle of pixel column 10: with 4 × 4 samples, two
    // of each row's four samples are inside. Emission 0.8: columns 9, 10, 11 → 0, 0.4, 0.8.
    const int size = 32;
    auto s = emissive_scene(size);
    s.material.ke = dvec3(0.8);
    const double x0 = world_at(10.5, size, 3.0, 45.0), x1 = world_at(30.0, size, 3.0, 45.0);
    const auto quad = make_buffers({static_cast<float>(x0), -1, 0, static_cast<float>(x1), -1, 0,
                                    static_cast<float>(x1), 1, 0, static_cast<float>(x0), 1, 0},
                                   {}, {0, 1, 2, 0, 2, 3});
    s.ssaa = 4;
    const auto img = raster::render(quad, s);
    EXPECT_EQ(img.at(9, 16)[0], 0);
    EXPECT_EQ(img.at(10, 16)[0], expected_8bit(0.4));
    EXPECT_EQ(img.at(11, 16)[0], expected_8bit(0.8));
    s.ssaa = 1;  // the default: the sample at 10.5 lies on a left edge, so it is inside
    EXPECT_EQ(raster::render(quad, s).at(10, 16)[0], expected_8bit(0.8));
}

TEST(Render, WireframeOnlyDrawsTheEdgesOfTheTetrahedron) {
    auto mesh = shapes::make_solid(shapes::Base::tetrahedron);
    const auto tet = core::to_indexed_buffers(mesh);
    scene::Scene s;
    s.image.width = s.image.height = 64;
    s.cull = scene::Cull::none;
    s.fill = false;
    s.wireframe = true;
    s.wireframe_color = {1.0, 0.0, 0.0};
    const auto img = raster::render(tet, s);
    const glm::dmat4 mvp = scene::model_view_projection(s);
    for (std::size_t v = 0; v < tet.vertex_count(); ++v) {
        const glm::dvec4 c = mvp * glm::dvec4(tet.positions[3 * v], tet.positions[3 * v + 1],
                                              tet.positions[3 * v + 2], 1);
        const int x = static_cast<int>((c.x / c.w * 0.5 + 0.5) * 64),
                  y = static_cast<int>((0.5 - c.y / c.w * 0.5) * 64);
        if (x < 0 || y < 0 || x >= 64 || y >= 64) continue;
        EXPECT_EQ(pixel(img, x, y), glm::u8vec3(255, 0, 0)) << "vertex " << v;
    }
    int red = 0;
    for (int i = 0; i < 64 * 64; ++i) red += img.rgb[3 * i] == 255;
    EXPECT_GT(red, 64);           // lines were drawn
    EXPECT_LT(red, 64 * 64 / 4);  // and nothing was filled
}

TEST(Render, BadBuffersAreRejectedWithAClearError) {
    const scene::Scene s;
    EXPECT_THROW(raster::render(make_buffers({0, 0, 0, 1, 0, 0, 0, 1, 0}, {}, {0, 1, 3}), s),
                 core::InvalidInput);
    EXPECT_THROW(raster::render(make_buffers({0, 0, 0, 1, 0}, {}, {}), s), core::InvalidInput);
    EXPECT_THROW(raster::render(make_buffers({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 1}, {0, 1, 2}), s),
                 core::InvalidInput);
    scene::Scene bad;
    bad.lights[0].spot_cutoff = 120;
    EXPECT_THROW(raster::render(make_buffers({0, 0, 0, 1, 0, 0, 0, 1, 0}, {}, {0, 1, 2}), bad),
                 core::InvalidInput);
}

// Progress: "triangles set up" 0 then all, then one "tiles filled" report per tile (the 64 × 64
// sample tiles of a 256 × 192 image with ssaa 2: 8 × 6 = 48), and the image is the one drawn
// without reports, on 1 and 3 threads.
TEST(Render, ProgressCountsTrianglesThenTilesAndChangesNothing) {
    const auto mesh = sphere_buffers(3);
    scene::Scene s;
    s.image.width = 256;
    s.image.height = 192;
    s.ssaa = 2;
    const auto plain = raster::render(mesh, s, {.threads = 1});
    for (int threads : {1, 3}) {
        std::vector<std::pair<std::string, std::uint64_t>> calls;
        std::uint64_t tiles = 0;
        const auto image = raster::render(mesh, s,
                                          {.threads = threads,
                                           .progress = [&](std::string_view stage, std::uint64_t d,
                                                           std::uint64_t t) {
                                               calls.emplace_back(std::string(stage), d);
                                               if (stage == "tiles filled") tiles = t;
                                           }});
        ASSERT_GE(calls.size(), 4u);
        EXPECT_EQ(calls[0], (std::pair<std::string, std::uint64_t>{"triangles set up", 0}));
        EXPECT_EQ(calls[1], (std::pair<std::string, std::uint64_t>{"triangles set up",
                                                                   mesh.triangle_count()}));
        EXPECT_EQ(calls[2], (std::pair<std::string, std::uint64_t>{"tiles filled", 0}));
        EXPECT_EQ(tiles, 48u);
        EXPECT_EQ(calls.back(), (std::pair<std::string, std::uint64_t>{"tiles filled", 48}));
        if (threads == 1) {
            EXPECT_EQ(calls.size(), 2u + 49u);
        }
        EXPECT_EQ(image.rgb, plain.rgb);
    }
}

}  // namespace
}  // namespace subdivkit
