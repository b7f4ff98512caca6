#include "subdivkit/sphere/error_table.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace subdivkit;
using shapes::Base;
using subdiv::Scheme;
using V = OpenMesh::Vec3d;

namespace {

/// Least distance from the origin to triangle abc, by minimising over a barycentric grid
/// refined around the best sample (independent of the closest-point formula the table used):
/// 5 × 5 samples at step 1/2 (the first round reaches every corner from a), the step halved
/// 40 times, to 2⁻⁴¹. The distance is convex on the triangle, so a search that loses the
/// minimum can only report a larger distance, and the comparison below fails: a coarser
/// search can make this test fail, never pass wrongly. (It was 17 × 17 samples, 36 rounds:
/// ten times the work for the same agreement, 13 s of each test under ASan.)
double least_distance(const V& a, const V& b, const V& c) {
    double best = std::min({a.norm(), b.norm(), c.norm()});
    double u0 = 0, v0 = 0, step = 1.0 / 2;
    for (int round = 0; round < 40; ++round) {
        double bu = u0, bv = v0;
        for (int i = -2; i <= 2; ++i)
            for (int j = -2; j <= 2; ++j) {
                const double u = std::clamp(u0 + i * step, 0.0, 1.0);
                const double v = std::clamp(v0 + j * step, 0.0, 1.0 - u);
                const double d = (a + u * (b - a) + v * (c - a)).norm();
                if (d < best) {
                    best = d;
                    bu = u;
                    bv = v;
                }
            }
        u0 = bu;
        v0 = bv;
        step /= 2;
    }
    return best;
}

sphere::LevelError measured(Scheme scheme, Base base, int level) {
    auto m = shapes::make_solid<core::TriMesh>(base);
    subdiv::subdivide(m, scheme, level, subdiv::SphereProjection(core::unit_sphere()));
    sphere::LevelError e;
    for (auto f : m.faces()) {
        V p[3];
        int k = 0;
        for (auto v : m.fv_range(f)) p[k++] = m.point(v);
        e.radial = std::max(e.radial, 1.0 - least_distance(p[0], p[1], p[2]));
        const V n = OpenMesh::cross(p[1] - p[0], p[2] - p[0]).normalized();
        for (const auto& q : p)
            e.normal_deg = std::max(e.normal_deg,
                                    std::acos(std::min(1.0, OpenMesh::dot(n, q.normalized()))) *
                                        180.0 / std::numbers::pi);
    }
    return e;
}

}  // namespace

TEST(LevelErrorTable, LevelZeroIsOneMinusTheInradius) {
    // Inradius / circumradius: tetrahedron 1/3, octahedron 1/√3, icosahedron
    // √((5 + 2√5)/15). The facet angle at a corner is the angle between the face's normal and
    // the corner: cos θ = inradius.
    const double ico = std::sqrt((5 + 2 * std::sqrt(5.0)) / 15);
    const std::pair<Base, double> cases[] = {{Base::tetrahedron, 1.0 / 3},
                                             {Base::octahedron, 1 / std::sqrt(3.0)},
                                             {Base::icosahedron, ico}};
    for (const auto& [base, inradius] : cases) {
        const auto e = sphere::level_error(Scheme::midpoint, base, 0);
        EXPECT_NEAR(e.radial, 1 - inradius, 1e-15) << shapes::to_string(base);
        EXPECT_NEAR(e.normal_deg, std::acos(inradius) * 180 / std::numbers::pi, 1e-12);
        EXPECT_FALSE(e.estimated);
    }
}

namespace {
// One test per scheme (about 15 s each under ASan), so that ctest -j spreads them.
void expect_table_matches_the_generated_meshes(Scheme scheme) {
    for (Base base : {Base::tetrahedron, Base::octahedron, Base::icosahedron})
        for (int level = 0; level <= (scheme == Scheme::midpoint ? 4 : 5); ++level) {
            SCOPED_TRACE(testing::Message() << subdiv::to_string(scheme) << " "
                                            << shapes::to_string(base) << " " << level);
            const auto want = measured(scheme, base, level);
            const auto got = sphere::level_error(scheme, base, level);
            EXPECT_NEAR(got.radial, want.radial, 1e-9 * want.radial);
            EXPECT_NEAR(got.normal_deg, want.normal_deg, 1e-7);
        }
}
}  // namespace

