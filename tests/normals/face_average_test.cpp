#include "subdivkit/normals/face_average.h"

#include "subdivkit/core/error.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace subdivkit;
using normals::Weighting;

namespace {

double angle(const OpenMesh::Vec3d& a, const OpenMesh::Vec3d& b) {
    return std::atan2(OpenMesh::cross(a, b).norm(), OpenMesh::dot(a, b));
}

core::TriMesh sphere(subdiv::Scheme s, int level) {
    auto m = shapes::icosahedron();
    subdiv::subdivide(m, s, level, subdiv::SphereProjection());
    return m;
}

}  // namespace

TEST(FaceNormals, RightTriangleFacesPlusZ) {
    const auto n = normals::face_normals(test::right_triangle<core::TriMesh>());
    ASSERT_EQ(n.size(), 1u);
    EXPECT_EQ(n[0], OpenMesh::Vec3d(0, 0, 1));
}

TEST(VertexNormals, FlatPatchGivesPlusZForEveryWeighting) {
    const auto m = test::grid_patch<core::TriMesh>();
    for (auto w : {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max})
        for (const auto& n : normals::vertex_normals(m, w))
            EXPECT_NEAR((n - OpenMesh::Vec3d(0, 0, 1)).norm(), 0, 1e-15);
}

// On a symmetric solid every vertex sees its faces symmetrically: all weightings are exact.
TEST(VertexNormals, RegularSolidsAreExactForEveryWeighting) {
    for (auto b :
         {shapes::Base::tetrahedron, shapes::Base::octahedron, shapes::Base::icosahedron}) {
        const auto m = shapes::make_solid(b);
        for (auto w : {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max}) {
            const auto n = normals::vertex_normals(m, w);
            for (auto v : m.vertices()) EXPECT_LT(angle(n[v.idx()], m.point(v)), 1e-15);
        }
    }
}

// The angular error of each weighting against the true normal on subdivided spheres shrinks
// with the edge length h. On irregular neighbourhoods (the projected midpoint meshes have
// unequal triangles around every vertex) face averaging is only first-order, O(h) (Meek &
// Walton 2000), so one midpoint level deeper (h halves) must cut the worst error about 2×.
TEST(VertexNormals, ErrorAgainstTheTrueNormalShrinksWithLevel) {
    for (auto w : {Weighting::uniform, Weighting::area, Weighting::angle}) {
        double prev = 0;
        for (int level = 3; level <= 6; ++level) {
            const auto m = sphere(subdiv::Scheme::midpoint, level);
            const auto n = normals::vertex_normals(m, w);
            double worst = 0;
            for (auto v : m.vertices()) worst = std::max(worst, angle(n[v.idx()], m.point(v)));
            if (level > 3) {
                EXPECT_LT(worst, prev / 1.8) << normals::to_string(w) << " level " << level;
            }
            prev = worst;
        }
    }
}

// Max (1999): the weights are exact when the vertex's neighbours lie on a common sphere through
// the vertex. Every vertex of a sphere mesh qualifies, whatever the scheme or irregularity.
TEST(VertexNormals, MaxWeightsAreExactOnSphereMeshes) {
    for (auto s : {subdiv::Scheme::midpoint, subdiv::Scheme::centroid, subdiv::Scheme::incenter}) {
        const auto m = sphere(s, 3);
        const auto n = normals::vertex_normals(m, Weighting::max);
        double worst = 0;
        for (auto v : m.vertices()) worst = std::max(worst, angle(n[v.idx()], m.point(v)));
        EXPECT_LT(worst, 1e-12) << subdiv::to_string(s);
    }
}

TEST(VertexNormals, MaxWeightsExactForRandomNeighboursOnASphere) {
    // A vertex at the north pole of a unit sphere centred at (0,0,-1) ... its neighbours at
    // random points of the same sphere, fanned in angular order: the normal must be +z.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> polar(0.2, 0.9), jitter(-0.3, 0.3);
    core::TriMesh m;
    const OpenMesh::Vec3d c(0, 0, -1);
    auto apex = m.add_vertex(c + OpenMesh::Vec3d(0, 0, 1));
    std::vector<core::TriMesh::VertexHandle> ring;
    const int k = 7;
    for (int i = 0; i < k; ++i) {
        const double phi = 2 * M_PI * (i + 0.5 + jitter(rng)) / k, th = polar(rng);
        ring.push_back(m.add_vertex(c + OpenMesh::Vec3d(std::sin(th) * std::cos(phi),
                                                        std::sin(th) * std::sin(phi),
                                                        std::cos(th))));
    }
    for (int i = 0; i < k; ++i) m.add_face(apex, ring[i], ring[(i + 1) % k]);
    const auto n = normals::vertex_normals(m, Weighting::max);
    EXPECT_LT(angle(n[apex.idx()], {0, 0, 1}), 1e-13);
    const auto u = normals::vertex_normals(m, Weighting::uniform);
    EXPECT_GT(angle(u[apex.idx()], {0, 0, 1}), 1e-4);  // the irregular fan fools plain averaging
}

TEST(VertexNormals, DegenerateFacesGiveNoNaN) {
    core::TriMesh m;
    using P = core::TriMesh::Point;
    auto a = m.add_vertex(P(0, 0, 0)), b = m.add_vertex(P(1, 0, 0)), c = m.add_vertex(P(2, 0, 0));
    auto d = m.add_vertex(P(1, 1, 0));
    m.add_face(a, b, d);
    m.add_face(a, c, b);  // collinear: zero area
    for (auto w : {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max}) {
        const auto n = normals::vertex_normals(m, w);
        for (const auto& x : n)
            for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(x[i]));
        EXPECT_NEAR((n[d.idx()] - OpenMesh::Vec3d(0, 0, 1)).norm(), 0, 1e-15);
        EXPECT_EQ(n[c.idx()], OpenMesh::Vec3d(0, 0, 0));  // only a degenerate face touches c
    }
}

TEST(AnalyticNormals, AreRadialOnAnOffCentreSphere) {
    const core::Sphere s{{1, 2, 3}, 2};
    auto m = shapes::octahedron();
    for (auto v : m.vertices()) m.set_point(v, s.center + s.radius * m.point(v));
    subdiv::subdivide(m, subdiv::Scheme::midpoint, 2, subdiv::SphereProjection(s));
    const auto n = normals::analytic_normals(m, subdiv::SphereProjection(s));
    for (auto v : m.vertices()) {
        EXPECT_NEAR(n[v.idx()].norm(), 1.0, 1e-15);
        EXPECT_LT(angle(n[v.idx()], m.point(v) - s.center), 1e-15);
    }
}

TEST(Weighting, NamesRoundTrip) {
    for (auto w : {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max})
        EXPECT_EQ(normals::parse_weighting(normals::to_string(w)), w);
    EXPECT_THROW(normals::parse_weighting("cotan"), core::InvalidInput);
}
