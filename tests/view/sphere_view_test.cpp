#include "subdivkit/view/sphere_view.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/sphere/pipeline.h"
#include "subdivkit/subdiv/split.h"
#include "subdivkit/subdiv/subdivide.h"
#include "support/conformity.h"
#include "support/sphere_outline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace subdivkit;

namespace {

const glm::u8vec3 kMagenta{255, 0, 255};

scene::Scene make_scene(int w, int h, glm::dvec3 eye, glm::dvec3 target = {0, 0, 0},
                        double fovy = 45) {
    scene::Scene s;
    s.image.width = w;
    s.image.height = h;
    s.image.background = {1.0, 0.0, 1.0};
    s.camera.eye = eye;
    s.camera.target = target;
    s.camera.fovy = fovy;
    s.camera.up = std::abs(glm::normalize(target - eye).y) > 0.99 ? glm::dvec3(1, 0, 0)
                                                                  : glm::dvec3(0, 1, 0);
    s.lights[0].ambient = {0.2, 0.2, 0.2};
    return s;
}

core::MeshBuffers sphere_buffers(const core::TriMesh& mesh) {
    const subdiv::SphereProjection sphere;
    return core::to_indexed_buffers(mesh, normals::analytic_normals(mesh, sphere));
}

scene::Scene random_scene(std::mt19937& rng, int max_side) {
    std::uniform_real_distribution<double> u(-1.0, 1.0), dist(1.15, 8.0), fov(20.0, 90.0);
    std::uniform_int_distribution<int> side(48, max_side);
    glm::dvec3 dir;
    do dir = {u(rng), u(rng), u(rng)};
    while (glm::length(dir) < 0.1 || glm::length(dir) > 1.0);
    const glm::dvec3 eye = glm::normalize(dir) * dist(rng);
    const glm::dvec3 target = 0.6 * glm::dvec3(u(rng), u(rng), u(rng));
    return make_scene(side(rng), side(rng), eye, target, fov(rng));
}

void expect_conforming(const core::TriMesh& m, const std::string& what) {
    const auto c = test::check_conformity(m, {.geometric_t_junctions = false});
    EXPECT_TRUE(c.ok()) << what << ": " << c.summary();
    EXPECT_EQ(c.euler, 2) << what;
    EXPECT_GT(c.signed_volume, 0.0) << what;
}

}  // namespace

namespace {

// The first point where the ray from `eye` through `p` meets the unit sphere (p is inside it
// or on it).
OpenMesh::Vec3d ray_hit(const glm::dvec3& eye, const OpenMesh::Vec3d& p) {
    const OpenMesh::Vec3d e(eye.x, eye.y, eye.z);
    const OpenMesh::Vec3d u = (p - e).normalized();
    const double b = OpenMesh::dot(e, u), c = OpenMesh::dot(e, e) - 1.0;
    const double t = -b - std::sqrt(std::max(0.0, b * b - c));
    return e + t * u;
}

glm::dvec3 g(const OpenMesh::Vec3d& v) { return {v[0], v[1], v[2]}; }

// The shading a face's point P shows (position P, the interpolated analytic normal P / |P|)
// against the true sphere's at the same pixel (the ray's hit S, normal S), 8-bit levels.
double shading_difference(const lighting::LightingProgram& lit, const scene::Scene& s,
                          const OpenMesh::Vec3d& p) {
    const OpenMesh::Vec3d q = ray_hit(s.camera.eye, p);
    const auto view_of = [&](const OpenMesh::Vec3d& x) {
        return s.local_viewer ? glm::normalize(s.camera.eye - g(x))
                              : -glm::normalize(s.camera.target - s.camera.eye);
    };
    const glm::dvec3 a = lit.shade(g(p), glm::normalize(g(p)), view_of(p));
    const glm::dvec3 b = lit.shade(g(q), glm::normalize(g(q)), view_of(q));
    const glm::dvec3 d = glm::abs(a - b);
    return 255.0 * std::max({d.x, d.y, d.z});
}

std::vector<scene::Scene> shading_scenes() {
    std::vector<scene::Scene> scenes;
    auto s = make_scene(512, 512, {0, 0.3, 3});  // the format's default light and material
    scenes.push_back(s);
    s.shading = scene::Shading::blinn_phong;  // halfway
    s.material.shininess = 80;
    scenes.push_back(s);
    s = make_scene(640, 480, {1.5, 1.0, 2.2});
    s.lights[0].position = {-2.0, 1.0, 2.0, 1.0};
    s.lights[0].attenuation = {0.5, 0.2, 0.1};
    scene::Light sun;
    sun.position = {0.3, 1.0, 0.2, 0.0};
    sun.diffuse = {0.4, 0.3, 0.2};
    sun.specular = {0.6, 0.6, 0.6};
    s.lights.push_back(sun);
    s.local_viewer = false;
    s.material.shininess = 12;
    scenes.push_back(s);
    return scenes;
}

}  // namespace

