#include "subdivkit/core/topology.h"

#include "subdivkit/core/error.h"
#include "subdivkit/shapes/solids.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <limits>

using namespace subdivkit;

TEST(Topology, CubeIsClosedWithVolumeEight) {
    const auto cube = test::triangulated_cube<core::TriMesh>();
    EXPECT_TRUE(core::is_closed_manifold(cube));
    EXPECT_EQ(core::euler_characteristic(cube), 2);
    EXPECT_DOUBLE_EQ(core::signed_volume(cube), 8.0);
}

TEST(Topology, RegularTetrahedronVolumeMatchesClosedForm) {
    // Regular tetrahedron inscribed in the unit sphere: V = 8√3/27.
    EXPECT_NEAR(core::signed_volume(shapes::tetrahedron()), 8.0 * std::sqrt(3.0) / 27.0, 1e-15);
}

TEST(Topology, OpenPatchIsManifoldButNotClosed) {
    const auto patch = test::grid_patch<core::TriMesh>();
    EXPECT_NO_THROW(core::require_triangle_manifold(patch, "test"));
    EXPECT_FALSE(core::is_closed_manifold(patch));
    EXPECT_EQ(core::count_boundary_halfedges(patch), 12u);
}

TEST(Topology, TwoTrianglesSharingOneVertexAreNonManifold) {
    core::TriMesh m;
    using P = core::TriMesh::Point;
    auto o = m.add_vertex(P(0, 0, 0));
    auto a = m.add_vertex(P(1, 0, 0)), b = m.add_vertex(P(0, 1, 0));
    auto c = m.add_vertex(P(-1, 0, 0)), d = m.add_vertex(P(0, -1, 0));
    m.add_face(o, a, b);
    m.add_face(o, c, d);
    EXPECT_THROW(core::require_triangle_manifold(m, "test"), core::TopologyError);
}

TEST(Topology, QuadFaceIsRejected) {
    const auto m = test::unit_quad();
    EXPECT_THROW(core::require_triangle_manifold(m, "test"), core::TopologyError);
}

TEST(Topology, NonFiniteCoordinateIsRejected) {
    auto m = test::right_triangle<core::TriMesh>();
    m.set_point(m.vertex_handle(1), {std::numeric_limits<double>::quiet_NaN(), 0, 0});
    EXPECT_THROW(core::require_triangle_manifold(m, "test"), core::InvalidInput);
    m.set_point(m.vertex_handle(1), {std::numeric_limits<double>::infinity(), 0, 0});
    EXPECT_THROW(core::require_triangle_manifold(m, "test"), core::InvalidInput);
}

TEST(Topology, DeletedElementsAreRejected) {
    auto m = test::grid_patch<core::TriMesh>();
    m.request_face_status();
    m.request_edge_status();
    m.request_vertex_status();
    m.delete_face(m.face_handle(0), false);
    EXPECT_THROW(core::require_triangle_manifold(m, "test"), core::InvalidInput);
}
