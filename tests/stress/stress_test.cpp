// The stress checks on hand-made meshes with known answers, and the runner against closed-form
// counts and bounds and against a second implementation (subdivide).

#include "subdivkit/stress/stress.h"
#include "subdivkit/stress/checks.h"

#include "subdivkit/core/error.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

using namespace subdivkit;
using core::Vec3;
using stress::Geometry;

namespace {

//        3
//        |\        the tetrahedron (0,0,0) (1,0,0) (0,1,0) (0,0,1), outward faces
//        | \       (counter-clockwise seen from outside)
//        0--1
Geometry corner_tetrahedron() {
    return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
            {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
}

Geometry shifted(Geometry g, const Vec3& by) {
    for (auto& p : g.points) p += by;
    return g;
}

Geometry merged(const Geometry& a, const Geometry& b) {
    Geometry out = a;
    const int n = static_cast<int>(a.points.size());
    out.points.insert(out.points.end(), b.points.begin(), b.points.end());
    for (auto f : b.faces) out.faces.push_back({f[0] + n, f[1] + n, f[2] + n});
    return out;
}

stress::StressOptions one_config(subdiv::Scheme scheme, shapes::Base base, double radius,
                                 Vec3 centre, std::uint64_t max_faces) {
    stress::StressOptions o;
    o.schemes = {scheme};
    o.bases = {base};
    o.precisions = {stress::Precision::double_};
    o.radii = {radius};
    o.centres = {centre};
    o.rotations = 0;
    o.max_faces = max_faces;
    o.self_intersection_faces = 2000;
    return o;
}

}  // namespace

TEST(StressChecks, CornerTetrahedronIsAClosedOrientedSphere) {
    const auto t = stress::check_topology(corner_tetrahedron());
    EXPECT_TRUE(t.closed_manifold) << t.problem;
    EXPECT_TRUE(t.oriented);
    EXPECT_EQ(t.euler, 2);
    const Vec3 inside(0.1, 0.1, 0.1);
    const auto c = stress::classify_faces(corner_tetrahedron(), inside);
    EXPECT_EQ(c.degenerate, 0u);
    EXPECT_EQ(c.inverted, 0u);
}

TEST(StressChecks, FlippedFaceIsInvertedAndBreaksOrientation) {
    auto g = corner_tetrahedron();
    std::swap(g.faces[3][1], g.faces[3][2]);  // (1, 3, 2) now faces the inside
    const auto t = stress::check_topology(g);
    EXPECT_FALSE(t.oriented);
    EXPECT_FALSE(t.closed_manifold);
    EXPECT_FALSE(t.problem.empty());
    const auto c = stress::classify_faces(g, Vec3(0.1, 0.1, 0.1));
    EXPECT_EQ(c.inverted, 1u);
}

TEST(StressChecks, MissingFaceLeavesABoundary) {
    auto g = corner_tetrahedron();
    g.faces.pop_back();
    const auto t = stress::check_topology(g);
    EXPECT_FALSE(t.closed_manifold);
    EXPECT_TRUE(t.oriented);  // what remains is consistently oriented
    EXPECT_EQ(t.euler, 4 - 6 + 3);
    EXPECT_NE(t.problem.find("no opposite"), std::string::npos) << t.problem;
}

TEST(StressChecks, TwoTetrahedraSharingAVertexAreNonManifold) {
    // The second tetrahedron mirrored through the origin, glued at vertex 0.
    Geometry g = corner_tetrahedron();
    for (int i = 1; i < 4; ++i) g.points.push_back(-g.points[static_cast<std::size_t>(i)]);
    // Mirroring reverses orientation, so the copied faces are reversed too.
    const int map[4] = {0, 4, 5, 6};
    for (const auto& f : corner_tetrahedron().faces)
        g.faces.push_back({map[f[0]], map[f[2]], map[f[1]]});
    const auto t = stress::check_topology(g);
    EXPECT_FALSE(t.closed_manifold);
    EXPECT_EQ(t.euler, 7 - 12 + 8);
    EXPECT_NE(t.problem.find("vertex 0"), std::string::npos) << t.problem;
}

TEST(StressChecks, CollinearCornersAreDegenerateExactly) {
    // (0,0,0) (1,0,0) (2,0,0) are collinear; (0,0,0) (1,0,0) (1, 1e-300, 0) is not, though
    // its area underflows a double: the exact predicate tells them apart.
    Geometry g{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1e-300, 0}}, {{0, 1, 2}, {0, 1, 3}}};
    const auto c = stress::classify_faces(g, Vec3(0, 0, -1));
    EXPECT_EQ(c.degenerate, 1u);
    EXPECT_EQ(c.inverted, 0u);  // (0,1,3) faces +z, the centre is below it
    const auto c_above = stress::classify_faces(g, Vec3(0, 0, 1));
    EXPECT_EQ(c_above.inverted, 1u);
}

