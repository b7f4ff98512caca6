#include "subdivkit/metrics/quality.h"

#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace subdivkit;
using core::Vec3;
using metrics::Triangle;

TEST(TriangleShape, EquilateralIsOne) {
    const Triangle t{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, std::sqrt(3.0) / 2, 0)};
    const auto s = metrics::triangle_shape(t);
    EXPECT_NEAR(s.aspect, 1.0, 1e-15);
    EXPECT_NEAR(s.edge_ratio, 1.0, 1e-15);
    EXPECT_NEAR(s.min_angle, std::numbers::pi / 3, 1e-15);
    EXPECT_NEAR(s.max_angle, std::numbers::pi / 3, 1e-15);
}

// Sides 3, 4, 5, semi-perimeter 6: R/(2r) = 60 / (8·3·2·1) = 1.25; angles 90° and atan(3/4).
TEST(TriangleShape, RightTriangleByHand) {
    const auto q = metrics::triangle_quality(test::right_triangle<core::TriMesh>());
    EXPECT_NEAR(q.max_aspect, 1.25, 1e-15);
    EXPECT_NEAR(q.mean_aspect, 1.25, 1e-15);
    EXPECT_NEAR(q.max_edge_ratio, 5.0 / 3.0, 1e-15);
    EXPECT_NEAR(q.max_angle, 90.0, 1e-13);
    EXPECT_NEAR(q.min_angle, std::atan(0.75) * 180 / std::numbers::pi, 1e-13);
    EXPECT_EQ(q.valence.at(2), 3u);
    EXPECT_EQ(q.degenerate, 0u);
}

TEST(TriangleShape, DegenerateTriangleIsInfiniteAndCounted) {
    const Triangle flat{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0, 0)};
    EXPECT_TRUE(std::isinf(metrics::triangle_shape(flat).aspect));
    EXPECT_NEAR(metrics::triangle_shape(flat).max_angle, std::numbers::pi, 1e-15);
    const Triangle tris[] = {flat, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}};
    const auto q = metrics::triangle_quality(tris);
    EXPECT_EQ(q.degenerate, 1u);
    EXPECT_NEAR(q.mean_aspect, 1.0 / (2 - std::sqrt(2.0)) / std::sqrt(2.0), 1e-12);
}

template <class Mesh>
class QualityTyped : public ::testing::Test {};
using MeshTypes = ::testing::Types<core::TriMesh, core::TriMeshF>;
TYPED_TEST_SUITE(QualityTyped, MeshTypes);

TYPED_TEST(QualityTyped, RegularSolidsAreEquilateralWithTheirValence) {
    const double tol = std::is_same_v<TypeParam, core::TriMeshF> ? 1e-5 : 1e-12;
    const auto ico = metrics::triangle_quality(shapes::icosahedron<TypeParam>());
    EXPECT_NEAR(ico.max_aspect, 1.0, tol);
    EXPECT_NEAR(ico.min_angle, 60.0, 1e3 * tol);
    EXPECT_EQ(ico.valence.size(), 1u);
    EXPECT_EQ(ico.valence.at(5), 12u);
    const auto tet = metrics::triangle_quality(shapes::tetrahedron<TypeParam>());
    EXPECT_EQ(tet.valence.at(3), 4u);
    EXPECT_NEAR(tet.max_edge_ratio, 1.0, tol);
}

// The 1→3 centroid split keeps the old vertices' valence growing: after one level on the
// tetrahedron the old corners have valence 6 and the new centres 3 (counted by hand).
TYPED_TEST(QualityTyped, ValenceHistogramAfterACentroidSplit) {
    auto m = shapes::tetrahedron<TypeParam>();
    subdiv::centroid_1to3(m);
    const auto q = metrics::triangle_quality(m);
    EXPECT_EQ(q.valence.at(6), 4u);
    EXPECT_EQ(q.valence.at(3), 4u);
    EXPECT_GT(q.max_aspect, 1.0);  // the flat centroid split makes obtuse triangles
    EXPECT_NEAR(q.max_angle, 120.0, 1e-4);
}
