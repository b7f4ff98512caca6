// The scene reader against docs/SCENE_FORMAT.md: defaults, frames, and errors that name the key.

#include "subdivkit/scene/scene.h"

#include "subdivkit/core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

namespace subdivkit {
namespace {

std::string error_of(const std::string& json) {
    try {
        (void)scene::parse_scene(json);
    } catch (const core::InvalidInput& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(ParseScene, EmptyObjectGivesTheFormatsDefaults) {
    const auto s = scene::parse_scene("{}");
    EXPECT_EQ(s.image.width, 512);
    EXPECT_EQ(s.image.height, 512);
    EXPECT_EQ(s.image.background, glm::dvec3(0.0));
    EXPECT_EQ(s.camera.eye, glm::dvec3(0, 0, 3));
    EXPECT_EQ(s.camera.up, glm::dvec3(0, 1, 0));
    EXPECT_EQ(s.camera.fovy, 45.0);
    EXPECT_FALSE(s.camera.aspect.has_value());
    EXPECT_EQ(s.camera.near, 0.1);
    EXPECT_EQ(s.camera.far, 100.0);
    EXPECT_EQ(s.shading, scene::Shading::phong);
    EXPECT_EQ(scene::specular_model(s), scene::SpecularModel::reflect);
    EXPECT_FALSE(s.specular_gate);
    EXPECT_TRUE(s.local_viewer);
    EXPECT_TRUE(s.attenuate_ambient);
    EXPECT_EQ(s.interpolation, scene::Interpolation::perspective);
    EXPECT_EQ(s.cull, scene::Cull::back);
    EXPECT_FALSE(s.two_sided);
    EXPECT_EQ(s.model_matrix, glm::dmat4(1.0));
    EXPECT_EQ(s.material.ka, glm::dvec3(0.1));
    EXPECT_EQ(s.material.kd, glm::dvec3(0.8));
    EXPECT_EQ(s.material.ks, glm::dvec3(0.5));
    EXPECT_EQ(s.material.shininess, 32.0);
    EXPECT_FALSE(s.back_material.has_value());
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.lights[0].position, glm::dvec4(1, 2, 3, 1));
    EXPECT_EQ(s.lights[0].ambient, glm::dvec3(0.0));
    EXPECT_EQ(s.lights[0].diffuse, glm::dvec3(1.0));
    EXPECT_EQ(s.lights[0].attenuation, glm::dvec3(1, 0, 0));
    EXPECT_EQ(s.lights[0].spot_direction, glm::dvec3(0, 0, -1));
    EXPECT_EQ(s.lights[0].spot_cutoff, 180.0);
    EXPECT_EQ(s.ssaa, 1);
    EXPECT_FALSE(s.wireframe);
    EXPECT_TRUE(s.fill);
}

TEST(ParseScene, TheFormatsOwnExampleParses) {
    // The block at the top of SCENE_FORMAT.md, verbatim.
    const auto s = scene::parse_scene(R"({
  "image":  {"width": 512, "height": 512, "background": [0, 0, 0]},
  "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0],
             "fovy": 45, "aspect": null, "near": 0.1, "far": 100},
  "shading": "phong",
  "specular": "reflect",
  "specular_gate": false,
  "local_viewer": true,
  "attenuate_ambient": true,
  "interpolation": "perspective",
  "cull": "back",
  "two_sided": false,
  "global_ambient": [0, 0, 0],
  "model_matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],
  "material":      {"ka": [0.1, 0.1, 0.1], "kd": [0.8, 0.8, 0.8], "ks": [0.5, 0.5, 0.5], "shininess": 32, "ke": [0, 0, 0]},
  "back_material": null,
  "lights": [
    {"position": [1, 2, 3, 1], "ambient": [0, 0, 0], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
     "attenuation": [1, 0, 0], "spot_direction": [0, 0, -1], "spot_cutoff": 180, "spot_exponent": 0}
  ]
})");
    EXPECT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.specular, scene::SpecularModel::reflect);
}