// Seen from (0, 0, 3), the far side of the sphere needs nothing: faces there stay at the base
// level or the level one above it (the closure's grading), while the silhouette is refined.
TEST(SphereView, FacesTurnedAwayStayCoarse) {
    const auto s = make_scene(1920, 1080, {0, 0, 3});
    const auto a = view::adaptive_sphere(s, {.match_uniform = false});
    const double base_edge =
        (shapes::icosahedron_data().vertices[0] - shapes::icosahedron_data().vertices[1]).norm();
    double far_side_shortest = 1e9, silhouette_shortest = 1e9;
    for (const auto& t : metrics::triangles_of(a.mesh)) {
        const auto g = (t[0] + t[1] + t[2]) / 3.0;
        double shortest = 1e9;
        for (int k = 0; k < 3; ++k) shortest = std::min(shortest, (t[(k + 1) % 3] - t[k]).norm());
        if (g[2] < -0.6) far_side_shortest = std::min(far_side_shortest, shortest);
        if (std::abs(g[2] - 1.0 / 3.0) < 0.05)
            silhouette_shortest = std::min(silhouette_shortest, shortest);
    }
    // Nothing finer than a green half of a level-1 face there: its shortest side is a quarter
    // of a base edge, lengthened by the projection (measured 0.297 of a base edge; bound 0.27).
    EXPECT_GT(far_side_shortest, 0.27 * base_edge);
    EXPECT_LT(silhouette_shortest, base_edge / 16.0);
    EXPECT_LE(a.error.worst_pixel_error, 0.5);

    // Reproducing the uniform level along the outline (the default) changes the base, not
    // this: the octahedron's far side stays as coarse.
    const auto ref = view::uniform_reference(s, core::unit_sphere());
    ASSERT_TRUE(ref);
    const auto m = view::adaptive_sphere(s);
    const auto& base = shapes::solid_data(ref->base);
    const double edge =
        (base.vertices[base.triangles[0][0]] - base.vertices[base.triangles[0][1]]).norm();
    double shortest_back = 1e9;
    for (const auto& t : metrics::triangles_of(m.mesh))
        if (((t[0] + t[1] + t[2]) / 3.0)[2] < -0.6)
            for (int k = 0; k < 3; ++k)
                shortest_back = std::min(shortest_back, (t[(k + 1) % 3] - t[k]).norm());
    EXPECT_GT(shortest_back, 0.25 * edge);

    // Looking away from the sphere: nothing is in the frustum, nothing is refined.
    const auto away = view::adaptive_sphere(make_scene(640, 480, {0, 0, 3}, {0, 0, 10}),
                                            {.match_uniform = false});
    EXPECT_EQ(away.mesh.n_faces(), 20u);
    EXPECT_EQ(away.error.visible_faces, 0u);
}

