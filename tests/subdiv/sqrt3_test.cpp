#include "subdivkit/subdiv/sqrt3.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/shapes/solids.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace subdivkit;

template <class Mesh>
class Sqrt3 : public ::testing::Test {};
using MeshTypes = ::testing::Types<core::TriMesh, core::TriMeshF>;
TYPED_TEST_SUITE(Sqrt3, MeshTypes);

// One step on the tetrahedron (V 4, E 6, F 4): V + F = 8 vertices, E + 3F = 18 edges, 12 faces;
// the 4 old corners keep valence 3 and the 4 centres have valence 6. No two old corners are
// joined any more: every old edge now joins two face centres.
TYPED_TEST(Sqrt3, OneStepOnTheTetrahedron) {
    auto m = shapes::tetrahedron<TypeParam>();
    subdiv::sqrt3_refine(m, subdiv::SphereProjection());
    EXPECT_EQ(m.n_vertices(), 8u);
    EXPECT_EQ(m.n_edges(), 18u);
    EXPECT_EQ(m.n_faces(), 12u);
    EXPECT_TRUE(core::is_closed_manifold(m));
    EXPECT_EQ(core::euler_characteristic(m), 2);
    EXPECT_GT(core::signed_volume(m), 0.0);
    for (auto v : m.vertices()) {
        EXPECT_EQ(m.valence(v), v.idx() < 4 ? 3u : 6u) << "vertex " << v.idx();
        EXPECT_NEAR(core::to_vec3d(m.point(v)).norm(), 1.0, 1e-7) << "vertex " << v.idx();
    }
    for (auto e : m.edges()) {
        const int a = m.to_vertex_handle(m.halfedge_handle(e, 0)).idx();
        const int b = m.to_vertex_handle(m.halfedge_handle(e, 1)).idx();
        EXPECT_FALSE(a < 4 && b < 4) << "old edge " << a << "-" << b << " was not flipped";
    }
}

// Kobbelt's ternary refinement: two steps split every old triangle into 9; the face count is
// 9ⁿ·F after 2n steps, the mesh stays closed, old vertices never move.
TYPED_TEST(Sqrt3, TwoStepsAreOneToNine) {
    const auto base = shapes::icosahedron<TypeParam>();
    auto m = base;
    subdiv::sqrt3_subdivide(m, 4, subdiv::SphereProjection());
    EXPECT_EQ(m.n_faces(), 20u * 81u);
    EXPECT_EQ(core::euler_characteristic(m), 2);
    EXPECT_TRUE(core::is_closed_manifold(m));
    for (auto v : base.vertices()) EXPECT_EQ(m.point(v), base.point(v));
    for (auto v : m.vertices()) EXPECT_LE(m.valence(v), 6u);
}

// Flat input, no projector: new vertices are the exact centroids of the old faces.
TYPED_TEST(Sqrt3, NewVerticesAreTheCentroidsWithoutProjection) {
    auto m = test::triangulated_cube<TypeParam>();
    const auto base = m;
    subdiv::sqrt3_refine(m);
    for (auto f : base.faces()) {
        OpenMesh::Vec3d c(0.0);
        for (auto v : base.fv_range(f)) c += core::to_vec3d(base.point(v)) / 3.0;
        const auto p = core::to_vec3d(
            m.point(typename TypeParam::VertexHandle(int(base.n_vertices()) + f.idx())));
        EXPECT_NEAR((p - c).norm(), 0.0, 1e-7) << "face " << f.idx();
    }
}

// With boundary: boundary edges stay; interior edges flip. The open 1×1 patch has one
// interior edge (the diagonal), which after the step joins the two triangle centres.
TYPED_TEST(Sqrt3, BoundaryEdgesAreNotFlipped) {
    auto m = test::grid_patch<TypeParam>(1);
    subdiv::sqrt3_refine(m);
    EXPECT_EQ(m.n_faces(), 6u);
    EXPECT_EQ(core::count_boundary_halfedges(m), 4u);
    bool diagonal_found = false;
    for (auto eh : m.edges()) {
        const int a = m.to_vertex_handle(m.halfedge_handle(eh, 0)).idx();
        const int b = m.to_vertex_handle(m.halfedge_handle(eh, 1)).idx();
        if ((a == 4 && b == 5) || (a == 5 && b == 4)) diagonal_found = true;
    }
    EXPECT_TRUE(diagonal_found);
}

TEST(Sqrt3Errors, RejectsNegativeLevelsAndLeavesEmptyMeshes) {
    auto m = shapes::tetrahedron();
    EXPECT_THROW(subdiv::sqrt3_subdivide(m, -1), core::InvalidInput);
    core::TriMesh empty;
    EXPECT_NO_THROW(subdiv::sqrt3_subdivide(empty, 2));
    EXPECT_EQ(empty.n_faces(), 0u);
}
