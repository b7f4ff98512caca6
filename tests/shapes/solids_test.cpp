#include "subdivkit/shapes/solids.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/topology.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace subdivkit;

class BaseSolid : public ::testing::TestWithParam<shapes::Base> {};

TEST_P(BaseSolid, IsAClosedOutwardManifoldOnTheUnitSphere) {
    const auto mesh = shapes::make_solid(GetParam());
    EXPECT_TRUE(core::is_closed_manifold(mesh));
    EXPECT_EQ(core::euler_characteristic(mesh), 2);
    EXPECT_GT(core::signed_volume(mesh), 0.0);
    for (auto v : mesh.vertices())
        EXPECT_NEAR(mesh.point(v).norm(), 1.0, 2e-16) << "vertex " << v.idx();
    // Every face is counter-clockwise seen from outside: its normal points away from the centre.
    for (auto f : mesh.faces()) {
        auto h = mesh.halfedge_handle(f);
        const auto a = mesh.point(mesh.from_vertex_handle(h));
        const auto b = mesh.point(mesh.to_vertex_handle(h));
        const auto c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
        EXPECT_GT(OpenMesh::dot(OpenMesh::cross(b - a, c - a), a + b + c), 0.0) << f.idx();
    }
}

INSTANTIATE_TEST_SUITE_P(All, BaseSolid,
                         ::testing::Values(shapes::Base::tetrahedron, shapes::Base::octahedron,
                                           shapes::Base::icosahedron));

TEST(Tetrahedron, HasTheLecturesVertices) {
    const auto& d = shapes::tetrahedron_data();
    ASSERT_EQ(d.vertices.size(), 4u);
    // The lecture's code lists them to six digits.
    const double lecture[4][3] = {{0.0, 0.0, -1.0},
                                  {0.0, 0.942809, 0.3333333},
                                  {-0.816497, -0.471405, 0.333333},
                                  {0.816497, -0.471405, 0.333333}};
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(d.vertices[i][k], lecture[i][k], 1e-6);
    // And in closed form: y_b² = 8/9, x_d² = 6/9, y_d² = 2/9, z = 1/3.
    EXPECT_NEAR(d.vertices[1][1] * d.vertices[1][1], 8.0 / 9.0, 4e-16);  // two ulps of 8/9
    EXPECT_NEAR(d.vertices[3][0] * d.vertices[3][0], 6.0 / 9.0, 4e-16);
    EXPECT_NEAR(d.vertices[3][1] * d.vertices[3][1], 2.0 / 9.0, 4e-16);
    EXPECT_EQ(d.vertices[1][2], 1.0 / 3.0);
}

TEST(Tetrahedron, IsRegular) {
    const auto& d = shapes::tetrahedron_data();
    // Edge length of the regular tetrahedron inscribed in the unit sphere: √(8/3).
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
            EXPECT_NEAR((d.vertices[i] - d.vertices[j]).norm(), std::sqrt(8.0 / 3.0), 1e-15);
}

TEST(Solids, FloatMeshesRoundOnce) {
    const auto mesh = shapes::icosahedron<core::TriMeshF>();
    const auto& d = shapes::icosahedron_data();
    for (auto v : mesh.vertices())
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(mesh.point(v)[k], static_cast<float>(d.vertices[v.idx()][k]));
}

TEST(Solids, UnknownNameIsRejected) {
    EXPECT_THROW(shapes::parse_base("cube"), core::InvalidInput);
    EXPECT_EQ(shapes::parse_base("octahedron"), shapes::Base::octahedron);
}