// Conformity and topology of the adaptive mesh for many random cameras, checked from corner
// triples; every visible face meets the target unless the level cap stopped it.
TEST(SphereView, ConformingForRandomCameras) {
    std::mt19937 rng(13);
    for (int i = 0; i < 60; ++i) {
        const auto s = random_scene(rng, 2400);
        std::uniform_real_distribution<double> target(0.25, 2.0);
        const view::ViewTarget vt{.max_pixel_error = target(rng),
                                  .interior_pixel_error = {},
                                  .interior_shading_error = {},
                                  .max_normal_angle_deg = {}};
        const auto a = view::adaptive_sphere(s, {.target = vt});
        expect_conforming(a.mesh, "camera " + std::to_string(i));
        if (a.stats.deepest < 12) {
            EXPECT_LE(a.error.worst_pixel_error, vt.max_pixel_error) << "camera " << i;
        }
    }
}

// The selector's shortcuts (what a face inherits from its parent, the corner terms cached per
// vertex) change nothing: adaptive_sphere_buffers makes the triangles that the plain selector
// SphereView::needs_refinement, offered face by face with nothing inherited, makes through the
// generic operator, for the benchmark's views and random cameras, under both criteria. The
// negative control: a reference with a 1 % looser pixel target makes other meshes.
TEST(SphereView, BuffersMatchThePlainSelector) {
    std::mt19937 rng(131);
    std::vector<scene::Scene> scenes = {make_scene(512, 512, {0, 0.3, 3}),
                                        make_scene(1920, 1080, {0, 0.3, 3}),
                                        make_scene(3840, 2160, {0, 0.3, 3}),
                                        make_scene(1920, 1080, {0, 0.12, 1.2})};
    for (int i = 0; i < 24; ++i) scenes.push_back(random_scene(rng, 2400));
    const auto reference = [](const scene::Scene& s, const view::AdaptiveSphereOptions& o,
                              double loosen) {
        const auto ref = view::uniform_reference(s, o.sphere, o.target.max_pixel_error);
        view::ViewTarget vt = o.target;
        vt.max_pixel_error *= loosen;
        std::optional<view::GrazingBand> band;
        if (ref) band = view::GrazingBand{ref->level, o.grazing_band_px};
        const view::SphereView sv(s, o.sphere, vt, band);
        const auto& base = shapes::solid_data(ref ? ref->base : o.base);
        subdiv::AdaptiveArrays arrays{base.vertices, base.triangles};
        const auto plain = [&](const subdiv::CandidateFace& f) {
            return sv.needs_refinement(f.corners, f.level);
        };
        subdiv::adaptive_1to4<core::TriMesh>(arrays, subdiv::EdgeMidpoint{}, plain,
                                             subdiv::SphereProjection{}, {.name = "reference"});
        return arrays;
    };
    int loosened_differ = 0, cases = 0;
    for (std::size_t i = 0; i < scenes.size(); ++i)
        for (const bool shading : {false, true}) {
            view::AdaptiveSphereOptions o;
            if (shading) o.target.interior_shading_error = 1.0;
            const auto fast = view::adaptive_sphere_buffers(scenes[i], o).buffers;
            const auto ref = reference(scenes[i], o, 1.0);
            const std::string what = "scene " + std::to_string(i) + (shading ? " shading" : "");
            ASSERT_EQ(fast.triangle_count(), ref.triangles.size()) << what;
            ASSERT_EQ(fast.positions.size(), 3 * ref.points.size()) << what;
            for (std::size_t t = 0; t < ref.triangles.size(); ++t)
                for (int k = 0; k < 3; ++k)
                    ASSERT_EQ(fast.indices[3 * t + k], std::uint32_t(ref.triangles[t][k]))
                        << what << " triangle " << t;
            for (std::size_t v = 0; v < ref.points.size(); ++v)
                for (int k = 0; k < 3; ++k)
                    ASSERT_EQ(fast.positions[3 * v + k], static_cast<float>(ref.points[v][k]))
                        << what << " vertex " << v;
            const auto loose = reference(scenes[i], o, 1.01);
            ++cases;
            loosened_differ += loose.triangles != ref.triangles;
        }
    // Negative control: the comparison sees a 1 % change of the target in most views.
    EXPECT_GT(loosened_differ, cases / 2) << loosened_differ << " of " << cases;
}

