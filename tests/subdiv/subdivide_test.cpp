#include "subdivkit/subdiv/subdivide.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/shapes/solids.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

using namespace subdivkit;
using shapes::Base;
using subdiv::Scheme;

namespace {

std::uint64_t base_faces(Base b) {
    return b == Base::tetrahedron ? 4 : b == Base::octahedron ? 8 : 20;
}

template <class Mesh>
void check_sphere_level(Scheme scheme, Base base, int level) {
    SCOPED_TRACE(testing::Message() << subdiv::to_string(scheme) << " " << shapes::to_string(base)
                                    << " level " << level);
    auto mesh = shapes::make_solid<Mesh>(base);
    subdiv::subdivide(mesh, scheme, level, subdiv::SphereProjection(core::unit_sphere()));
    const std::uint64_t f =
        base_faces(base) *
        static_cast<std::uint64_t>(std::pow(scheme == Scheme::midpoint ? 4 : 3, level));
    ASSERT_EQ(mesh.n_faces(), f);
    ASSERT_EQ(mesh.n_vertices(), 2 + f / 2);
    ASSERT_EQ(mesh.n_edges(), 3 * f / 2);
    EXPECT_TRUE(core::is_closed_manifold(mesh));
    EXPECT_EQ(core::euler_characteristic(mesh), 2);
    EXPECT_GT(core::signed_volume(mesh), 0.0);
    // Every face is outward: its normal agrees with the direction to its centroid.
    int inward = 0;
    core::for_each_triangle(mesh, "outward", [&](auto, const auto& corner) {
        const auto a = core::to_vec3d(mesh.point(corner[0]));
        const auto b = core::to_vec3d(mesh.point(corner[1]));
        const auto c = core::to_vec3d(mesh.point(corner[2]));
        if (OpenMesh::dot(OpenMesh::cross(b - a, c - a), a + b + c) <= 0) ++inward;
    });
    EXPECT_EQ(inward, 0);
    // On the sphere within a few units in the last place of the working precision.
    using S = typename Mesh::Point::value_type;
    const double tol = 4 * test::ulp_of<S>(1.0);
    double worst = 0;
    for (auto v : mesh.vertices())
        worst = std::max(worst, std::abs(core::to_vec3d(mesh.point(v)).norm() - 1.0));
    EXPECT_LE(worst, tol);
    // Deterministic: a second run gives bit-identical points and connectivity.
    auto again = shapes::make_solid<Mesh>(base);
    subdiv::subdivide(again, scheme, level, subdiv::SphereProjection(core::unit_sphere()));
    for (auto v : mesh.vertices()) ASSERT_EQ(mesh.point(v), again.point(v));
    for (auto h : mesh.halfedges()) {
        ASSERT_EQ(mesh.to_vertex_handle(h), again.to_vertex_handle(h));
        ASSERT_EQ(mesh.next_halfedge_handle(h), again.next_halfedge_handle(h));
    }
}

}  // namespace

class SphereLevels : public ::testing::TestWithParam<std::tuple<Scheme, Base>> {};

TEST_P(SphereLevels, DoubleMeshIsAClosedSphereAtEveryLevel) {
    const auto [scheme, base] = GetParam();
    for (int level = 0; level <= (scheme == Scheme::midpoint ? 5 : 6); ++level)
        check_sphere_level<core::TriMesh>(scheme, base, level);
}

TEST_P(SphereLevels, FloatMeshIsAClosedSphereAtEveryLevel) {
    const auto [scheme, base] = GetParam();
    for (int level = 0; level <= (scheme == Scheme::midpoint ? 5 : 6); ++level)
        check_sphere_level<core::TriMeshF>(scheme, base, level);
}

