#include "subdivkit/metrics/sphere_error.h"

#include "subdivkit/core/error.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace subdivkit;
using core::Vec3;
using metrics::SurfaceDeviation;
using metrics::Triangle;

namespace {

constexpr double pi = std::numbers::pi;

/// Brute force: the distance from p to a dense barycentric lattice of the triangle.
metrics::DistanceRange sampled_range(const Vec3& p, const Triangle& t, int n) {
    metrics::DistanceRange r{1e300, 0.0};
    for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) {
            const double u = double(i) / n, v = double(j) / n;
            const double d = ((1 - u - v) * t[0] + u * t[1] + v * t[2] - p).norm();
            r.nearest = std::min(r.nearest, d);
            r.farthest = std::max(r.farthest, d);
        }
    return r;
}

Vec3 random_point(std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    return Vec3(u(rng), u(rng), u(rng));
}

/// Rotates by `angle` about the unit `axis` (Rodrigues), then translates by `shift`.
Vec3 rigid(const Vec3& p, const Vec3& axis, double angle, const Vec3& shift) {
    const double c = std::cos(angle), s = std::sin(angle);
    return p * c + OpenMesh::cross(axis, p) * s + axis * OpenMesh::dot(axis, p) * (1 - c) + shift;
}

}  // namespace

//   C (0,3,0)
//   |\        sphere centre (1, 1, 2), radius 1: the foot of the perpendicular (1, 1, 0) lies
//   | \       inside, 2 away; the farthest corner is B, √(9 + 1 + 4) = √14 away.
//   A--B (4,0,0)
TEST(TriangleDeviation, HandMadeTriangleByHand) {
    const Triangle t{Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 3, 0)};
    const core::Sphere s{Vec3(1, 1, 2), 1.0};
    const auto r = metrics::distance_range(s.center, t);
    EXPECT_DOUBLE_EQ(r.nearest, 2.0);
    EXPECT_DOUBLE_EQ(r.farthest, std::sqrt(14.0));
    EXPECT_DOUBLE_EQ(metrics::triangle_deviation(t, s), std::sqrt(14.0) - 1.0);
    // Centre beyond corner B: the nearest point is B itself, 6 away.
    EXPECT_EQ(metrics::closest_point_on_triangle(Vec3(10, 0, 0), t), Vec3(4, 0, 0));
    // Centre beside the hypotenuse: its nearest point is on BC, not a corner.
    const Vec3 q = metrics::closest_point_on_triangle(Vec3(4, 3, 0), t);
    EXPECT_NEAR((q - Vec3(4, 3, 0)).norm(), 12.0 / 5.0, 1e-14);
}

// The deviation inside a triangle is what vertices cannot show: a triangle with all corners
// on the unit sphere deviates by 1 − (distance of its plane) when the foot is inside.
TEST(TriangleDeviation, CornersOnTheSphereStillDeviateInside) {
    const auto& d = shapes::tetrahedron_data();
    const Triangle t{d.vertices[0], d.vertices[1], d.vertices[2]};
    EXPECT_NEAR(metrics::triangle_deviation(t, {}), 2.0 / 3.0, 1e-15);
}