// The error the view criterion claims, measured independently: the rendered mask against the
// true sphere's outline projected from the camera, for fixed and random cameras.
TEST(AdaptiveRender, SilhouetteErrorIsWithinTheTarget) {
    std::vector<scene::Scene> scenes = {make_scene(512, 512, {0, 0, 3}),
                                        make_scene(960, 540, {0.3, 0.2, 1.25}, {0.2, 0.1, 0}),
                                        make_scene(800, 600, {2, 1, 2}, {0.6, 0.4, 0}, 30)};
    std::mt19937 rng(7);
    for (int i = 0; i < 8; ++i) scenes.push_back(random_scene(rng, 400));
    double worst = 0.0;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const auto& s = scenes[i];
        const auto a = view::adaptive_sphere(s);
        const auto image = raster::render(sphere_buffers(a.mesh), s);
        const test::SphereOutline outline(s, core::unit_sphere());
        const auto e = test::mask_error(image, outline, kMagenta, 0.5);
        // Pixel centres are sampled, so the mask misses by at most the geometric error; the
        // outline distance is first order (tolerance 0.02 px).
        EXPECT_LE(e.worst_px, 0.5 + 0.02) << "scene " << i << " (" << a.mesh.n_faces() << " faces)";
        worst = std::max(worst, e.worst_px);
    }
    RecordProperty("worst_mask_error_px", std::to_string(worst));
    // Negative control: the bare icosahedron misses the outline by many pixels.
    const auto& s = scenes[0];
    const auto image = raster::render(sphere_buffers(shapes::icosahedron()), s);
    EXPECT_GT(test::mask_error(image, test::SphereOutline(s, core::unit_sphere()), kMagenta, 0.5)
                  .worst_px,
              5.0);
}

// Crack-free on screen: against a magenta background, no pixel deeper inside the true outline
// than the error target shows the background, for close-ups, partial views and random cameras.
TEST(AdaptiveRender, NoBackgroundInsideTheSilhouette) {
    std::vector<scene::Scene> scenes = {make_scene(640, 640, {0, 0, 1.2}),
                                        make_scene(700, 400, {1.0, 0.9, 0.6}, {0.8, 0.5, 0.3}, 60)};
    std::mt19937 rng(11);
    for (int i = 0; i < 12; ++i) scenes.push_back(random_scene(rng, 320));
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const auto& s = scenes[i];
        for (auto shading : {scene::Shading::phong, scene::Shading::flat}) {
            auto si = s;
            si.shading = shading;
            const auto a = view::adaptive_sphere(si);
            const auto image = raster::render(sphere_buffers(a.mesh), si);
            const auto e = test::mask_error(image, test::SphereOutline(si, core::unit_sphere()),
                                            kMagenta, 0.52);
            EXPECT_EQ(e.holes, 0u) << "scene " << i << " " << scene::to_string(shading);
        }
    }
    // Negative control: a face split 1→4 and projected with its neighbours left alone opens
    // cracks between the bulging new edges and the neighbours' chords.
    auto m = shapes::icosahedron();
    std::vector<OpenMesh::Vec3d> points;
    std::vector<std::array<int, 3>> tris;
    test::corner_triples(m, points, tris);
    const auto s = make_scene(400, 400, {0, 0, 3});
    std::size_t facing = 0;
    for (std::size_t f = 0; f < tris.size(); ++f)
        if ((points[tris[f][0]] + points[tris[f][1]] + points[tris[f][2]])[2] >
            (points[tris[facing][0]] + points[tris[facing][1]] + points[tris[facing][2]])[2])
            facing = f;
    const auto t = tris[facing];
    int mid[3];
    for (int k = 0; k < 3; ++k) {
        points.push_back((0.5 * (points[t[k]] + points[t[(k + 1) % 3]])).normalized());
        mid[k] = static_cast<int>(points.size() - 1);
    }
    tris[facing] = {t[0], mid[0], mid[2]};
    tris.push_back({t[1], mid[1], mid[0]});
    tris.push_back({t[2], mid[2], mid[1]});
    tris.push_back({mid[0], mid[1], mid[2]});
    EXPECT_FALSE(test::check_conformity(points, tris, {.geometric_t_junctions = false}).ok());
    core::MeshBuffers b;
    for (const auto& p : points)
        for (int k = 0; k < 3; ++k) {
            b.positions.push_back(static_cast<float>(p[k]));
            b.normals.push_back(static_cast<float>(p[k]));
        }
    for (const auto& tri : tris)
        for (int v : tri) b.indices.push_back(static_cast<std::uint32_t>(v));
    const auto image = raster::render(b, s);
    // The icosahedron itself is 40 px inside the outline here; only the cracks are deeper.
    const auto e = test::mask_error(image, test::SphereOutline(s, core::unit_sphere()), kMagenta,
                                    0.52);
    EXPECT_GT(e.holes, 100u);
}

