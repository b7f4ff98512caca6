// Lights, camera and material from a glTF file (io::read_gltf_scene), and a scene file on top.

#include "subdivkit/io/gltf_scene.h"

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace subdivkit {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    auto dir = fs::temp_directory_path() /
               ("subdivkit_" + std::string(info->test_suite_name()) + "_" + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir / name;
}

core::MeshBuffers one_triangle() {
    core::MeshBuffers b;
    b.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    b.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    b.indices = {0, 1, 2};
    return b;
}

/// Writes a .gltf with write_gltf, then adds `extra` nodes (children of the scene) and the
/// document-level keys given.
fs::path gltf_with(const std::string& name, const nlohmann::json& nodes,
                   const nlohmann::json& top) {
    const auto path = temp_dir(name);
    io::write_gltf(path, one_triangle());
    nlohmann::json doc;
    std::ifstream(path) >> doc;
    for (const auto& n : nodes) {
        doc["scenes"][0]["nodes"].push_back(doc["nodes"].size());
        doc["nodes"].push_back(n);
    }
    for (const auto& [k, v] : top.items()) doc[k] = v;
    std::ofstream(path) << doc.dump();
    return path;
}

TEST(ReadGltfScene, PhongExtrasComeBackAsTheMaterial) {
    const auto path = temp_dir("m.glb");
    scene::Material m;
    m.kd = {0.25, 0.5, 0.75};
    m.ks = {0.1, 0.2, 0.3};
    m.shininess = 77;
    io::write_gltf(path, one_triangle(), {.material = m});
    const auto s = io::read_gltf_scene(path);
    EXPECT_EQ(s.material.kd, glm::dvec3(0.25, 0.5, 0.75));
    EXPECT_EQ(s.material.ks, glm::dvec3(0.1, 0.2, 0.3));
    EXPECT_EQ(s.material.shininess, 77.0);
    EXPECT_EQ(s.lights.size(), 1u);  // no lights in the file: the base's default light stays
}

TEST(ReadGltfScene, PunctualLightsAndCameraFollowTheirNodes) {
    // A point light translated to (1, 2, 3); a directional light rotated 90° about x, so its −Z
    // points along +y... and the light is towards −y; a spot at the origin pointing down −Z;
    // a camera at (0, 0, 5) looking down −Z.
    const double s2 = std::sqrt(0.5);
    const nlohmann::json nodes = {
        {{"translation", {1, 2, 3}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
        {{"rotation", {s2, 0, 0, s2}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}},
        {{"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}},
        {{"translation", {0, 0, 5}}, {"camera", 0}}};
    const nlohmann::json top = {
        {"extensionsUsed", {"KHR_lights_punctual"}},
        {"extensions",
         {{"KHR_lights_punctual",
           {{"lights",
             {{{"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 2}},
              {{"type", "directional"}},
              {{"type", "spot"}, {"spot", {{"outerConeAngle", M_PI / 6}}}}}}}}}},
        {"cameras",
         {{{"type", "perspective"},
           {"perspective", {{"yfov", M_PI / 4}, {"znear", 0.5}, {"zfar", 50}}}}}}};
    const auto s = io::read_gltf_scene(gltf_with("l.gltf", nodes, top));
    ASSERT_EQ(s.lights.size(), 3u);
    EXPECT_EQ(s.lights[0].position, glm::dvec4(1, 2, 3, 1));
    EXPECT_EQ(s.lights[0].diffuse, glm::dvec3(2, 1, 0.5));
    EXPECT_EQ(s.lights[0].attenuation, glm::dvec3(1, 0, 0));
    // Rotating −Z by 90° about +x gives +y; the direction towards the light is −y.
    EXPECT_NEAR(s.lights[1].position.x, 0, 1e-12);
    EXPECT_NEAR(s.lights[1].position.y, -1, 1e-12);
    EXPECT_NEAR(s.lights[1].position.z, 0, 1e-12);
    EXPECT_EQ(s.lights[1].position.w, 0.0);
    EXPECT_NEAR(s.lights[2].spot_cutoff, 30.0, 1e-12);
    EXPECT_EQ(s.lights[2].spot_direction, glm::dvec3(0, 0, -1));
    EXPECT_EQ(s.camera.eye, glm::dvec3(0, 0, 5));
    EXPECT_EQ(s.camera.target, glm::dvec3(0, 0, 4));
    EXPECT_NEAR(s.camera.fovy, 45.0, 1e-12);
    EXPECT_EQ(s.camera.near, 0.5);
    EXPECT_EQ(s.camera.far, 50.0);
    EXPECT_FALSE(s.camera.aspect.has_value());
}

TEST(ReadGltfScene, TheSceneFileOverridesWhatTheGltfSays) {
    const nlohmann::json nodes = {{{"translation", {0, 0, 7}}, {"camera", 0}}};
    const nlohmann::json top = {
        {"cameras", {{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}}}};
    const auto from_gltf = io::read_gltf_scene(gltf_with("c.gltf", nodes, top));
    EXPECT_EQ(from_gltf.camera.eye, glm::dvec3(0, 0, 7));
    const auto s = scene::parse_scene(R"({"camera": {"eye": [0, 1, 9]}})", from_gltf);
    EXPECT_EQ(s.camera.eye, glm::dvec3(0, 1, 9));
    EXPECT_NEAR(s.camera.fovy, glm::degrees(0.5), 1e-12);  // not in the scene file: the glTF's
}

TEST(ReadGltfScene, NodeTransformsComposeFromParentToChild) {
    // Parent: a matrix scaling by 2 and moving by (1, 0, 0); child (node 2): translated by
    // (0, 0, 3), holding the camera. World = parent · child, so by hand the eye is
    // (2·0 + 1, 0, 2·3) = (1, 0, 6), −Z stays −Z (normalized), +Y becomes (0, 2, 0).
    const nlohmann::json nodes = {
        {{"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 0, 0, 1}}, {"children", {2}}}};
    const nlohmann::json top = {
        {"cameras", {{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}}}};
    const auto path = gltf_with("t.gltf", nodes, top);
    nlohmann::json doc;
    std::ifstream(path) >> doc;
    doc["nodes"].push_back({{"translation", {0, 0, 3}}, {"camera", 0}});
    std::ofstream(path) << doc.dump();
    const auto s = io::read_gltf_scene(path);
    EXPECT_EQ(s.camera.eye, glm::dvec3(1, 0, 6));
    EXPECT_EQ(s.camera.target, glm::dvec3(1, 0, 5));
    EXPECT_EQ(s.camera.up, glm::dvec3(0, 2, 0));
}

TEST(ReadGltfScene, ANodeCycleIsAnIOError) {
    // Nodes 1 and 2 are each other's child: the one node walk must refuse, not recurse.
    const nlohmann::json nodes = {{{"children", {2}}}, {{"children", {1}}}};
    const auto path = gltf_with("cycle.gltf", nodes, nlohmann::json::object());
    try {
        (void)io::read_gltf_scene(path);
        FAIL() << "no error for a node cycle";
    } catch (const core::IOError& e) {
        EXPECT_NE(std::string(e.what()).find("cycle"), std::string::npos) << e.what();
    }
}

TEST(ReadGltfScene, AMissingFileIsAnIOError) {
    EXPECT_THROW((void)io::read_gltf_scene("/nonexistent/x.glb"), core::IOError);
}

}  // namespace
}  // namespace subdivkit
