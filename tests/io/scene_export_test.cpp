// Scene export (render::export_gltf / io::write_gltf_scene): the glTF holds a node per object
// with its mesh, material and model matrix, the camera and KHR_lights_punctual lights as the
// format maps them, and our reader renders it back to the scene's own image. The files go to
// SUBDIVKIT_GLTF_OUT, which the Khronos validator checks (ctest gltf_validate).

#include "subdivkit/render/scene_export.h"
#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/io/gltf_scene.h"
#include "subdivkit/render/scene_render.h"
#include "subdivkit/scene/scene.h"

#include "support/test_dirs.h"
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <utility>

#ifndef SUBDIVKIT_GLTF_OUT
#error "SUBDIVKIT_GLTF_OUT must name the folder the validator checks"
#endif

namespace fs = std::filesystem;
using namespace subdivkit;

namespace {

fs::path out_dir() {
    const fs::path d = fs::path(SUBDIVKIT_GLTF_OUT) / "scene_export";
    fs::create_directories(d);
    return d;
}

struct Diff {
    int max = 0;             // largest channel difference, 8-bit levels
    std::size_t pixels = 0;  // pixels with any channel differing
};

Diff compare(const raster::Image& a, const raster::Image& b) {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    Diff d;
    for (std::size_t p = 0; p + 2 < std::min(a.rgb.size(), b.rgb.size()); p += 3) {
        int m = 0;
        for (std::size_t k = 0; k < 3; ++k)
            m = std::max(m, std::abs(int{a.rgb[p + k]} - int{b.rgb[p + k]}));
        d.max = std::max(d.max, m);
        d.pixels += m > 0 ? 1 : 0;
    }
    std::printf("  measured: worst channel %d levels, %zu of %d pixels differ\n", d.max, d.pixels,
                a.width * a.height);
    return d;
}

scene::SceneObject object(decltype(scene::SceneObject::geometry) g, std::string key) {
    scene::SceneObject o;
    o.geometry = std::move(g);
    o.key_path = std::move(key);
    return o;
}

scene::Scene small(scene::Scene s, int w, int h) {
    s.image.width = w;
    s.image.height = h;
    s.ssaa = 1;
    return s;
}

// Exported and rendered back. Measured: byte-identical on every scene below, rotations and
// shears included (the node matrices and camera frame survive in doubles); the limits allow
// one level in a handful of pixels for float rounding a different build could bring.
struct RoundTrip {
    raster::Image direct, back;
    scene::Scene read;
};

RoundTrip round_trip(const scene::Scene& s, const fs::path& path,
                     const core::MeshBuffers* model = nullptr) {
    RoundTrip r;
    r.direct = render::render_scene(s, model);
    render::export_gltf(path, s, model);
    r.read = io::read_gltf_scene(path);
    r.back = render::render_scene(r.read);
    return r;
}

TEST(SceneExport, ExampleScenesRenderBackToTheSameImage) {
    for (const char* name : {"shadow_floor", "mirror_spheres", "schemes_spotlight"}) {
        const auto s = small(scene::read_scene(test::source_dir() / "data/scenes/objects" /
                                               (std::string(name) + ".json")),
                             96, 64);
        for (const auto method : {scene::Method::raytrace, scene::Method::raster}) {
            auto m = s;
            m.method = method;
            const auto r = round_trip(m,
                                      out_dir() / (std::string(name) + "_" +
                                                   std::string(scene::to_string(method)) + ".glb"));
            ASSERT_EQ(r.read.objects.size(), s.objects.size());
            EXPECT_EQ(r.read.method, method);
            const Diff d = compare(r.direct, r.back);
            EXPECT_EQ(d.max, 0) << name << ": identity node matrices, the same floats";
        }
    }
}

scene::Scene transformed_scene() {
    scene::Scene s;
    s.image = {80, 60, {0.1, 0.1, 0.2}};
    s.camera.eye = {1.0, 2.0, 6.0};
    s.camera.target = {0.0, 0.3, 0.0};
    s.camera.fovy = 38.0;
    s.camera.aspect = 1.5;
    s.method = scene::Method::raytrace;
    s.shading = scene::Shading::blinn_phong;
    s.global_ambient = {0.05, 0.05, 0.05};
    s.model_matrix = glm::rotate(glm::dmat4(1.0), 0.3, glm::dvec3(0, 1, 0));
    scene::Light point;
    point.position = {2.0, 4.0, 3.0, 1.0};
    point.attenuation = {1.0, 0.1, 0.02};
    point.ambient = {0.2, 0.2, 0.2};
    scene::Light spot;
    spot.position = {-2.0, 5.0, 2.0, 2.0};  // w = 2: the light is at (-1, 2.5, 1)
    spot.spot_direction = {0.2, -1.0, -0.3};
    spot.spot_cutoff = 30.0;
    spot.spot_exponent = 2.0;
    spot.diffuse = spot.specular = {0.6, 0.5, 0.4};
    scene::Light sun;
    sun.position = {-1.0, 1.0, 2.0, 0.0};
    sun.diffuse = {0.3, 0.3, 0.3};
    sun.specular = {0.1, 0.1, 0.1};
    s.lights = {point, spot, sun};
    scene::SceneObject ball;
    ball.geometry = scene::SphereGeometry{.level = 3, .center = {0.5, 0.0, 0.0}, .radius = 0.8};
    ball.model_matrix = glm::scale(glm::translate(glm::dmat4(1.0), {-0.6, 0.2, 0.0}),
                                   {1.0, 1.3, 1.0});
    ball.material.kd = {0.8, 0.3, 0.2};
    ball.material.kr = {0.3, 0.3, 0.3};
    ball.key_path = "objects[0]";
    scene::SceneObject sheared;  // not a T·R·S: baked into the vertices
    sheared.geometry = scene::BoxGeometry{.min = {0.8, -1.0, -0.5}, .max = {1.6, 0.0, 0.5}};
    sheared.model_matrix = glm::dmat4(1.0);
    sheared.model_matrix[1][0] = 0.4;  // x += 0.4 y
    sheared.material.kd = {0.2, 0.7, 0.3};
    sheared.back_material = scene::Material{.kd = {0.9, 0.9, 0.1}};
    sheared.key_path = "objects[1]";
    scene::SceneObject floor;
    floor.geometry = scene::QuadGeometry{{glm::dvec3(-4, -1, 4), glm::dvec3(4, -1, 4),
                                          glm::dvec3(4, -1, -4), glm::dvec3(-4, -1, -4)}};
    floor.subdivisions = 4;
    floor.material.ks = {0.0, 0.0, 0.0};
    floor.key_path = "objects[2]";
    s.objects = {ball, sheared, floor};
    return s;
}

TEST(SceneExport, TransformsLightsAndCameraSurviveTheRoundTrip) {
    const auto s = transformed_scene();
    const auto r = round_trip(s, out_dir() / "transformed.gltf");
    const Diff d = compare(r.direct, r.back);
    EXPECT_LE(d.max, 1);
    EXPECT_LE(d.pixels, 5u);
    ASSERT_EQ(r.read.lights.size(), 3u);
    EXPECT_EQ(r.read.lights[1].spot_exponent, 2.0);
    EXPECT_EQ(r.read.lights[0].attenuation, s.lights[0].attenuation);
    EXPECT_EQ(r.read.shading, scene::Shading::blinn_phong);
    EXPECT_EQ(r.read.camera.aspect, 1.5);
    ASSERT_TRUE(r.read.objects[1].back_material.has_value());
    EXPECT_EQ(r.read.objects[1].back_material->kd, s.objects[1].back_material->kd);

    // Negative control: the same file with one node moved by 0.05 renders visibly differently,
    // so the comparison above can fail.
    auto moved = r.read;
    moved.objects[0].model_matrix = glm::translate(glm::dmat4(1.0), {0.05, 0.0, 0.0}) *
                                    moved.objects[0].model_matrix;
    const Diff control = compare(r.direct, render::render_scene(moved));
    EXPECT_GT(control.pixels, 20u);
    EXPECT_GT(control.max, 20);
}

TEST(SceneExport, TheGltfHoldsWhatTheFormatMaps) {
    const auto s = transformed_scene();
    const fs::path path = out_dir() / "fields.gltf";
    const auto notes = render::export_gltf(path, s);
    std::ifstream in(path);
    const auto doc = nlohmann::json::parse(in);
    constexpr double pi = std::numbers::pi;
    // A node per object, the camera, a node per light.
    ASSERT_EQ(doc.at("nodes").size(), 3u + 1u + 3u);
    ASSERT_EQ(doc.at("meshes").size(), 3u);
    ASSERT_EQ(doc.at("materials").size(), 3u);
    const auto& used = doc.at("extensionsUsed");
    for (const char* e : {"KHR_lights_punctual", "KHR_materials_specular", "KHR_materials_ior"})
        EXPECT_NE(std::find(used.begin(), used.end(), e), used.end()) << e;
    // The ball's node matrix is the scene's model matrix times the object's.
    const glm::dmat4 m = s.model_matrix * s.objects[0].model_matrix;
    const auto& n0 = doc.at("nodes").at(0);
    for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k)
            EXPECT_NEAR(n0.at("matrix").at(c * 4 + k).get<double>(), m[c][k], 1e-15);
    EXPECT_FALSE(doc.at("nodes").at(1).contains("matrix")) << "the shear is baked";
    // The camera.
    const auto& cam = doc.at("cameras").at(0).at("perspective");
    EXPECT_NEAR(cam.at("yfov").get<double>(), 38.0 * pi / 180.0, 1e-15);
    EXPECT_EQ(cam.at("aspectRatio").get<double>(), 1.5);
    const auto& cn = doc.at("nodes").at(3).at("matrix");
    EXPECT_NEAR(cn.at(12).get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(cn.at(14).get<double>(), 6.0, 1e-12);
    // Lights: π · diffuse (a viewer's Lambert is kd/π), the attenuation at d0 for the point
    // light, the spot's cone, the sun's direction (−Z of its node towards the scene).
    const auto& lights = doc.at("extensions").at("KHR_lights_punctual").at("lights");
    ASSERT_EQ(lights.size(), 3u);
    EXPECT_EQ(lights.at(0).at("type"), "point");
    EXPECT_EQ(lights.at(1).at("type"), "spot");
    EXPECT_EQ(lights.at(2).at("type"), "directional");
    EXPECT_NEAR(lights.at(2).at("intensity").get<double>(), pi * 0.3, 1e-12);
    EXPECT_NEAR(lights.at(1).at("spot").at("outerConeAngle").get<double>(), pi / 6, 1e-12);
    EXPECT_NEAR(lights.at(1).at("color").at(0).get<double>(), 1.0, 1e-15);
    EXPECT_NEAR(lights.at(1).at("color").at(2).get<double>(), 0.4 / 0.6, 1e-15);
    const auto& sun = doc.at("nodes").at(6).at("matrix");
    const glm::dvec3 towards = glm::normalize(glm::dvec3(-1.0, 1.0, 2.0));
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(sun.at(8 + k).get<double>(), towards[k], 1e-12);  // +Z column
    const auto& spot_node = doc.at("nodes").at(5).at("matrix");
    EXPECT_NEAR(spot_node.at(12).get<double>(), -1.0, 1e-15);
    EXPECT_NEAR(spot_node.at(13).get<double>(), 2.5, 1e-15);
    // The notes name what glTF approximates.
    const auto has = [&](const std::string& what) {
        return std::any_of(notes.begin(), notes.end(),
                           [&](const std::string& n) { return n.find(what) != std::string::npos; });
    };
    EXPECT_TRUE(has("lights[0]: attenuation"));
    EXPECT_TRUE(has("lights[1]: spot_exponent"));
    EXPECT_TRUE(has("lights[2]: its specular colour"));
    EXPECT_TRUE(has("objects[1]: its model matrix is not"));
    EXPECT_TRUE(has("objects[0]: kr"));
    EXPECT_FALSE(has("objects[2]"));
}

TEST(SceneExport, ACommandLineMeshIsOneMoreObject) {
    scene::Scene s;
    s.image = {64, 64, {0, 0, 0}};
    s.model_matrix = glm::rotate(glm::dmat4(1.0), 0.5, glm::dvec3(1, 0, 0));
    s.material.kd = {0.2, 0.3, 0.9};
    // The mesh: a sphere written and read as glTF (what `render MODEL` gets).
    scene::Scene one;
    one.objects.push_back(object(scene::SphereGeometry{.level = 2}, "objects[0]"));
    render::export_gltf(out_dir() / "model_source.glb", one);
    const auto model = io::read_gltf(out_dir() / "model_source.glb");
    const auto r = round_trip(s, out_dir() / "with_model.glb", &model);
    ASSERT_EQ(r.read.objects.size(), 1u);
    EXPECT_EQ(r.read.objects[0].material.kd, s.material.kd);
    const Diff d = compare(r.direct, r.back);
    EXPECT_LE(d.max, 1);
    EXPECT_LE(d.pixels, 5u);
}

TEST(SceneExport, BadInputThrowsAndWritesNothing) {
    const fs::path dir = out_dir() / "bad";
    fs::remove_all(dir);
    fs::create_directories(dir);
    scene::Scene s;
    EXPECT_THROW(render::export_gltf(dir / "none.glb", s),
                 core::InvalidInput);  // nothing to export
    s.objects.push_back(object(scene::SphereGeometry{.level = 1}, "objects[0]"));
    EXPECT_THROW(render::export_gltf(dir / "scene.obj", s), core::InvalidInput);
    s.objects.push_back(object(scene::MeshGeometry{dir / "missing.glb", nullptr}, "objects[1]"));
    try {
        render::export_gltf(dir / "scene.glb", s);
        ADD_FAILURE() << "a missing mesh file must throw";
    } catch (const core::InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("objects[1].mesh"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