INSTANTIATE_TEST_SUITE_P(
    AllSchemesAndBases, SphereLevels,
    ::testing::Combine(::testing::Values(Scheme::midpoint, Scheme::centroid, Scheme::incenter),
                       ::testing::Values(Base::tetrahedron, Base::octahedron, Base::icosahedron)),
    [](const auto& param_info) {
        return std::string(subdiv::to_string(std::get<0>(param_info.param))) + "_" +
               std::string(shapes::to_string(std::get<1>(param_info.param)));
    });

TEST(Subdivide, MatchesRepeatedKernelCalls) {
    auto a = shapes::icosahedron();
    auto b = a;
    subdiv::subdivide(a, Scheme::incenter, 3, subdiv::SphereProjection());
    for (int i = 0; i < 3; ++i) subdiv::incenter_1to3(b, subdiv::SphereProjection());
    for (auto v : a.vertices()) EXPECT_EQ(a.point(v), b.point(v));
}

TEST(Subdivide, OldVerticesNeverMove) {
    auto m = shapes::tetrahedron();
    subdiv::subdivide(m, Scheme::midpoint, 4, subdiv::SphereProjection());
    const auto& d = shapes::tetrahedron_data();
    for (int v = 0; v < 4; ++v) EXPECT_EQ(m.point(m.vertex_handle(v)), d.vertices[v]);
}

TEST(Subdivide, NegativeLevelIsRejected) {
    auto m = shapes::tetrahedron();
    EXPECT_THROW(subdiv::subdivide(m, Scheme::midpoint, -1), core::InvalidInput);
}

TEST(Subdivide, LevelBeyondIntHandlesIsRejectedBeforeAllocating) {
    auto m = shapes::tetrahedron();
    EXPECT_THROW(subdiv::subdivide(m, Scheme::midpoint, 15), core::InvalidInput);
    EXPECT_THROW(subdiv::subdivide(m, Scheme::centroid, 40), core::InvalidInput);
    EXPECT_EQ(m.n_faces(), 4u);
}

TEST(Subdivide, ProjectorFailingAtADeepLevelRestoresTheInput) {
    auto m = shapes::octahedron();
    const auto before = m;
    int calls = 0;
    const auto fails_late = [&calls](const OpenMesh::Vec3d& p) {
        if (++calls > 100) throw core::InvalidInput("late failure");
        return p / p.norm();
    };
    EXPECT_THROW(subdiv::subdivide(m, Scheme::midpoint, 4, fails_late), core::InvalidInput);
    EXPECT_EQ(m.n_faces(), before.n_faces());
    for (auto v : m.vertices()) EXPECT_EQ(m.point(v), before.point(v));
}

TEST(Subdivide, SphereOffCentreAndScaled) {
    const core::Sphere s{{1e3, -2e3, 5e2}, 1e-3};
    auto m = shapes::icosahedron();
    for (auto v : m.vertices()) m.set_point(v, s.center + m.point(v) * s.radius);
    subdiv::subdivide(m, Scheme::centroid, 4, subdiv::SphereProjection(s));
    // Points are stored in absolute coordinates (|p| ≈ 2236), so the best any method can do is
    // a few ulps of the coordinates: ulp(2236) ≈ 4.5e-13, i.e. 4.5e-10 relative to the radius.
    const double tol = 4 * test::ulp_of<double>(s.center.norm());
    for (auto v : m.vertices()) EXPECT_NEAR((m.point(v) - s.center).norm(), s.radius, tol);
}

TEST(RefinedCounts, MatchClosedForms) {
    const subdiv::Counts tet{4, 6, 4};
    for (int l = 0; l < 12; ++l) {
        const auto c = subdiv::refined_counts(Scheme::midpoint, tet, l);
        EXPECT_EQ(c.faces, 4ull << (2 * l));
        EXPECT_EQ(c.vertices, 2 + c.faces / 2);
        const auto d = subdiv::refined_counts(Scheme::incenter, tet, l);
        EXPECT_EQ(d.edges, 3 * d.faces / 2);
    }
    EXPECT_EQ(subdiv::refined_counts(Scheme::midpoint, tet, 200).faces, UINT64_MAX);
}
