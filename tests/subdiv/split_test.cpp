#include "subdivkit/subdiv/split.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/shapes/solids.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

using namespace subdivkit;
using subdiv::SphereProjection;

namespace {

template <class Mesh>
std::vector<OpenMesh::Vec3d> corners(const Mesh& m, int f) {
    std::vector<OpenMesh::Vec3d> out;
    for (auto v : m.fv_range(typename Mesh::FaceHandle(f)))
        out.push_back(core::to_vec3d(m.point(v)));
    return out;
}

void expect_near(const OpenMesh::Vec3d& a, const OpenMesh::Vec3d& b, double tol) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], tol) << "component " << k;
}

}  // namespace

template <class Mesh>
class SplitKernel : public ::testing::Test {};
using MeshTypes = ::testing::Types<core::TriMesh, core::TriMeshF>;
TYPED_TEST_SUITE(SplitKernel, MeshTypes);

//        C (0,3)
//        |\           |BC| = 5, |CA| = 3, |AB| = 4, perimeter 12
//        | \          incenter  = (5A + 3B + 4C)/12 = (1, 1)   (inradius 1)
//        |  \         centroid  = (4/3, 1)
//        A---B (4,0)  midpoints = (2, 0), (2, 1.5), (0, 1.5)
TYPED_TEST(SplitKernel, OneTriangleByTheIncenter) {
    auto m = test::right_triangle<TypeParam>();
    subdiv::incenter_1to3(m);
    ASSERT_EQ(m.n_vertices(), 4u);
    ASSERT_EQ(m.n_faces(), 3u);
    expect_near(core::to_vec3d(m.point(m.vertex_handle(3))), {1, 1, 0}, 1e-6);
    EXPECT_NO_THROW(core::require_triangle_manifold(m, "test"));
    EXPECT_EQ(core::count_boundary_halfedges(m), 3u);
    // The incenter is equidistant (inradius 1) from the three sides: here y = 0 and x = 0.
    const auto i = core::to_vec3d(m.point(m.vertex_handle(3)));
    EXPECT_NEAR(i[0], 1.0, 1e-6);
    EXPECT_NEAR(i[1], 1.0, 1e-6);
}

TYPED_TEST(SplitKernel, OneTriangleByTheCentroid) {
    auto m = test::right_triangle<TypeParam>();
    subdiv::centroid_1to3(m);
    ASSERT_EQ(m.n_faces(), 3u);
    expect_near(core::to_vec3d(m.point(m.vertex_handle(3))), {4.0 / 3.0, 1, 0}, 1e-6);
    // Children are (v_k, v_k+1, centre), counter-clockwise like the parent (normal +z), and
    // child k's halfedge starts at the parent's k-th corner.
    for (int f = 0; f < 3; ++f) {
        const auto c = corners(m, f);
        EXPECT_GT(OpenMesh::cross(c[1] - c[0], c[2] - c[0])[2], 0.0) << "child " << f;
        EXPECT_EQ(std::count(c.begin(), c.end(), core::to_vec3d(m.point(m.vertex_handle(3)))), 1);
        const auto start = m.from_vertex_handle(m.halfedge_handle(m.face_handle(f)));
        EXPECT_LT(start.idx(), 3);
    }
}

TYPED_TEST(SplitKernel, OneTriangleByTheMidpoints) {
    auto m = test::right_triangle<TypeParam>();
    subdiv::midpoint_1to4(m);
    ASSERT_EQ(m.n_vertices(), 6u);
    ASSERT_EQ(m.n_faces(), 4u);
    ASSERT_EQ(m.n_edges(), 9u);
    std::set<std::array<double, 2>> got, want = {{2, 0}, {2, 1.5}, {0, 1.5}};
    for (int v = 3; v < 6; ++v) {
        const auto p = core::to_vec3d(m.point(m.vertex_handle(v)));
        got.insert({p[0], p[1]});
    }
    EXPECT_EQ(got, want);
    // Four children of area 6/4 each, all counter-clockwise.
    for (int f = 0; f < 4; ++f) {
        const auto c = corners(m, f);
        EXPECT_DOUBLE_EQ(0.5 * OpenMesh::cross(c[1] - c[0], c[2] - c[0])[2], 1.5) << f;
    }
    // The middle child (index 3) has only new vertices.
    for (auto v : m.fv_range(m.face_handle(3))) EXPECT_GE(v.idx(), 3);
    EXPECT_EQ(core::count_boundary_halfedges(m), 6u);
    EXPECT_NO_THROW(core::require_triangle_manifold(m, "test"));
}