TEST(ParseScene, SpecularDefaultsToHalfwayUnlessPhong) {
    EXPECT_EQ(scene::specular_model(scene::parse_scene(R"({"shading": "gouraud"})")),
              scene::SpecularModel::halfway);
    EXPECT_EQ(scene::specular_model(scene::parse_scene(R"({"shading": "flat"})")),
              scene::SpecularModel::halfway);
    EXPECT_EQ(scene::specular_model(scene::parse_scene(R"({"shading": "blinn-phong"})")),
              scene::SpecularModel::halfway);
    EXPECT_EQ(scene::specular_model(scene::parse_scene(R"({"shading": "phong"})")),
              scene::SpecularModel::reflect);
    EXPECT_EQ(
        scene::specular_model(scene::parse_scene(R"({"shading": "phong", "specular": "halfway"})")),
        scene::SpecularModel::halfway);
}

TEST(ParseScene, ModelMatrixIsColumnMajorAsInGltf) {
    // A translation by (5, 6, 7) is the last four numbers in column-major order.
    const auto s = scene::parse_scene(R"({"model_matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 5,6,7,1]})");
    const glm::dvec4 p = s.model_matrix * glm::dvec4(1, 1, 1, 1);
    EXPECT_EQ(p, glm::dvec4(6, 7, 8, 1));
}

TEST(ParseScene, MissingLightsKeepTheDefaultLightAndEmptyListMeansNone) {
    EXPECT_EQ(scene::parse_scene("{}").lights.size(), 1u);
    EXPECT_EQ(scene::parse_scene(R"({"lights": []})").lights.size(), 0u);
}

TEST(ParseScene, KeysPresentOverrideTheBaseScene) {
    scene::Scene base;
    base.material.kd = {0.1, 0.2, 0.3};
    base.camera.eye = {0, 0, 9};
    const auto s = scene::parse_scene(R"({"material": {"ks": [0, 0, 0]}})", base);
    EXPECT_EQ(s.material.kd, glm::dvec3(0.1, 0.2, 0.3));
    EXPECT_EQ(s.material.ks, glm::dvec3(0.0));
    EXPECT_EQ(s.camera.eye, glm::dvec3(0, 0, 9));
}

TEST(ParseScene, ErrorsNameTheKeyPath) {
    EXPECT_EQ(
        error_of(
            R"({"lights": [{"position": [0,0,1,1]}, {"position": [0,0,1,1], "spot_cutoff": 95}]})"),
        "lights[1].spot_cutoff: 95 is outside [0, 90] or 180");
    EXPECT_NE(error_of(R"({"camera": {"fovy": 180}})").find("camera.fovy: 180"), std::string::npos);
    EXPECT_NE(error_of(R"({"image": {"width": 0}})").find("image.width"), std::string::npos);
    EXPECT_NE(error_of(R"({"image": {"width": 2.5}})").find("image.width: expected an integer"),
              std::string::npos);
    EXPECT_NE(
        error_of(R"({"material": {"kd": [1, 1]}})").find("material.kd: expected an array of 3"),
        std::string::npos);
    EXPECT_NE(error_of(R"({"shading": "toon"})").find("shading: \"toon\" is not one of"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"lights": [{"diffuse": [1,1,1]}]})")
                  .find("lights[0]: a light needs a \"position\""),
              std::string::npos);
    EXPECT_NE(error_of(R"({"lights": [{"position": [0,0,0,0]}]})").find("lights[0].position"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"lights": [{"position": [0,0,1,1], "attenuation": [0,0,0]}]})")
                  .find("lights[0].attenuation"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"camera": {"near": 1, "far": 0.5}})").find("camera.far"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"camera": {"up": [0, 0, 5]}})").find("camera.up"), std::string::npos);
}

TEST(ParseScene, UnknownKeysAreRejectedAtEveryLevel) {
    EXPECT_NE(error_of(R"({"shadng": "flat"})").find("shadng: unknown key"), std::string::npos);
    EXPECT_NE(error_of(R"({"camera": {"fov": 30}})").find("camera.fov: unknown key"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"material": {"kd": [1,1,1], "Kd": [1,1,1]}})")
                  .find("material.Kd: unknown key"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"lights": [{"position": [0,0,1,1], "colour": [1,1,1]}]})")
                  .find("lights[0].colour: unknown key"),
              std::string::npos);
}