// The adaptive render against the uniform level that meets the same target (the level
// `--pixels` picks): at most 2/255 apart outside a one-pixel band around the true outline,
// for the geometric criterion everywhere and for the interior judged by its shading (1/255).
TEST(AdaptiveRender, MatchesTheUniformLevelOffTheSilhouette) {
    std::vector<scene::Scene> scenes = {make_scene(512, 512, {0, 0, 3}),
                                        make_scene(960, 540, {1.5, 1.0, 2.2}),
                                        make_scene(640, 480, {0.2, 0.1, 1.6}, {0.1, 0, 0}, 40)};
    for (auto s : shading_scenes()) scenes.push_back(s);
    // The benchmark's 1080p view (tests/bench/adaptive_bench.cpp): the one where meshes that
    // meet 0.5 px on their own differ by 3/255 a pixel or so inside the outline.
    const auto bench_1080p = make_scene(1920, 1080, {0, 0.3, 3});
    scenes.push_back(bench_1080p);
    const auto difference = [](const scene::Scene& s, const view::ViewTarget& target,
                               bool match_uniform = true) {
        const auto a = view::adaptive_sphere(s, {.target = target, .match_uniform = match_uniform});
        const view::SphereView v(s, core::unit_sphere());
        const auto adaptive = raster::render(sphere_buffers(a.mesh), s);
        const auto uniform = raster::render(sphere::uniform_for_pixels(v.screen_diameter()), s);
        return test::max_difference_off_outline(adaptive, uniform,
                                                test::SphereOutline(s, core::unit_sphere()), 1.0);
    };
    int worst_relaxed = 0;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        for (auto shading : {scene::Shading::phong, scene::Shading::blinn_phong}) {
            auto s = scenes[i];
            s.shading = shading;
            const std::string what = "scene " + std::to_string(i) + " " +
                                     std::string(scene::to_string(shading));
            EXPECT_LE(difference(s, {}), 2) << what << ", geometric";
            EXPECT_LE(difference(s, {.max_pixel_error = 0.5,
                                     .interior_pixel_error = {},
                                     .interior_shading_error = 1.0,
                                     .max_normal_angle_deg = {}}),
                      2)
                << what << ", shading 1/255";
            // Negative control: the same criterion with eight times the budget.
            worst_relaxed = std::max(worst_relaxed, difference(s, {.max_pixel_error = 0.5,
                                                                   .interior_pixel_error = {},
                                                                   .interior_shading_error = 8.0,
                                                                   .max_normal_angle_deg = {}}));
        }
    }
    EXPECT_GT(worst_relaxed, 2);
    // Negative control: without reproducing the uniform level along the outline (the
    // icosahedron refined until each face meets 0.5 px), the benchmark's view is 3/255 off,
    // at pixels 1.0 and 1.3 px inside the outline, under both criteria.
    EXPECT_GT(difference(bench_1080p, {}, false), 2);
    EXPECT_GT(difference(bench_1080p,
                         {.max_pixel_error = 0.5,
                          .interior_pixel_error = {},
                          .interior_shading_error = 1.0,
                          .max_normal_angle_deg = {}},
                         false),
              2);
    // Negative control: the bare icosahedron is far off the uniform level's image.
    const auto& s = scenes[0];
    const auto coarse = raster::render(sphere_buffers(shapes::icosahedron()), s);
    const auto uniform = raster::render(
        sphere::uniform_for_pixels(view::SphereView(s, core::unit_sphere()).screen_diameter()), s);
    EXPECT_GT(test::max_difference_off_outline(coarse, uniform,
                                               test::SphereOutline(s, core::unit_sphere()), 1.0),
              2);
}