TEST(TriangleDeviation, MatchesDenseSamplingOnRandomTriangles) {
    std::mt19937 rng(7);
    constexpr int n = 400;  // lattice spacing 1/400 of each side
    for (int trial = 0; trial < 200; ++trial) {
        const Triangle t{random_point(rng, 1), random_point(rng, 1), random_point(rng, 1)};
        const core::Sphere s{random_point(rng, 1.5), 0.3 + std::abs(random_point(rng, 1)[0])};
        const auto exact = metrics::distance_range(s.center, t);
        const auto sampled = sampled_range(s.center, t, n);
        const double h =
            std::max({(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()}) / n;
        // The exact range contains the sampled one, and is at most one lattice step wider.
        EXPECT_LE(exact.nearest, sampled.nearest + 1e-14) << trial;
        EXPECT_GE(exact.nearest, sampled.nearest - h) << trial;
        EXPECT_DOUBLE_EQ(exact.farthest, sampled.farthest) << trial;
        const double dev_sampled = std::max(std::abs(sampled.nearest - s.radius),
                                            std::abs(sampled.farthest - s.radius));
        EXPECT_NEAR(metrics::triangle_deviation(t, s), dev_sampled, h) << trial;
    }
}

TEST(TriangleDeviation, DegenerateTriangleIsItsSegment) {
    const Triangle t{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0, 0)};
    EXPECT_NEAR(metrics::distance_range(Vec3(1, 1, 0), t).nearest, 1.0, 1e-15);
    const Triangle point{Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(1, 2, 3)};
    EXPECT_DOUBLE_EQ(metrics::distance_range(Vec3(1, 2, 4), point).nearest, 1.0);
}

struct SolidCase {
    shapes::Base base;
    double deviation, area, volume;
};

class BaseSolid : public ::testing::TestWithParam<SolidCase> {};

// Closed forms for the regular solids inscribed in the unit sphere: the deviation is
// 1 − inradius, area and volume follow from the edge length a.
INSTANTIATE_TEST_SUITE_P(
    ClosedForms, BaseSolid,
    ::testing::Values(SolidCase{shapes::Base::tetrahedron, 2.0 / 3.0, 8.0 / std::sqrt(3.0),
                                8.0 * std::sqrt(3.0) / 27.0},
                      SolidCase{shapes::Base::octahedron, 1.0 - 1.0 / std::sqrt(3.0),
                                4.0 * std::sqrt(3.0), 4.0 / 3.0},
                      [] {
                          const double a = 4.0 / std::sqrt(10.0 + 2.0 * std::sqrt(5.0));
                          return SolidCase{shapes::Base::icosahedron,
                                           1.0 - std::sqrt((5.0 + 2.0 * std::sqrt(5.0)) / 15.0),
                                           5.0 * std::sqrt(3.0) * a * a,
                                           5.0 * (3.0 + std::sqrt(5.0)) * a * a * a / 12.0};
                      }()));

TEST_P(BaseSolid, DeviationAreaAndVolumeAreExact) {
    const auto& c = GetParam();
    const auto mesh = shapes::make_solid(c.base);
    const auto e = metrics::sphere_error(mesh, core::unit_sphere());
    EXPECT_LT(e.max_vertex_deviation, 1e-15);
    EXPECT_NEAR(e.max_deviation, c.deviation, 1e-15);
    EXPECT_NEAR(e.hausdorff.mesh_to_sphere, c.deviation, 1e-15);
    // For an inscribed solid the farthest sphere point from a face is over its centre.
    EXPECT_NEAR(e.hausdorff.sphere_to_mesh, c.deviation, 1e-14);
    EXPECT_NEAR(e.area_volume.area, c.area, 1e-14);
    EXPECT_NEAR(e.area_volume.volume, c.volume, 1e-14);
    EXPECT_NEAR(e.area_volume.area_error, c.area / (4 * pi) - 1, 1e-15);
    EXPECT_NEAR(e.area_volume.volume_error, c.volume / (4 * pi / 3) - 1, 1e-15);
    EXPECT_NEAR(e.surface.area, c.area, 1e-13);
    EXPECT_GT(e.surface.mean, 0.0);
    EXPECT_LT(e.surface.mean, c.deviation);
    EXPECT_GE(e.surface.rms, e.surface.mean);
}