TEST(StressChecks, CgalFindsInterpenetratingTetrahedra) {
    const auto a = corner_tetrahedron();
    EXPECT_EQ(stress::count_self_intersections(a), 0u);
    EXPECT_EQ(stress::count_self_intersections(merged(a, shifted(a, Vec3(5, 0, 0)))), 0u);
    EXPECT_GT(stress::count_self_intersections(merged(a, shifted(a, Vec3(0.2, 0.2, 0.2)))), 0u);
}

TEST(StressChecks, RadialErrorOfAKnownPoint) {
    const double x = 1.0 + 1e-10;
    const std::vector<Vec3> points{{x, 0, 0}, {0, -1, 0}};
    // x − 1 is exact in double (Sterbenz), and ‖(x, 0, 0)‖ = x; the long double evaluation of
    // √(x²) is good to about 2^-64.
    EXPECT_NEAR(stress::max_relative_radial_error(points, core::Sphere{}), x - 1.0, 1e-18);
    const std::vector<Vec3> far{{1e6 + 3.0, 1e6, 1e6}};
    EXPECT_DOUBLE_EQ(stress::max_relative_radial_error(far, core::Sphere{{1e6, 1e6, 1e6}, 2.0}),
                     0.5);
}

TEST(StressChecks, MinAngleOfThe345Triangle) {
    const Geometry g{{{0, 0, 0}, {4, 0, 0}, {0, 3, 0}}, {{0, 1, 2}}};
    EXPECT_NEAR(stress::min_angle_degrees(g), std::atan2(3.0, 4.0) * 180.0 / M_PI, 1e-12);
}

TEST(StressRotation, IsARotation) {
    for (int k = 1; k <= 5; ++k) {
        const auto m = stress::random_rotation(7, k);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                double dot = 0;
                for (int l = 0; l < 3; ++l) dot += m[3 * i + l] * m[3 * j + l];
                EXPECT_NEAR(dot, i == j ? 1.0 : 0.0, 1e-15);
            }
        const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                           m[2] * (m[3] * m[7] - m[4] * m[6]);
        EXPECT_NEAR(det, 1.0, 1e-15);
    }
    EXPECT_NE(stress::random_rotation(7, 1), stress::random_rotation(7, 2));
    EXPECT_EQ(stress::random_rotation(7, 1), stress::random_rotation(7, 1));
}