// Along the outline the adaptive mesh is the uniform level `--pixels` picks, triangle for
// triangle, wherever that level meets the criterion itself: every triangle with a corner within
// 1.5 px of the true outline (SphereOutline at the corner's pixel, so within 2.2 px: inside the
// 3 px band) and its corners on screen is one of the uniform mesh's; where some uniform face
// there is over 0.5 px by SphereView's bound, the adaptive mesh is finer there, never coarser
// (no triangle larger than the uniform one its centroid falls in). For the benchmark's view
// and random cameras.
TEST(SphereView, GrazingBandHoldsTheUniformTriangles) {
    std::vector<scene::Scene> scenes = {make_scene(1920, 1080, {0, 0.3, 3}),
                                        make_scene(512, 512, {0, 0, 3})};
    std::mt19937 rng(5);
    for (int i = 0; i < 4; ++i) scenes.push_back(random_scene(rng, 900));
    using Key = std::array<double, 9>;
    const auto key_of = [](const metrics::Triangle& t) {
        std::array<std::array<double, 3>, 3> c;
        for (int k = 0; k < 3; ++k) c[k] = {t[k][0], t[k][1], t[k][2]};
        std::sort(c.begin(), c.end());
        Key key;
        for (int k = 0; k < 9; ++k) key[k] = c[k / 3][k % 3];
        return key;
    };
    const auto area = [](const metrics::Triangle& t) {
        return 0.5 * OpenMesh::cross(t[1] - t[0], t[2] - t[0]).norm();
    };
    std::uint64_t checked = 0, finer = 0, outside_uniform_without_band = 0;
    int exact_scenes = 0;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const auto& s = scenes[i];
        const auto ref = view::uniform_reference(s, core::unit_sphere());
        if (!ref) continue;
        auto uniform_mesh = shapes::make_solid(ref->base);
        subdiv::subdivide(uniform_mesh, subdiv::Scheme::midpoint, ref->level,
                          subdiv::SphereProjection());
        const auto uniform = metrics::triangles_of(uniform_mesh);
        std::vector<Key> keys;
        for (const auto& t : uniform) keys.push_back(key_of(t));
        std::sort(keys.begin(), keys.end());
        const test::SphereOutline outline(s, core::unit_sphere());
        const glm::dmat4 clip = scene::projection_matrix(s) * scene::view_matrix(s.camera);
        const auto near_outline = [&](const metrics::Triangle& t) {
            bool near = false;
            for (const auto& p : t) {
                const glm::dvec4 c = clip * glm::dvec4(p[0], p[1], p[2], 1.0);
                if (!(c.w > 0.0)) return false;
                const double x = (c.x / c.w + 1.0) * 0.5 * s.image.width;
                const double y = (1.0 - c.y / c.w) * 0.5 * s.image.height;
                if (x < 0 || y < 0 || x >= s.image.width || y >= s.image.height) return false;
                if (std::abs(outline.at(int(x), int(y))) <= 1.5) near = true;
            }
            return near;
        };
        const view::SphereView v(s, core::unit_sphere());
        bool uniform_meets = true;
        for (const auto& t : uniform)
            if (v.facing(t) && near_outline(t) && v.pixel_error(t) > 0.5) uniform_meets = false;
        exact_scenes += uniform_meets;
        // The uniform triangle whose spherical patch holds direction `u`.
        const auto holder = [&](const OpenMesh::Vec3d& u) -> const metrics::Triangle* {
            for (const auto& t : uniform) {
                bool inside = true;
                for (int k = 0; k < 3 && inside; ++k)
                    inside = OpenMesh::dot(OpenMesh::cross(t[k], t[(k + 1) % 3]), u) >= 0.0;
                if (inside) return &t;
            }
            return nullptr;
        };
        for (bool band : {true, false}) {
            const auto a = view::adaptive_sphere(s, {.match_uniform = band});
            for (const auto& t : metrics::triangles_of(a.mesh)) {
                if (!v.facing(t) || !near_outline(t)) continue;
                const bool found = std::binary_search(keys.begin(), keys.end(), key_of(t));
                if (!band) {
                    outside_uniform_without_band += !found;
                    continue;
                }
                ++checked;
                if (found) continue;
                EXPECT_FALSE(uniform_meets) << "scene " << i << ": not a uniform triangle";
                ++finer;
                const auto* u = holder((t[0] + t[1] + t[2]).normalized());
                ASSERT_NE(u, nullptr);
                EXPECT_LE(area(t), 1.0001 * area(*u)) << "scene " << i << ": coarser";
            }
        }
    }
    RecordProperty("finer_than_uniform", std::to_string(finer));
    EXPECT_GT(checked, 1000u);
    EXPECT_GE(exact_scenes, 2);
    // Negative control: the icosahedron refined face by face is not the uniform mesh there.
    EXPECT_GT(outside_uniform_without_band, 100u);
}