TYPED_TEST(SplitKernel, TetrahedronLevelOneMidpointsAreNormalisedEdgeMidpoints) {
    auto m = shapes::tetrahedron<TypeParam>();
    subdiv::midpoint_1to4(m, SphereProjection(core::unit_sphere()));
    ASSERT_EQ(m.n_vertices(), 10u);
    ASSERT_EQ(m.n_faces(), 16u);
    // For unit vectors p, q of the regular tetrahedron p·q = −1/3, so |p + q| = 2/√3 and the
    // projected midpoint is (p + q)·√3/2.
    const auto& d = shapes::tetrahedron_data();
    const double tol = std::is_same_v<TypeParam, core::TriMeshF> ? 1e-7 : 1e-15;
    std::set<std::pair<int, int>> edges;
    for (int v = 4; v < 10; ++v) {
        // The new vertex of old edge e = v − 4; find which original pair it came from by
        // checking it against every pair.
        const auto p = core::to_vec3d(m.point(m.vertex_handle(v)));
        int matches = 0;
        for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j)
                if ((p - (d.vertices[i] + d.vertices[j]) * (std::sqrt(3.0) / 2.0)).norm() <
                    10 * tol) {
                    ++matches;
                    edges.insert({i, j});
                }
        EXPECT_EQ(matches, 1) << "vertex " << v;
    }
    EXPECT_EQ(edges.size(), 6u);  // one new vertex per edge, no duplicates
    EXPECT_TRUE(core::is_closed_manifold(m));
    EXPECT_GT(core::signed_volume(m), 0.0);
}

TYPED_TEST(SplitKernel, CubeWithoutProjectionKeepsItsSurface) {
    for (int scheme = 0; scheme < 3; ++scheme) {
        auto m = test::triangulated_cube<TypeParam>();
        if (scheme == 0) subdiv::midpoint_1to4(m);
        if (scheme == 1) subdiv::centroid_1to3(m);
        if (scheme == 2) subdiv::incenter_1to3(m);
        EXPECT_EQ(m.n_faces(), scheme == 0 ? 48u : 36u);
        EXPECT_TRUE(core::is_closed_manifold(m));
        EXPECT_NEAR(core::signed_volume(m), 8.0, 1e-5);
        for (auto v : m.vertices()) {
            const auto p = core::to_vec3d(m.point(v));
            const double linf = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
            EXPECT_NEAR(linf, 1.0, 1e-6) << "vertex " << v.idx() << " left the cube surface";
        }
    }
}

TYPED_TEST(SplitKernel, OpenPatchKeepsItsBoundary) {
    auto m = test::grid_patch<TypeParam>();
    subdiv::midpoint_1to4(m);
    EXPECT_EQ(m.n_faces(), 72u);
    EXPECT_EQ(core::count_boundary_halfedges(m), 24u);
    EXPECT_NO_THROW(core::require_triangle_manifold(m, "test"));
    // Boundary vertices still point at their outgoing boundary halfedge.
    for (auto v : m.vertices()) {
        const auto p = core::to_vec3d(m.point(v));
        const bool on_rim = p[0] == 0 || p[0] == 3 || p[1] == 0 || p[1] == 3;
        EXPECT_EQ(m.is_boundary(v), on_rim) << "vertex " << v.idx();
    }
    EXPECT_EQ(core::euler_characteristic(m), 1);
    subdiv::incenter_1to3(m);
    EXPECT_EQ(core::count_boundary_halfedges(m), 24u);
    EXPECT_NO_THROW(core::require_triangle_manifold(m, "test"));
}

TYPED_TEST(SplitKernel, UserProjectorIsApplied) {
    auto m = shapes::octahedron<TypeParam>();
    int calls = 0;
    const auto onto_radius_two = [&calls](const OpenMesh::Vec3d& p) {
        ++calls;
        return p * (2.0 / p.norm());
    };
    subdiv::midpoint_1to4(m, onto_radius_two);
    EXPECT_EQ(calls, 12);
    for (int v = 6; v < 18; ++v) EXPECT_NEAR(m.point(m.vertex_handle(v)).norm(), 2.0, 1e-6);
}

// -- errors leave the mesh unchanged ------------------------------------------------------

template <class Mesh>
void expect_same(const Mesh& a, const Mesh& b) {
    ASSERT_EQ(a.n_vertices(), b.n_vertices());
    ASSERT_EQ(a.n_edges(), b.n_edges());
    ASSERT_EQ(a.n_faces(), b.n_faces());
    for (auto v : a.vertices()) {
        const auto p = a.point(v), q = b.point(v);
        for (int k = 0; k < 3; ++k)
            if (!(std::isnan(p[k]) && std::isnan(q[k]))) {
                EXPECT_EQ(p[k], q[k]);
            }
    }
    for (auto h : a.halfedges()) {
        EXPECT_EQ(a.next_halfedge_handle(h), b.next_halfedge_handle(h));
        EXPECT_EQ(a.to_vertex_handle(h), b.to_vertex_handle(h));
    }
}

