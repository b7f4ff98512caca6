// Scene assembly against the geometry SCENE_FORMAT.md Part 2 describes: where a sphere's
// vertices lie after placement and both model matrices (in the stated order), box normals
// outward or inward, quad grids, and errors naming the object's key path.

#include "subdivkit/assembly/assembly.h"

#include "subdivkit/core/error.h"
#include "subdivkit/scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <glm/glm.hpp>

namespace subdivkit {
namespace {

glm::dvec3 vertex(const core::MeshBuffers& m, std::size_t i) {
    return {m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]};
}
glm::dvec3 normal(const core::MeshBuffers& m, std::size_t i) {
    return {m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]};
}

std::string error_of(const std::string& json) {
    try {
        (void)assembly::assemble(scene::parse_scene(json));
    } catch (const core::InvalidInput& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(Assembly, SphereIsPlacedThenObjectMatrixThenSceneMatrix) {
    // placement: centre (1, 0, 0), radius 0.5; object matrix: scale 2; scene matrix: translate
    // (0, 3, 0). In the stated order, 2·(0.5·p + (1, 0, 0)) + (0, 3, 0): centre (2, 3, 0),
    // radius 1. Placement after the object matrix would give 0.5·(2·p) + (1, 0, 0) + (0, 3, 0):
    // the same radius but centre (1, 3, 0), so the centre tells the orders apart.
    const auto s = scene::parse_scene(R"({
      "model_matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,3,0,1],
      "objects": [{"sphere": {"level": 2, "center": [1, 0, 0], "radius": 0.5},
                   "model_matrix": [2,0,0,0, 0,2,0,0, 0,0,2,0, 0,0,0,1]}]})");
    const auto objects = assembly::assemble(s);
    ASSERT_EQ(objects.size(), 1u);
    const auto& m = objects[0].mesh;
    EXPECT_EQ(m.triangle_count(), 20u * 16u);
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
        const glm::dvec3 d = vertex(m, i) - glm::dvec3(2, 3, 0);
        EXPECT_NEAR(glm::length(d), 1.0, 1e-6) << "vertex " << i;
        EXPECT_NEAR(glm::dot(normal(m, i), d / glm::length(d)), 1.0, 1e-6) << "vertex " << i;
    }
    EXPECT_TRUE(objects[0].convex);
}

TEST(Assembly, BoxNormalsPointOutwardOrInward) {
    for (const bool inward : {false, true}) {
        const auto s = scene::parse_scene(
            std::string(R"({"objects": [{"box": {"min": [-1, 0, -2], "max": [3, 1, 2]},
            "subdivisions": 3, "inward": )") +
            (inward ? "true" : "false") + "}]}");
        const auto objects = assembly::assemble(s);
        const auto& m = objects[0].mesh;
        EXPECT_EQ(m.triangle_count(), 6u * 2u * 9u);
        const glm::dvec3 centre(1, 0.5, 0);
        for (std::size_t t = 0; t < m.triangle_count(); ++t) {
            const auto a = vertex(m, m.indices[3 * t]), b = vertex(m, m.indices[3 * t + 1]),
                       c = vertex(m, m.indices[3 * t + 2]);
            const glm::dvec3 ng = glm::normalize(glm::cross(b - a, c - a));
            const double away = glm::dot(ng, (a + b + c) / 3.0 - centre);
            EXPECT_EQ(away > 0.0, !inward) << "triangle " << t;
            EXPECT_NEAR(glm::dot(ng, normal(m, m.indices[3 * t])), 1.0, 1e-6) << "triangle " << t;
        }
        EXPECT_EQ(objects[0].convex, !inward);
    }
}

TEST(Assembly, QuadIsAGridWithTheFrontNormal) {
    const auto s = scene::parse_scene(
        R"({"objects": [{"quad": [[-3, -1, 3], [3, -1, 3], [3, -1, -3], [-3, -1, -3]], "subdivisions": 4}]})");
    const auto objects = assembly::assemble(s);
    const auto& m = objects[0].mesh;
    EXPECT_EQ(m.triangle_count(), 2u * 16u);
    EXPECT_EQ(m.vertex_count(), 25u);
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
        EXPECT_NEAR(vertex(m, i).y, -1.0, 1e-7);
        EXPECT_EQ(normal(m, i), glm::dvec3(0, 1, 0));  // counter-clockwise from above
    }
}

TEST(Assembly, CommandLineMeshIsOneMoreObjectWithTheTopLevelMaterial) {
    const auto s = scene::parse_scene(
        R"({"material": {"kd": [0, 1, 0]}, "objects": [{"sphere": {"level": 0}}]})");
    const core::MeshBuffers model{
        .positions = {0, 0, 0, 1, 0, 0, 0, 1, 0}, .normals = {}, .indices = {0, 1, 2}};
    const auto objects = assembly::assemble(s, &model);
    ASSERT_EQ(objects.size(), 2u);
    EXPECT_EQ(objects[1].key_path, "model");
    EXPECT_EQ(objects[1].material.kd, glm::dvec3(0, 1, 0));
    EXPECT_FALSE(objects[1].convex);
}

TEST(Assembly, ErrorsNameTheObjectsKeyPath) {
    EXPECT_EQ(
        error_of(
            R"({"objects": [{"quad": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]]}, {"mesh": "no/such/file.glb"}]})")
            .rfind("objects[1].mesh: ", 0),
        0u);
    EXPECT_EQ(error_of(R"({"objects": [{"sphere": {"level": 14}}]})")
                  .rfind("objects[0].sphere.level: level 14 gives ", 0),
              0u);
    EXPECT_EQ(error_of(R"({"objects": [{"sphere": {"scheme": "loop"}}]})")
                  .rfind("objects[0].sphere.scheme: ", 0),
              0u);
    EXPECT_EQ(error_of(R"({"objects": [{"sphere": {"base": "cube"}}]})")
                  .rfind("objects[0].sphere.base: ", 0),
              0u);
    EXPECT_EQ(error_of(R"({"objects": [{"sphere": {"normals": "magic"}}]})")
                  .rfind("objects[0].sphere.normals: ", 0),
              0u);
    EXPECT_EQ(error_of(R"({"objects": [{"sphere": {"level": 2}}]})"), "(no error)");  // the control
}

}  // namespace
}  // namespace subdivkit