// Reference for the surface integrals: the midpoint rule on a fine lattice (n² sub-triangles).
SurfaceDeviation midpoint_rule(const Triangle& t, const core::Sphere& s, int n) {
    double sum_abs = 0, sum_sq = 0, count = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; i + j < n; ++j)
            for (int flip = 0; flip < (i + j + 1 < n ? 2 : 1); ++flip) {
                const double u = (i + (flip ? 2.0 : 1.0) / 3.0) / n,
                             v = (j + (flip ? 2.0 : 1.0) / 3.0) / n;
                const double dev = ((1 - u - v) * t[0] + u * t[1] + v * t[2] - s.center).norm() -
                                   s.radius;
                sum_abs += std::abs(dev);
                sum_sq += dev * dev;
                ++count;
            }
    return {sum_abs / count, std::sqrt(sum_sq / count), 0.0};
}

TEST(SurfaceDeviation, MatchesAFineMidpointRule) {
    const auto& d = shapes::octahedron_data();
    const Triangle t{d.vertices[d.triangles[0][0]], d.vertices[d.triangles[0][1]],
                     d.vertices[d.triangles[0][2]]};
    const Triangle tris[] = {t};
    // Wholly inside the sphere: the integrand is smooth and degree 5 on 4² pieces is plenty.
    const core::Sphere inside{Vec3(0.1, -0.2, 0.05), 1.5};
    const auto ref = midpoint_rule(t, inside, 300);
    const auto q = metrics::surface_deviation(tris, inside, 4);
    // The reference's own error is O(1/n²) ≈ 1e-5.
    EXPECT_NEAR(q.mean, ref.mean, 1e-5);
    EXPECT_NEAR(q.rms, ref.rms, 1e-5);
    EXPECT_NEAR(q.area, std::sqrt(3.0) / 2.0, 1e-15);
    // Crossing the sphere: the RMS stays smooth; the mean's |·| has a kink where the rule
    // loses order, so it needs more splits to reach the same agreement.
    const core::Sphere crossing{Vec3(0.1, -0.2, 0.05), 0.9};
    const auto ref2 = midpoint_rule(t, crossing, 300);
    EXPECT_NEAR(metrics::surface_deviation(tris, crossing, 4).rms, ref2.rms, 1e-5);
    EXPECT_GT(std::abs(metrics::surface_deviation(tris, crossing, 4).mean - ref2.mean), 1e-4);
    EXPECT_NEAR(metrics::surface_deviation(tris, crossing, 64).mean, ref2.mean, 1e-5);
    EXPECT_THROW(metrics::surface_deviation(tris, inside, 0), core::InvalidInput);
}

// A sphere made elsewhere and moved elsewhere: measured against its own sphere, every metric
// is what it was at the origin (up to rounding of the moved coordinates).
TEST(SphereError, RotatedAndTranslatedSphereMeasuresTheSame) {
    auto mesh = shapes::icosahedron();
    subdiv::subdivide(mesh, subdiv::Scheme::centroid, 3, subdiv::SphereProjection());
    const auto at_origin = metrics::sphere_error(mesh, core::unit_sphere());
    const Vec3 axis = Vec3(1, 2, 3).normalized(), shift(5, -7, 11);
    auto moved = mesh;
    for (auto v : moved.vertices())
        moved.set_point(v, rigid(mesh.point(v) * 2.5, axis, 0.7, shift));
    const auto e = metrics::sphere_error(moved, {shift, 2.5});
    EXPECT_NEAR(e.max_vertex_deviation, 0.0, 1e-13);
    EXPECT_NEAR(e.max_deviation, 2.5 * at_origin.max_deviation, 1e-13);
    EXPECT_NEAR(e.surface.mean, 2.5 * at_origin.surface.mean, 1e-13);
    EXPECT_NEAR(e.surface.rms, 2.5 * at_origin.surface.rms, 1e-13);
    EXPECT_NEAR(e.area_volume.area_error, at_origin.area_volume.area_error, 1e-13);
    EXPECT_NEAR(e.area_volume.volume_error, at_origin.area_volume.volume_error, 1e-13);
    EXPECT_NEAR(e.hausdorff.distance(), 2.5 * at_origin.hausdorff.distance(), 1e-3);
}