TEST(SphereView, RejectsBadInput) {
    const auto s = make_scene(64, 64, {0, 0, 3});
    EXPECT_THROW(view::SphereView(s, core::unit_sphere(),
                                  {.max_pixel_error = 0.0,
                                   .interior_pixel_error = {},
                                   .interior_shading_error = {},
                                   .max_normal_angle_deg = {}}),
                 core::InvalidInput);
    EXPECT_THROW(view::SphereView(s, core::unit_sphere(),
                                  {.max_pixel_error = std::nan(""),
                                   .interior_pixel_error = {},
                                   .interior_shading_error = {},
                                   .max_normal_angle_deg = {}}),
                 core::InvalidInput);
    EXPECT_THROW(view::SphereView(s, {{0, 0, 0}, -1.0}), core::InvalidInput);
    EXPECT_THROW(view::SphereView(s, core::unit_sphere(),
                                  {.max_pixel_error = 0.5,
                                   .interior_pixel_error = {},
                                   .interior_shading_error = -1.0,
                                   .max_normal_angle_deg = {}}),
                 core::InvalidInput);
    EXPECT_THROW(view::SphereView(s, core::unit_sphere(),
                                  {.max_pixel_error = 0.5,
                                   .interior_pixel_error = {},
                                   .interior_shading_error = {},
                                   .max_normal_angle_deg = -3.0}),
                 core::InvalidInput);
    auto squashed = s;
    squashed.model_matrix[1][1] = 0.5;
    try {
        view::SphereView v(squashed, core::unit_sphere());
        ADD_FAILURE() << "a non-uniform scale was accepted";
    } catch (const core::InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("not a similarity"), std::string::npos) << e.what();
    }
    // A similarity is fine: scaling by 2 and moving the sphere makes the same picture as a
    // sphere of radius 2 there.
    auto moved = s;
    moved.camera.eye = {1, 0, 6};
    moved.camera.target = {1, 0, 0};
    moved.model_matrix = glm::dmat4(2.0);
    moved.model_matrix[3] = glm::dvec4(1, 0, 0, 1);
    const view::SphereView a(moved, core::unit_sphere());
    const view::SphereView b(make_scene(64, 64, {0, 0, 3}), core::unit_sphere());
    EXPECT_NEAR(a.screen_diameter(), b.screen_diameter(), 1e-9);
}

