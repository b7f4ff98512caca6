// The ray engine against hand-worked rays: one triangle, its barycentrics, facing, and the
// open segment of a shadow query.

#include "subdivkit/rays/engine.h"

#include "subdivkit/core/error.h"

#include <gtest/gtest.h>

#include <vector>

namespace subdivkit {
namespace {

//   C (0,1,0)
//   | .
//   |   .     one triangle in z = 0, counter-clockwise seen from +z (its front)
//   A-----B
//   (0,0,0) (1,0,0)
core::MeshBuffers one_triangle(float z = 0.0f) {
    return {.positions = {0, 0, z, 1, 0, z, 0, 1, z}, .normals = {}, .indices = {0, 1, 2}};
}

TEST(RayEngine, NearestHitGivesTheParameterAndBarycentrics) {
    const std::vector<core::MeshBuffers> meshes{one_triangle()};
    const rays::Engine engine(meshes);
    const auto hit = engine.nearest({.origin = {0.25, 0.5, 2.0}, .direction = {0, 0, -1}});
    ASSERT_TRUE(hit.found());
    EXPECT_EQ(hit.mesh, 0u);
    EXPECT_EQ(hit.triangle, 0u);
    EXPECT_NEAR(hit.t, 2.0, 1e-6);
    // point = (1 − u − v)·A + u·B + v·C = (u, v, 0)
    EXPECT_NEAR(hit.u, 0.25, 1e-6);
    EXPECT_NEAR(hit.v, 0.5, 1e-6);
}

TEST(RayEngine, MissesOutsideTheTriangleAndBeyondTMax) {
    const std::vector<core::MeshBuffers> meshes{one_triangle()};
    const rays::Engine engine(meshes);
    EXPECT_FALSE(engine.nearest({.origin = {0.75, 0.75, 2.0}, .direction = {0, 0, -1}}).found());
    EXPECT_FALSE(engine
                     .nearest({.origin = {0.25, 0.25, 2.0}, .direction = {0, 0, -1}, .t_max = 1.9})
                     .found());
    EXPECT_TRUE(engine.nearest({.origin = {0.25, 0.25, 2.0}, .direction = {0, 0, -1}, .t_max = 2.1})
                    .found());
}

TEST(RayEngine, FacingFilterLetsTheRayContinueToTheNextSurface) {
    // Two parallel triangles: z = 0 facing +z, and z = −1 facing +z too.
    const std::vector<core::MeshBuffers> meshes{one_triangle(0.0f), one_triangle(-1.0f)};
    const rays::Engine engine(meshes);
    const rays::Ray down{.origin = {0.2, 0.2, 1.0}, .direction = {0, 0, -1}};
    EXPECT_EQ(engine.nearest(down, rays::Facing::front).mesh, 0u);
    EXPECT_FALSE(engine.nearest(down, rays::Facing::back).found());
    const rays::Ray up{.origin = {0.2, 0.2, -2.0}, .direction = {0, 0, 1}};
    EXPECT_EQ(engine.nearest(up, rays::Facing::any).mesh, 1u);
    EXPECT_EQ(engine.nearest(up, rays::Facing::back).mesh, 1u);
    EXPECT_FALSE(engine.nearest(up, rays::Facing::front).found());
}

TEST(RayEngine, OccludedSeesOnlyTheSegment) {
    const std::vector<core::MeshBuffers> meshes{one_triangle()};
    const rays::Engine engine(meshes);
    EXPECT_TRUE(
        engine.occluded({.origin = {0.2, 0.2, 1.0}, .direction = {0, 0, -1}, .t_max = 2.0}));
    EXPECT_FALSE(
        engine.occluded({.origin = {0.2, 0.2, 1.0}, .direction = {0, 0, -1}, .t_max = 0.5}));
    EXPECT_FALSE(engine.occluded({.origin = {0.2, 0.2, 1.0}, .direction = {0, 0, 1}}));
}

TEST(RayEngine, RejectsIndicesOutOfRange) {
    std::vector<core::MeshBuffers> meshes{one_triangle()};
    meshes[0].indices[2] = 3;
    EXPECT_THROW(rays::Engine{meshes}, core::InvalidInput);
}

}  // namespace
}  // namespace subdivkit
