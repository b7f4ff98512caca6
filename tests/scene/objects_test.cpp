// The Part 2 reader against docs/SCENE_FORMAT.md "Part 2": objects with exactly one geometry
// key, per-object materials whose missing keys come from the top level, kr in [0, 1],
// `method` and `raytrace`, and the keys this toolkit does not implement rejected by name.

#include "subdivkit/scene/scene.h"

#include "subdivkit/core/error.h"

#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "support/test_dirs.h"

#include <fstream>

namespace subdivkit {
namespace {

std::string part2_error_of(const std::string& json) {
    try {
        (void)scene::parse_scene(json);
    } catch (const core::InvalidInput& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(ParseObjects, APart1FileHasNoObjectsAndMethodRaster) {
    const auto s = scene::parse_scene("{}");
    EXPECT_TRUE(s.objects.empty());
    EXPECT_EQ(s.method, scene::Method::raster);
    EXPECT_TRUE(s.raytrace.shadows);
    EXPECT_EQ(s.raytrace.max_depth, 4);
    EXPECT_EQ(s.material.kr, glm::dvec3(0.0));
}

TEST(ParseObjects, TheFormatsPart2ExampleParsesWithoutRadiosity) {
    const auto s = scene::parse_scene(R"({
      "method": "raytrace",
      "objects": [
        {"sphere": {"scheme": "midpoint", "base": "icosahedron", "level": 4, "normals": "analytic",
                    "center": [0, 0, 0], "radius": 1},
         "material": {"kd": [0.8, 0.2, 0.2], "kr": [0, 0, 0]},
         "model_matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]},
        {"quad": [[-3, -1, 3], [3, -1, 3], [3, -1, -3], [-3, -1, -3]], "subdivisions": 8},
        {"box": {"min": [-2, -1, -2], "max": [2, 3, 2]}, "inward": true, "subdivisions": 8},
        {"mesh": "model.glb"}
      ],
      "raytrace": {"shadows": false, "max_depth": 2}})");
    ASSERT_EQ(s.objects.size(), 4u);
    EXPECT_EQ(s.method, scene::Method::raytrace);
    EXPECT_FALSE(s.raytrace.shadows);
    EXPECT_EQ(s.raytrace.max_depth, 2);
    EXPECT_TRUE(std::holds_alternative<scene::SphereGeometry>(s.objects[0].geometry));
    const auto& quad = std::get<scene::QuadGeometry>(s.objects[1].geometry);
    EXPECT_EQ(quad.corners[2], glm::dvec3(3, -1, -3));
    EXPECT_EQ(s.objects[1].subdivisions, 8);
    const auto& box = std::get<scene::BoxGeometry>(s.objects[2].geometry);
    EXPECT_TRUE(box.inward);
    EXPECT_EQ(box.max, glm::dvec3(2, 3, 2));
    EXPECT_EQ(std::get<scene::MeshGeometry>(s.objects[3].geometry).path, "model.glb");
    EXPECT_EQ(s.objects[2].key_path, "objects[2]");
}

TEST(ParseObjects, MissingMaterialKeysTakeTheTopLevelValues) {
    const auto s = scene::parse_scene(R"({
      "material": {"ka": [0.2, 0.2, 0.2], "shininess": 8, "kr": [0.1, 0.1, 0.1]},
      "objects": [{"sphere": {}, "material": {"kd": [1, 0, 0], "kr": [0.5, 0.25, 0]}},
                  {"quad": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]]}]})");
    const auto& a = s.objects[0].material;
    EXPECT_EQ(a.kd, glm::dvec3(1, 0, 0));
    EXPECT_EQ(a.ka, glm::dvec3(0.2));
    EXPECT_EQ(a.shininess, 8.0);
    EXPECT_EQ(a.ks, glm::dvec3(0.5));  // the format's default, through the top level
    EXPECT_EQ(a.kr, glm::dvec3(0.5, 0.25, 0));
    EXPECT_EQ(s.objects[1].material.kr, glm::dvec3(0.1));
    EXPECT_FALSE(s.objects[1].back_material.has_value());
}

TEST(ParseObjects, SphereDefaultsAreThoseOfTheFormatsExample) {
    const auto s = scene::parse_scene(R"({"objects": [{"sphere": {}}]})");
    const auto& g = std::get<scene::SphereGeometry>(s.objects[0].geometry);
    EXPECT_EQ(g.scheme, "midpoint");
    EXPECT_EQ(g.base, "icosahedron");
    EXPECT_EQ(g.level, 4);
    EXPECT_EQ(g.normals, "analytic");
    EXPECT_EQ(g.center, glm::dvec3(0.0));
    EXPECT_EQ(g.radius, 1.0);
}

TEST(ParseObjects, BadInputIsOneLineNamingTheKeyPath) {
    struct Case {
        const char* json;
        const char* message_start;
    };
    const Case cases[] = {
        {R"({"objects": [{"sphere": {}, "colour": 1}]})", "objects[0].colour: unknown key"},
        {R"({"objects": [{"sphere": {"levle": 2}}]})", "objects[0].sphere.levle: unknown key"},
        {R"({"objects": [{}]})",
         "objects[0]: an object needs exactly one of sphere, quad, box, mesh; it has 0"},
        {R"({"objects": [{"sphere": {}, "box": {}}]})", "objects[0]: an object needs exactly one"},
        {R"({"objects": [{"sphere": {}, "material": {"kr": [0, 1.5, 0]}}]})",
         "objects[0].material.kr: "},
        {R"({"material": {"kr": [-0.1, 0, 0]}})", "material.kr: "},
        {R"({"objects": [{"quad": [[0,0,0],[1,0,0],[2,0,0],[3,0,0]]}]})",
         "objects[0].quad: the four corners span no area"},
        {R"({"objects": [{"quad": [[0,0,0],[1,0,0],[1,1,0]]}]})",
         "objects[0].quad: expected four corners"},
        {R"({"objects": [{"box": {"min": [0,0,0], "max": [1,0,1]}}]})", "objects[0].box.max: "},
        {R"({"objects": [{"sphere": {}, "inward": true}]})", "objects[0].inward: only a box"},
        {R"({"objects": [{"sphere": {}, "subdivisions": 2}]})",
         "objects[0].subdivisions: only a quad or a box"},
        {R"({"objects": [{"quad": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]], "subdivisions": 0}]})",
         "objects[0].subdivisions: 0 is outside"},
        {R"({"objects": [{"sphere": {"radius": -1}}]})", "objects[0].sphere.radius: "},
        {R"({"objects": [{"sphere": {"level": -1}}]})", "objects[0].sphere.level: -1 is negative"},
        {R"({"objects": [{"mesh": 3}]})", "objects[0].mesh: expected a string"},
        {R"({"objects": [{"sphere": {}, "model_matrix": [0,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]})",
         "objects[0].model_matrix: its upper 3x3 is singular"},
        {R"({"objects": {"sphere": {}}})", "objects: expected an array"},
        {R"({"radiosity": {"tolerance": 0}})", "radiosity.tolerance: 0 must be finite and > 0"},
        {R"({"radiosity": {"rays": 0}})", "radiosity.rays: 0 is outside [1, 65536]"},
        {R"({"radiosity": {"max_iterations": 0}})", "radiosity.max_iterations: 0 must be"},
        {R"({"radiosity": {"tol": 1}})", "radiosity.tol: unknown key"},
        {R"({"radiosity": []})", "radiosity: expected an object"},
        {R"({"method": "radiosity", "wireframe": true})", "wireframe: the overlay is not defined"},
        {R"({"method": "pathtrace"})", "method: \"pathtrace\" is not one of raster, raytrace"},
        {R"({"raytrace": {"max_depth": 0}})", "raytrace.max_depth: 0 is outside [1, 64]"},
        {R"({"raytrace": {"shadow": true}})", "raytrace.shadow: unknown key"},
        {R"({"method": "raytrace", "shading": "gouraud"})",
         "shading: \"gouraud\" is not defined for method"},
        {R"({"method": "raytrace", "wireframe": true})",
         "wireframe: the overlay is drawn by the rasterizer"},
    };
    for (const auto& c : cases) {
        const std::string e = part2_error_of(c.json);
        EXPECT_EQ(e.rfind(c.message_start, 0), 0u) << c.json << "\n  gave: " << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
}

TEST(ParseObjects, RadiosityKeysAreRead) {
    const auto s = scene::parse_scene(
        R"({"method": "radiosity", "radiosity": {"tolerance": 1e-3, "max_iterations": 7, "rays": 64}})");
    EXPECT_EQ(s.method, scene::Method::radiosity);
    EXPECT_EQ(s.radiosity.tolerance, 1e-3);
    EXPECT_EQ(s.radiosity.max_iterations, 7);
    EXPECT_EQ(s.radiosity.rays, 64);
    const auto d = scene::parse_scene("{}");  // the format's defaults
    EXPECT_EQ(d.radiosity.tolerance, 1e-4);
    EXPECT_EQ(d.radiosity.max_iterations, 100000);
}

TEST(ReadScene, MeshPathsAreRelativeToTheSceneFile) {
    const auto dir = test::fresh_test_dir("objects_test");
    const auto path = dir / "scene.json";
    std::ofstream(path) << R"({"objects": [{"mesh": "meshes/a.glb"}, {"mesh": "/abs/b.glb"}]})";
    const auto s = scene::read_scene(path);
    EXPECT_EQ(std::get<scene::MeshGeometry>(s.objects[0].geometry).path, dir / "meshes/a.glb");
    EXPECT_EQ(std::get<scene::MeshGeometry>(s.objects[1].geometry).path, "/abs/b.glb");
}

}  // namespace
}  // namespace subdivkit