TEST(LevelErrorTable, TableMatchesTheGeneratedMidpointMeshes) {
    expect_table_matches_the_generated_meshes(Scheme::midpoint);
}
TEST(LevelErrorTable, TableMatchesTheGeneratedCentroidMeshes) {
    expect_table_matches_the_generated_meshes(Scheme::centroid);
}
TEST(LevelErrorTable, TableMatchesTheGeneratedIncenterMeshes) {
    expect_table_matches_the_generated_meshes(Scheme::incenter);
}

TEST(LevelErrorTable, MidpointExtrapolationFollowsTheMeasuredAsymptote) {
    for (Base base : {Base::tetrahedron, Base::octahedron, Base::icosahedron}) {
        const auto e8 = sphere::level_error(Scheme::midpoint, base, 8);
        const auto e9 = sphere::level_error(Scheme::midpoint, base, 9);
        EXPECT_NEAR(e8.radial / e9.radial, 4.0, 4e-3);
        EXPECT_NEAR(e8.normal_deg / e9.normal_deg, 2.0, 2e-3);
        const auto e12 = sphere::level_error(Scheme::midpoint, base, 12);
        EXPECT_TRUE(e12.estimated);
        EXPECT_DOUBLE_EQ(e12.radial, e9.radial / 64);
    }
    // The 1→3 schemes never split the base's edges: the error stops falling after level 1.
    EXPECT_EQ(sphere::level_error(Scheme::centroid, Base::octahedron, 30).radial,
              sphere::level_error(Scheme::centroid, Base::octahedron, 1).radial);
}

TEST(ChooseRefinement, PicksTheFewestFacesThatMeetThePixelTarget) {
    const std::vector<Base> bases{Base::tetrahedron, Base::octahedron, Base::icosahedron};
    const std::vector<Scheme> schemes{Scheme::midpoint, Scheme::centroid, Scheme::incenter};
    for (double pixels : {64.0, 256.0, 1080.0, 4096.0}) {
        const auto c = sphere::choose_refinement(
            {.max_radial = {}, .max_normal_deg = {}, .pixels = pixels}, bases, schemes, 15);
        SCOPED_TRACE(testing::Message()
                     << pixels << " px: " << shapes::to_string(c.base) << " " << c.level);
        // Half a pixel: the silhouette error r·radial·(pixels / 2r) must be under 0.5.
        EXPECT_LT(c.error.radial * pixels / 2, 0.5);
        // Nothing with fewer faces meets it (checked by brute force over the table).
        for (Base b : bases)
            for (Scheme s : schemes)
                for (int level = 0; level <= 15; ++level) {
                    const auto& d = shapes::solid_data(b);
                    const auto f = subdiv::refined_counts(s,
                                                          {d.vertices.size(),
                                                           core::genus0_edges(d.vertices.size(),
                                                                              d.triangles.size()),
                                                           d.triangles.size()},
                                                          level)
                                       .faces;
                    if (f < c.faces) {
                        EXPECT_GE(sphere::level_error(s, b, level).radial * pixels, 1.0);
                    }
                }
    }
}

TEST(ChooseRefinement, MeetsEveryConstraintAtOnce) {
    const auto c =
        sphere::choose_refinement({.max_radial = 1e-2, .max_normal_deg = 1.0, .pixels = {}},
                                  {Base::octahedron}, {Scheme::midpoint}, 15);
    EXPECT_LT(c.error.radial, 1e-2);
    EXPECT_LT(c.error.normal_deg, 1.0);
    EXPECT_GE(sphere::level_error(Scheme::midpoint, Base::octahedron, c.level - 1).normal_deg, 1.0);
}

TEST(ChooseRefinement, RejectsBadOrUnreachableTargets) {
    EXPECT_THROW(sphere::choose_refinement({.max_radial = 0.0, .max_normal_deg = {}, .pixels = {}},
                                           {Base::octahedron}, {Scheme::midpoint}, 10),
                 core::InvalidInput);
    EXPECT_THROW(sphere::choose_refinement({.max_radial = {}, .max_normal_deg = {}, .pixels = -3},
                                           {Base::octahedron}, {Scheme::midpoint}, 10),
                 core::InvalidInput);
    // The 1→3 schemes cannot get under 0.29 from the octahedron at any level.
    EXPECT_THROW(sphere::choose_refinement({.max_radial = 0.1, .max_normal_deg = {}, .pixels = {}},
                                           {Base::octahedron}, {Scheme::centroid}, 15),
                 core::InvalidInput);
    EXPECT_THROW(sphere::choose_refinement({.max_radial = 1e-9, .max_normal_deg = {}, .pixels = {}},
                                           {Base::octahedron}, {Scheme::midpoint}, 5),
                 core::InvalidInput);
}