// A mesh that is no sphere output: the cube [−1, 1]³ against the unit sphere. Its corners are
// √3 from the centre and its face centres 1, so the deviation ranges from 0 to √3 − 1.
TEST(SphereError, CubeIsMeasuredAsGiven) {
    const auto cube = test::triangulated_cube<core::TriMesh>();
    const auto e = metrics::sphere_error(cube, core::unit_sphere());
    EXPECT_NEAR(e.max_vertex_deviation, std::sqrt(3.0) - 1.0, 1e-15);
    EXPECT_NEAR(e.max_deviation, std::sqrt(3.0) - 1.0, 1e-15);
    EXPECT_NEAR(e.area_volume.area, 24.0, 1e-13);
    EXPECT_NEAR(e.area_volume.volume, 8.0, 1e-13);
    // The unit sphere lies inside the cube touching each face centre; a sphere point q is
    // 1 − max|qᵢ| from the surface, largest in the directions (±1, ±1, ±1)/√3: 1 − 1/√3.
    EXPECT_NEAR(e.hausdorff.sphere_to_mesh, 1.0 - 1.0 / std::sqrt(3.0), 1e-3);
}

TEST(SphereError, FloatMeshAgreesWithDoubleWithinFloatRounding) {
    auto d = shapes::octahedron();
    auto f = shapes::octahedron<core::TriMeshF>();
    subdiv::subdivide(d, subdiv::Scheme::midpoint, 3, subdiv::SphereProjection());
    subdiv::subdivide(f, subdiv::Scheme::midpoint, 3, subdiv::SphereProjection());
    const auto ed = metrics::sphere_error(d, core::unit_sphere());
    const auto ef = metrics::sphere_error(f, core::unit_sphere());
    EXPECT_LT(ef.max_vertex_deviation, 2e-7);
    EXPECT_GT(ef.max_vertex_deviation, 0.0);  // float rounding is visible, not hidden
    EXPECT_NEAR(ef.max_deviation, ed.max_deviation, 2e-7);
    EXPECT_NEAR(ef.surface.rms, ed.surface.rms, 2e-7);
    EXPECT_NEAR(ef.area_volume.volume_error, ed.area_volume.volume_error, 1e-6);
}

TEST(SphereError, RejectsBadSpheresAndEmptyMeshes) {
    const auto m = shapes::tetrahedron();
    EXPECT_THROW(metrics::sphere_error(m, {Vec3(0, 0, 0), 0.0}), core::InvalidInput);
    EXPECT_THROW(metrics::sphere_error(m, {Vec3(0, 0, 0), std::nan("")}), core::InvalidInput);
    EXPECT_THROW(metrics::hausdorff_to_sphere({}, core::unit_sphere()), core::InvalidInput);
}

TEST(Hausdorff, TreeSearchAgreesWithBruteForce) {
    auto mesh = shapes::icosahedron();
    subdiv::subdivide(mesh, subdiv::Scheme::incenter, 2, subdiv::SphereProjection());
    const auto tris = metrics::triangles_of(mesh);
    // The tree finds the same nearest distance as the plain loop (checked via the result on a
    // sphere of another radius, where each probe's distance is the sphere-to-mesh gap).
    const core::Sphere s{Vec3(0.05, 0, 0), 1.3};
    const auto h = metrics::hausdorff_to_sphere(tris, s, 500);
    double worst = 0;
    const double golden = pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < 500; ++i) {
        const double z = 1.0 - (2.0 * i + 1.0) / 500, rho = std::sqrt(1 - z * z);
        const Vec3 q = s.center +
                       1.3 * Vec3(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
        worst = std::max(worst, metrics::distance_to_triangles(q, tris));
    }
    EXPECT_GE(h.sphere_to_mesh, worst - 1e-15);
    EXPECT_LT(h.sphere_to_mesh, worst + 0.05);  // the extra probes may find a little more
}
