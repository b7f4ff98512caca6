#include "subdivkit/core/buffers.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/topology.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <vector>

using namespace subdivkit;

TEST(Buffers, IndexedRoundTripKeepsOrderAndFaces) {
    const auto cube = test::triangulated_cube<core::TriMesh>();
    const auto buf = core::to_indexed_buffers(cube);
    ASSERT_EQ(buf.vertex_count(), 8u);
    ASSERT_EQ(buf.triangle_count(), 12u);
    EXPECT_FALSE(buf.has_normals());
    const auto back = core::from_arrays<core::TriMesh>(std::span<const float>(buf.positions),
                                                       std::span<const std::uint32_t>(buf.indices));
    EXPECT_EQ(back.n_faces(), 12u);
    EXPECT_TRUE(core::is_closed_manifold(back));
    EXPECT_DOUBLE_EQ(core::signed_volume(back), 8.0);
}

TEST(Buffers, UnweldedHasThreeVerticesPerFace) {
    const auto cube = test::triangulated_cube<core::TriMesh>();
    std::vector<OpenMesh::Vec3d> fn(cube.n_faces(), OpenMesh::Vec3d(0, 0, 1));
    const auto buf = core::to_unwelded_buffers(cube, fn);
    EXPECT_EQ(buf.vertex_count(), 36u);
    EXPECT_EQ(buf.normals.size(), 108u);
    for (std::size_t i = 0; i < buf.indices.size(); ++i) EXPECT_EQ(buf.indices[i], i);
}

TEST(Buffers, FromArraysRejectsBadInput) {
    const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    EXPECT_THROW(core::from_arrays(std::span<const double>(xyz),
                                   std::span<const int>(std::vector<int>{0, 1, 3})),
                 core::InvalidInput);
    EXPECT_THROW(core::from_arrays(std::span<const double>(xyz),
                                   std::span<const int>(std::vector<int>{0, 1})),
                 core::InvalidInput);
    EXPECT_THROW(core::from_arrays(std::span<const double>(xyz),
                                   std::span<const int>(std::vector<int>{0, 1, 1})),
                 core::InvalidInput);
    const std::vector<double> bad = {0, 0, 0, 1, 0, 0, 0, std::numeric_limits<double>::infinity(),
                                     0};
    EXPECT_THROW(core::from_arrays(std::span<const double>(bad),
                                   std::span<const int>(std::vector<int>{0, 1, 2})),
                 core::InvalidInput);
}

TEST(Buffers, EveryFlatArrayWalkSeesTheSameCornersAndRefusesAQuad) {
    // One walk (for_each_triangle) feeds to_indexed_buffers, corner_indices_of and points_of:
    // their outputs must agree corner for corner.
    const auto cube = test::triangulated_cube<core::TriMesh>();
    const auto buf = core::to_indexed_buffers(cube);
    const auto corners = core::corner_indices_of(cube, "test");
    const auto points = core::points_of(cube);
    ASSERT_EQ(corners.size(), buf.triangle_count());
    for (std::size_t f = 0; f < corners.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(static_cast<std::uint32_t>(corners[f][k]), buf.indices[3 * f + k]);
            for (int c = 0; c < 3; ++c)
                EXPECT_EQ(static_cast<float>(points[corners[f][k]][c]),
                          buf.positions[3 * buf.indices[3 * f + k] + c]);
        }

    // A quad, named in the error by the caller's name.
    const auto quad = test::unit_quad();
    try {
        (void)core::corner_indices_of(quad, "who");
        FAIL() << "a quad was accepted";
    } catch (const core::TopologyError& e) {
        EXPECT_STREQ(e.what(), "who: face 0 is not a triangle");
    }
    EXPECT_THROW((void)core::to_indexed_buffers(quad), core::TopologyError);
}