// The shading criterion: with a normal-spread target, the interior is refined too.
TEST(SphereView, NormalSpreadTargetRefinesTheInterior) {
    const auto s = make_scene(512, 512, {0, 0, 3});
    const auto plain = view::adaptive_sphere(s);
    const auto shaded = view::adaptive_sphere(s, {.target = {.max_pixel_error = 0.5,
                                                             .interior_pixel_error = {},
                                                             .interior_shading_error = {},
                                                             .max_normal_angle_deg = 4.0}});
    EXPECT_GT(shaded.mesh.n_faces(), plain.mesh.n_faces());
    EXPECT_LE(shaded.error.worst_normal_spread_deg, 4.0);
    EXPECT_GT(plain.error.worst_normal_spread_deg, 4.0);
    expect_conforming(shaded.mesh, "shaded");
}


// SphereView::shading_error against the shading difference computed exactly (the ray's hit on
// the true sphere, both points lit by the scene's own lighting program) at points over every
// visible face off the silhouette, for uniform levels and adaptive meshes: never exceeded
// (first order: 2 % slack), and not vacuous (somewhere within a factor 4 of the truth).
TEST(SphereView, ShadingBoundHoldsAndIsTight) {
    double worst_ratio = 0.0;
    std::uint64_t faces_checked = 0;
    for (const auto& s : shading_scenes()) {
        const view::SphereView v(s, core::unit_sphere());
        ASSERT_TRUE(v.shading_bound_applies());
        const auto lit = lighting::prepare_lighting(s, s.material);
        std::vector<core::TriMesh> meshes;
        for (int level : {1, 2, 3}) {
            auto m = shapes::icosahedron();
            subdiv::subdivide(m, subdiv::Scheme::midpoint, level, subdiv::SphereProjection());
            meshes.push_back(std::move(m));
        }
        meshes.push_back(view::adaptive_sphere(s, {.target = {.max_pixel_error = 0.5,
                                                              .interior_pixel_error = {},
                                                              .interior_shading_error = 1.0,
                                                              .max_normal_angle_deg = {}}})
                             .mesh);
        for (const auto& m : meshes)
            for (const auto& t : metrics::triangles_of(m)) {
                if (!v.visible(t) || v.on_silhouette(t)) continue;
                const auto bound = v.shading_error(t);
                if (!bound || !(*bound > 1e-3)) continue;
                double actual = 0.0;
                constexpr int n = 8;
                for (int i = 0; i <= n; ++i)
                    for (int j = 0; i + j <= n; ++j) {
                        const double a = double(i) / n, b = double(j) / n;
                        actual = std::max(
                            actual,
                            shading_difference(lit, s, a * t[0] + b * t[1] + (1 - a - b) * t[2]));
                    }
                ++faces_checked;
                EXPECT_LE(actual, 1.02 * *bound) << "face " << t[0] << ", " << t[1] << ", " << t[2];
                worst_ratio = std::max(worst_ratio, actual / *bound);
            }
    }
    RecordProperty("tightest_actual_over_bound", std::to_string(worst_ratio));
    EXPECT_GT(faces_checked, 500u);
    // Negative control: a bound four times smaller would be exceeded.
    EXPECT_GT(worst_ratio, 0.25);

    // Where the bound does not hold, there is none: Gouraud, a spot light, screen-linear
    // interpolation.
    auto s = make_scene(256, 256, {0, 0, 3});
    s.shading = scene::Shading::gouraud;
    EXPECT_FALSE(view::SphereView(s, core::unit_sphere()).shading_bound_applies());
    s.shading = scene::Shading::phong;
    s.lights[0].spot_cutoff = 30;
    EXPECT_FALSE(view::SphereView(s, core::unit_sphere()).shading_bound_applies());
    s.lights[0].spot_cutoff = 180;
    s.interpolation = scene::Interpolation::linear;
    EXPECT_FALSE(view::SphereView(s, core::unit_sphere()).shading_bound_applies());
}