TYPED_TEST(SplitKernel, ZeroPerimeterTriangleIsRejectedByTheIncenter) {
    TypeParam m;
    using P = typename TypeParam::Point;
    auto a = m.add_vertex(P(1, 1, 1)), b = m.add_vertex(P(1, 1, 1)), c = m.add_vertex(P(1, 1, 1));
    m.add_face(a, b, c);
    const auto before = m;
    EXPECT_THROW(subdiv::incenter_1to3(m), core::InvalidInput);
    expect_same(m, before);
    EXPECT_NO_THROW(subdiv::centroid_1to3(m));  // the centroid is defined
}

TYPED_TEST(SplitKernel, VertexAtTheProjectionCentreIsRejected) {
    TypeParam m;
    using P = typename TypeParam::Point;
    // The midpoint of the edge from (−1,0,0) to (1,0,0) is the sphere's centre.
    auto a = m.add_vertex(P(-1, 0, 0)), b = m.add_vertex(P(1, 0, 0)), c = m.add_vertex(P(0, 1, 0));
    m.add_face(a, b, c);
    const auto before = m;
    EXPECT_THROW(subdiv::midpoint_1to4(m, SphereProjection(core::unit_sphere())),
                 core::InvalidInput);
    expect_same(m, before);
}

TYPED_TEST(SplitKernel, NonFiniteCoordinateIsRejected) {
    auto m = shapes::tetrahedron<TypeParam>();
    m.set_point(m.vertex_handle(2),
                typename TypeParam::Point(std::numeric_limits<float>::quiet_NaN(), 0, 0));
    const auto before = m;
    EXPECT_THROW(subdiv::midpoint_1to4(m), core::InvalidInput);
    EXPECT_THROW(subdiv::centroid_1to3(m), core::InvalidInput);
    expect_same(m, before);
}

TYPED_TEST(SplitKernel, NonManifoldVertexIsRejected) {
    TypeParam m;
    using P = typename TypeParam::Point;
    auto o = m.add_vertex(P(0, 0, 0));
    auto a = m.add_vertex(P(1, 0, 0)), b = m.add_vertex(P(0, 1, 0));
    auto c = m.add_vertex(P(-1, 0, 0)), d = m.add_vertex(P(0, -1, 0));
    m.add_face(o, a, b);
    m.add_face(o, c, d);
    const auto before = m;
    EXPECT_THROW(subdiv::midpoint_1to4(m), core::TopologyError);
    EXPECT_THROW(subdiv::incenter_1to3(m), core::TopologyError);
    expect_same(m, before);
}

TYPED_TEST(SplitKernel, ThrowingUserProjectorLeavesMeshUnchanged) {
    auto m = shapes::icosahedron<TypeParam>();
    const auto before = m;
    int calls = 0;
    const auto flaky = [&calls](const OpenMesh::Vec3d& p) {
        if (++calls == 7) throw std::runtime_error("no");
        return p;
    };
    EXPECT_THROW(subdiv::midpoint_1to4(m, flaky), std::runtime_error);
    expect_same(m, before);
}

TEST(SplitKernelPoly, QuadFaceIsRejected) {
    auto m = test::unit_quad();
    EXPECT_THROW(subdiv::midpoint_1to4(m), core::TopologyError);
    EXPECT_THROW(subdiv::centroid_1to3(m), core::TopologyError);
    EXPECT_EQ(m.n_faces(), 1u);
    EXPECT_EQ(m.n_vertices(), 4u);
}

TEST(SplitKernelPoly, TrianglePolyMeshIsAccepted) {
    OpenMesh::PolyMesh_ArrayKernelT<core::DoubleTraits> m;
    using P = core::TriMesh::Point;
    auto a = m.add_vertex(P(0, 0, 0)), b = m.add_vertex(P(4, 0, 0)), c = m.add_vertex(P(0, 3, 0));
    m.add_face(std::vector{a, b, c});
    subdiv::incenter_1to3(m);
    EXPECT_EQ(m.n_faces(), 3u);
    EXPECT_NEAR((m.point(m.vertex_handle(3)) - P(1, 1, 0)).norm(), 0.0, 1e-15);
}

TEST(SplitKernelMesh, EmptyMeshIsUnchanged) {
    core::TriMesh m;
    subdiv::midpoint_1to4(m);
    subdiv::incenter_1to3(m);
    EXPECT_EQ(m.n_vertices(), 0u);
}