TEST(ParseScene, NonFiniteNumbersAreRejected) {
    // nlohmann's parser stops at the overflowing literal itself and names it.
    EXPECT_NE(error_of(R"({"global_ambient": [0, 1e999, 0]})").find("1e999"), std::string::npos);
    EXPECT_NE(error_of(R"({"camera": {"fovy": -1e400}})").find("1e400"), std::string::npos);
}

TEST(ParseScene, MoreThanEightLightsAreRejected) {
    std::string lights;
    for (int i = 0; i < 9; ++i)
        lights += std::string(i ? "," : "") + R"({"position": [0, 0, 1, 1]})";
    EXPECT_EQ(error_of(R"({"lights": [)" + lights + "]}"),
              "lights: 9 lights, at most 8 are allowed");
    lights = R"({"position": [0, 0, 1, 1]})";
    for (int i = 1; i < 8; ++i) lights += R"(,{"position": [0, 0, 1, 1]})";
    EXPECT_EQ(scene::parse_scene(R"({"lights": [)" + lights + "]}").lights.size(), 8u);
}

TEST(ParseScene, MalformedJsonIsAnInvalidInput) {
    EXPECT_NE(error_of(R"({"shading": )").find("malformed"), std::string::npos);
    EXPECT_NE(error_of("[1, 2]").find("expected an object"), std::string::npos);
}

TEST(CameraMatrices, FollowOpenGLConventions) {
    scene::Scene s;
    s.image.width = 200;
    s.image.height = 100;
    EXPECT_DOUBLE_EQ(scene::aspect_ratio(s), 2.0);
    // The target projects to the centre of the image, at the depth between near and far.
    const glm::dvec4 c = scene::model_view_projection(s) * glm::dvec4(0, 0, 0, 1);
    EXPECT_NEAR(c.x / c.w, 0.0, 1e-15);
    EXPECT_NEAR(c.y / c.w, 0.0, 1e-15);
    // A point on the near plane maps to NDC z = −1, one on the far plane to +1 (OpenGL).
    const glm::dvec4 n = scene::model_view_projection(s) * glm::dvec4(0, 0, 3 - 0.1, 1);
    const glm::dvec4 f = scene::model_view_projection(s) * glm::dvec4(0, 0, 3 - 100, 1);
    EXPECT_NEAR(n.z / n.w, -1.0, 1e-12);
    EXPECT_NEAR(f.z / f.w, 1.0, 1e-12);
    // The top of the vertical field of view maps to y_ndc = 1: tan(22.5°) at distance 3.
    const double top = 3.0 * std::tan(glm::radians(22.5));
    const glm::dvec4 t = scene::model_view_projection(s) * glm::dvec4(0, top, 0, 1);
    EXPECT_NEAR(t.y / t.w, 1.0, 1e-12);
}

class ExampleScene : public testing::TestWithParam<std::string> {};

TEST_P(ExampleScene, Parses) {
    const char* root = std::getenv("SUBDIVKIT_SOURCE_DIR");
    ASSERT_NE(root, nullptr);
    const auto path = std::filesystem::path(root) / "data" / "scenes" / GetParam();
    EXPECT_NO_THROW((void)scene::read_scene(path)) << path;
}

INSTANTIATE_TEST_SUITE_P(DataScenes, ExampleScene,
                         testing::Values("lecture_point_light.json", "white_point_light.json",
                                         "directional.json", "spotlight.json",
                                         "several_lights.json", "two_sided_open.json",
                                         "wireframe.json"));

TEST(ReadScene, AMissingFileIsAnIOErrorNamingIt) {
    try {
        (void)scene::read_scene("/nonexistent/scene.json");
        FAIL();
    } catch (const core::IOError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.json"), std::string::npos);
    }
}

}  // namespace
}  // namespace subdivkit