TEST(StressRun, DoubleMidpointOnTheUnitSphereKeepsEveryInvariantWithoutErrorGrowth) {
    auto o = one_config(subdiv::Scheme::midpoint, shapes::Base::tetrahedron, 1.0, Vec3(0, 0, 0),
                        100'000);
    o.rotations = 1;
    const auto report = stress::run_stress(o);
    ASSERT_EQ(report.configs.size(), 2u);  // unrotated and one rotation
    for (const auto& c : report.configs) {
        // 4 · 4^L ≤ 100 000 up to L = 7 (65 536 faces).
        ASSERT_EQ(c.levels.size(), 8u) << c.placement.name();
        EXPECT_EQ(c.deepest_stable, 7) << c.next_failure;
        EXPECT_NE(c.next_failure.find("--max-faces"), std::string::npos) << c.next_failure;
        for (const auto& l : c.levels) {
            EXPECT_EQ(l.faces, 4ull << (2 * l.level));
            EXPECT_EQ(l.vertices, 2 + 2ull * (1ull << (2 * l.level)));  // V = F/2 + 2
            EXPECT_EQ(l.euler, 2);
            // A fixed bound at every level: the error of one projection, not a growing sum.
            EXPECT_LE(l.radial_eps, 4.0) << "level " << l.level;
            EXPECT_EQ(l.degenerate, 0u);
            EXPECT_EQ(l.inverted, 0u);
            EXPECT_TRUE(l.old_vertices_kept);
            EXPECT_TRUE(l.deterministic);
            if (l.faces <= 2000) {
                EXPECT_EQ(l.self_intersections, 0);
            }
        }
    }
}

TEST(StressRun, LevelsAreTheMeshesSubdivideMakes) {
    // A second implementation of the level loop: subdivide() from the same placed base.
    const auto o = one_config(subdiv::Scheme::incenter, shapes::Base::octahedron, 1e6,
                              Vec3(1e6, 1e6, 1e6), 2000);
    const auto report = stress::run_stress(o);
    ASSERT_EQ(report.configs.size(), 1u);
    const subdiv::SphereProjection project(core::Sphere{{1e6, 1e6, 1e6}, 1e6});
    for (const auto& l : report.configs[0].levels) {
        auto mesh = shapes::octahedron();
        for (auto v : mesh.vertices())
            mesh.set_point(v, project(Vec3(1e6, 1e6, 1e6) + 1e6 * mesh.point(v)));
        subdiv::subdivide(mesh, subdiv::Scheme::incenter, l.level, project);
        EXPECT_EQ(stress::mesh_hash(mesh), l.hash) << "level " << l.level;
    }
}

TEST(StressRun, SameBytesOnOneAndOnTwoThreads) {
    stress::StressOptions o;
    o.bases = {shapes::Base::tetrahedron};
    o.radii = {1.0};
    o.centres = {{1e6, 1e6, 1e6}};
    o.rotations = 1;
    o.max_faces = 3000;
    o.threads = 1;
    const auto one = stress::run_stress(o);
    o.threads = 2;
    const auto two = stress::run_stress(o);
    EXPECT_EQ(one.threads_second, 2);
    EXPECT_EQ(two.threads_second, 1);
    ASSERT_EQ(one.configs.size(), two.configs.size());
    for (std::size_t i = 0; i < one.configs.size(); ++i) {
        ASSERT_EQ(one.configs[i].levels.size(), two.configs[i].levels.size());
        for (std::size_t l = 0; l < one.configs[i].levels.size(); ++l) {
            EXPECT_EQ(one.configs[i].levels[l].hash, two.configs[i].levels[l].hash);
            EXPECT_TRUE(one.configs[i].levels[l].deterministic);
            EXPECT_TRUE(two.configs[i].levels[l].deterministic);
        }
    }
}

TEST(StressRun, FloatRoundingOfTheBaseIsHalfAnUlpPerCoordinate) {
    auto o = one_config(subdiv::Scheme::midpoint, shapes::Base::icosahedron, 1.0, Vec3(0, 0, 0),
                        20);
    o.precisions = {stress::Precision::single, stress::Precision::double_};
    const auto report = stress::run_stress(o);
    ASSERT_EQ(report.configs.size(), 2u);
    const auto& l0 = report.configs[0].levels.at(0);
    // Coordinates in [−1, 1] round to float within half an ulp ≤ eps/2 each: ‖Δ‖ ≤ √3/2 eps.
    EXPECT_GT(l0.divergence_eps, 0.0);
    EXPECT_LE(l0.divergence_eps, std::sqrt(3.0) / 2.0);
    EXPECT_EQ(l0.divergence_eps, report.configs[1].levels.at(0).divergence_eps);
}

TEST(StressRun, TinyFloatSphereFarAwayIsReportedUnstableAtLevelZero) {
    // Float spacing near 1e6 is 2^-4 = 0.0625, far more than the radius 1e-6: every base vertex
    // rounds onto the centre, so every face is degenerate.
    ASSERT_EQ(static_cast<float>(1e6 + 1e-6), 1e6f);
    auto o = one_config(subdiv::Scheme::midpoint, shapes::Base::tetrahedron, 1e-6,
                        Vec3(1e6, 1e6, 1e6), 1000);
    o.precisions = {stress::Precision::single};
    const auto report = stress::run_stress(o);
    ASSERT_EQ(report.configs.size(), 1u);
    const auto& c = report.configs[0];
    EXPECT_EQ(c.deepest_stable, -1);
    ASSERT_FALSE(c.levels.empty());
    EXPECT_EQ(c.levels[0].degenerate, 4u);
    EXPECT_NE(c.next_failure.find("level 0"), std::string::npos) << c.next_failure;
    EXPECT_NE(c.next_failure.find("degenerate"), std::string::npos) << c.next_failure;
}

TEST(StressRun, OneToThreeSplitsThinTheirTriangles) {
    // The 1→3 schemes degrade by nature: they keep every old edge and split each old corner in
    // two, so the smallest angle falls at every level (and the report must show it).
    for (auto scheme : {subdiv::Scheme::centroid, subdiv::Scheme::incenter}) {
        const auto r = stress::run_stress(one_config(scheme, shapes::Base::tetrahedron, 1.0,
                                                     Vec3(0, 0, 0), 30'000));
        const auto& levels = r.configs.at(0).levels;
        ASSERT_GE(levels.size(), 8u);
        for (std::size_t l = 1; l < levels.size(); ++l)
            EXPECT_LT(levels[l].min_angle_deg, levels[l - 1].min_angle_deg) << "level " << l;
    }
}

TEST(StressRun, BadOptionsAreRejected) {
    stress::StressOptions o;
    o.radii = {0.0};
    EXPECT_THROW(stress::run_stress(o), core::InvalidInput);
    o = {};
    o.radii = {std::numeric_limits<double>::infinity()};
    EXPECT_THROW(stress::run_stress(o), core::InvalidInput);
    o = {};
    o.centres = {{std::nan(""), 0, 0}};
    EXPECT_THROW(stress::run_stress(o), core::InvalidInput);
    o = {};
    o.schemes.clear();
    EXPECT_THROW(stress::run_stress(o), core::InvalidInput);
    o = {};
    o.threads = 0;
    EXPECT_THROW(stress::run_stress(o), core::InvalidInput);
    o = {};
    o.precisions = {stress::Precision::single, stress::Precision::single};
    EXPECT_THROW(stress::run_stress(o), core::InvalidInput);
    EXPECT_THROW(stress::parse_precision("half"), core::InvalidInput);
}
