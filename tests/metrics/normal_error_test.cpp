#include "subdivkit/metrics/normal_error.h"

#include "subdivkit/core/error.h"
#include "subdivkit/metrics/angle.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

using namespace subdivkit;
using core::Vec3;

TEST(AngleBetween, UsesTheStableFormNearZero) {
    // acos(cos 1e-9) is 0 in double precision; atan2 keeps the angle.
    const double t = 1e-9;
    EXPECT_NEAR(metrics::angle_between(Vec3(1, 0, 0), Vec3(std::cos(t), std::sin(t), 0)), t, 1e-24);
    EXPECT_DOUBLE_EQ(metrics::angle_between(Vec3(1, 0, 0), Vec3(-1, 0, 0)), std::numbers::pi);
    EXPECT_TRUE(std::isnan(metrics::angle_between(Vec3(0, 0, 0), Vec3(1, 0, 0))));
}

template <class Mesh>
class NormalErrorTyped : public ::testing::Test {};
using MeshTypes = ::testing::Types<core::TriMesh, core::TriMeshF>;
TYPED_TEST_SUITE(NormalErrorTyped, MeshTypes);

// Each vertex normal tilted by a known angle θᵢ = 0.01·(i + 1) away from the true normal:
// the statistics are those of the θᵢ.
TYPED_TEST(NormalErrorTyped, VertexErrorIsTheTiltAngle) {
    const auto mesh = shapes::icosahedron<TypeParam>();
    std::vector<Vec3> normals;
    double max = 0, sum = 0, sum_sq = 0;
    for (auto v : mesh.vertices()) {
        const Vec3 n = core::to_vec3d(mesh.point(v)).normalized();
        const Vec3 side = OpenMesh::cross(n, Vec3(0.3, 0.4, 0.5)).normalized();
        const double theta = 0.01 * (v.idx() + 1);
        normals.push_back(n * std::cos(theta) + side * std::sin(theta));
        max = std::max(max, theta);
        sum += theta;
        sum_sq += theta * theta;
    }
    const auto s = metrics::vertex_normal_error(mesh, normals, core::unit_sphere());
    const double tol = std::is_same_v<TypeParam, core::TriMeshF> ? 1e-7 : 1e-14;
    EXPECT_NEAR(s.max, max, tol);
    EXPECT_NEAR(s.mean, sum / 12, tol);
    EXPECT_NEAR(s.rms, std::sqrt(sum_sq / 12), tol);
    EXPECT_EQ(s.samples, 12u);
    EXPECT_EQ(s.undefined, 0u);
}

// One triangle in z = 0, every vertex normal +z, sphere centre (0, 0, −d): at a sample x the
// true normal is x − c, at atan2(ρ, d) from +z (ρ = distance of x from the origin). Density 1
// samples the centroid (4/3, 1, 0) only, ρ = 5/3.
//   C (0,3,0)
//   | `.
//   |   `.
//   A-----B (4,0,0)
TYPED_TEST(NormalErrorTyped, InterpolatedErrorAtTheCentroidByHand) {
    const auto mesh = test::right_triangle<TypeParam>();
    const std::vector<Vec3> up(3, Vec3(0, 0, 1));
    const core::Sphere s{Vec3(0, 0, -2), 2};
    const auto one = metrics::interpolated_normal_error(mesh, up, s, 1);
    EXPECT_EQ(one.samples, 1u);
    EXPECT_NEAR(one.max, std::atan2(5.0 / 3.0, 2.0), 1e-15);
    EXPECT_NEAR(one.mean, std::atan2(5.0 / 3.0, 2.0), 1e-15);
    // Density n gives n² samples, every one strictly inside; the largest ρ is below 4.
    const auto many = metrics::interpolated_normal_error(mesh, up, s, 6);
    EXPECT_EQ(many.samples, 36u);
    EXPECT_GT(many.max, one.max);
    EXPECT_LT(many.max, std::atan2(4.0, 2.0));
}

// On a sphere, interpolating the true vertex normals (vᵢ − c)/r gives Σ λᵢ(vᵢ − c)/r =
// (x − c)/r: exactly the true normal at x's radial projection. Any other normals err inside.
TEST(InterpolatedNormalError, TrueVertexNormalsAreExactInsideOnASphere) {
    auto mesh = shapes::octahedron();
    const core::Sphere s{Vec3(1, 2, 3), 2};
    for (auto v : mesh.vertices()) mesh.set_point(v, s.center + s.radius * mesh.point(v));
    subdiv::subdivide(mesh, subdiv::Scheme::midpoint, 2, subdiv::SphereProjection(s));
    std::vector<Vec3> exact, tilted;
    for (auto v : mesh.vertices()) {
        exact.push_back((mesh.point(v) - s.center) / s.radius);
        tilted.push_back(exact.back() + Vec3(0.01, 0, 0));
    }
    EXPECT_LT(metrics::vertex_normal_error(mesh, exact, s).max, 1e-15);
    EXPECT_LT(metrics::interpolated_normal_error(mesh, exact, s, 4).max, 1e-15);
    const auto off = metrics::interpolated_normal_error(mesh, tilted, s, 4);
    EXPECT_GT(off.max, 1e-3);
    // Interpolating vᵢ + δ gives x + δ with ‖x‖ ≥ the inradius (> 0.9 r here), so the tilt is
    // at most about ‖δ‖ / 0.9.
    EXPECT_LE(off.max, 0.012);
    EXPECT_EQ(off.samples, 16 * mesh.n_faces());
}

TEST(NormalError, CountsZeroNormalsAsUndefinedAndRejectsBadInput) {
    const auto mesh = shapes::tetrahedron();
    std::vector<Vec3> normals;
    for (auto v : mesh.vertices()) normals.push_back(mesh.point(v));
    normals[2] = Vec3(0, 0, 0);
    const auto s = metrics::vertex_normal_error(mesh, normals, core::unit_sphere());
    EXPECT_EQ(s.samples, 3u);
    EXPECT_EQ(s.undefined, 1u);
    EXPECT_LT(s.max, 1e-15);
    normals.pop_back();
    EXPECT_THROW(metrics::vertex_normal_error(mesh, normals, core::unit_sphere()),
                 core::InvalidInput);
    normals.push_back(Vec3(1, 0, 0));
    EXPECT_THROW(metrics::interpolated_normal_error(mesh, normals, core::unit_sphere(), 0),
                 core::InvalidInput);
}
