#include "subdivkit/subdiv/adaptive.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"
#include "support/conformity.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <type_traits>

using namespace subdivkit;
using subdiv::CandidateFace;
using subdiv::SphereProjection;

namespace {

// A reproducible "random" selector: a face is picked when a hash of its corners falls under
// `fraction`, so the choice depends on the geometry only (not on the order of evaluation).
struct HashSelector {
    double fraction = 0.3;
    std::uint64_t seed = 1;
    bool operator()(const CandidateFace& f) const {
        std::uint64_t h = seed * 0x9E3779B97F4A7C15ull;
        for (const auto& p : f.corners)
            for (int k = 0; k < 3; ++k) {
                const auto q = static_cast<std::int64_t>(std::llround(p[k] * 1e6));
                h ^= static_cast<std::uint64_t>(q) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
            }
        h ^= h >> 33;
        h *= 0xff51afd7ed558ccdull;
        h ^= h >> 33;
        return static_cast<double>(h % 1000003) / 1000003.0 < fraction;
    }
};

// Selects faces whose centroid has x > threshold (a refined half, a coarse half).
struct HalfSpace {
    double threshold = 0.0;
    bool operator()(const CandidateFace& f) const {
        return (f.corners[0][0] + f.corners[1][0] + f.corners[2][0]) / 3.0 > threshold;
    }
};

template <class Mesh>
std::set<std::array<double, 3>> point_set(const Mesh& m) {
    std::set<std::array<double, 3>> out;
    for (auto v : m.vertices()) {
        const auto p = core::to_vec3d(m.point(v));
        out.insert({p[0], p[1], p[2]});
    }
    return out;
}

// Each face as its corner positions, rotated so that the smallest corner comes first.
template <class Mesh>
std::multiset<std::array<double, 9>> face_set(const Mesh& m) {
    std::multiset<std::array<double, 9>> out;
    for (auto f : m.faces()) {
        std::array<std::array<double, 3>, 3> c;
        int k = 0;
        for (auto v : m.fv_range(f)) {
            const auto p = core::to_vec3d(m.point(v));
            c[k++] = {p[0], p[1], p[2]};
        }
        const int first = static_cast<int>(std::min_element(c.begin(), c.end()) - c.begin());
        std::array<double, 9> key;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) key[3 * i + j] = c[(first + i) % 3][j];
        out.insert(key);
    }
    return out;
}

// Tolerance for comparing points with the uniform kernel's: exact for double meshes; one float
// ulp for float meshes (observed: 1-ulp differences in the rounded midpoints, depending on how
// the compiler vectorises the header-instantiated projection at -O2 and above).
template <class Mesh>
constexpr double point_tolerance = std::is_same_v<typename Mesh::Point::value_type, float> ? 2.5e-7
                                                                                           : 0.0;

template <class Mesh>
void expect_points_within(const Mesh& adaptive, const Mesh& uniform, const std::string& what) {
    const auto all = point_set(uniform);
    for (const auto& p : point_set(adaptive)) {
        if (all.contains(p)) continue;
        double best = 1e9;
        for (const auto& q : all)
            best = std::min(best, std::max({std::abs(p[0] - q[0]), std::abs(p[1] - q[1]),
                                            std::abs(p[2] - q[2])}));
        EXPECT_LE(best, point_tolerance<Mesh>)
            << what << ": (" << p[0] << ", " << p[1] << ", " << p[2] << ") is not a uniform vertex";
    }
}

template <class Mesh>
double min_angle_deg(const Mesh& m) {
    double worst = 180.0;
    for (auto f : m.faces()) {
        OpenMesh::Vec3d c[3];
        int k = 0;
        for (auto v : m.fv_range(f)) c[k++] = core::to_vec3d(m.point(v));
        for (int i = 0; i < 3; ++i) {
            const auto a = c[(i + 1) % 3] - c[i], b = c[(i + 2) % 3] - c[i];
            worst = std::min(worst, std::acos(std::clamp(
                                        OpenMesh::dot(a, b) / (a.norm() * b.norm()), -1.0, 1.0)) *
                                        180.0 / std::numbers::pi);
        }
    }
    return worst;
}

template <class Mesh>
void expect_conforming_sphere(const Mesh& m, const std::string& what) {
    const auto c = test::check_conformity(m, {.geometric_t_junctions = false});
    EXPECT_TRUE(c.ok()) << what << ": " << c.summary();
    EXPECT_EQ(c.euler, 2) << what;
    EXPECT_GT(c.signed_volume, 0.0) << what;
}

}  // namespace

template <class Mesh>
class Adaptive : public ::testing::Test {};
using MeshTypes = ::testing::Types<core::TriMesh, core::TriMeshF>;
TYPED_TEST_SUITE(Adaptive, MeshTypes);

// The smallest closure: one face of the tetrahedron split 1→4 by hand-picked selection. Its
// three neighbours each get one split edge and are bisected (green): 4 + 3·2 = 10 faces,
// 4 + 3 vertices, and the three new vertices lie at the edge midpoints (no projection).
//
//          c                 each neighbour (x, y, z) with its edge {x, y} split at m
//         / \                becomes (x, m, z) and (m, y, z)
//      mca---mbc
//       / \ / \              .
//      a---mab--b
TYPED_TEST(Adaptive, OneRedFaceClosesItsNeighboursGreen) {
    auto m = shapes::tetrahedron<TypeParam>();
    const auto base = m;
    const auto first =
        core::to_vec3d(m.point(m.from_vertex_handle(m.halfedge_handle(m.face_handle(0)))));
    const auto stats = subdiv::adaptive_midpoint(
        m, [&](const CandidateFace& f) { return f.level == 0 && f.corners[0] == first; }, {},
        {.max_level = 1});
    EXPECT_EQ(stats.selected, 1u);
    EXPECT_EQ(stats.forced, 0u);
    EXPECT_EQ(stats.green, 3u);
    EXPECT_EQ(m.n_vertices(), 7u);
    EXPECT_EQ(m.n_faces(), 10u);
    for (auto v : base.vertices()) EXPECT_EQ(m.point(v), base.point(v)) << "old vertex moved";
    const auto c = test::check_conformity(m);
    EXPECT_TRUE(c.ok()) << c.summary();
    EXPECT_EQ(c.euler, 2);
    EXPECT_NEAR(c.signed_volume, core::signed_volume(base), 1e-6);  // unprojected: the same solid
}

// Selecting everything up to level L gives exactly the uniform level L: same triangles, same
// points (the red pattern is the uniform 1→4 pattern).
TYPED_TEST(Adaptive, SelectingEverythingIsTheUniformLevel) {
    for (int level = 0; level <= 3; ++level) {
        auto adaptive = shapes::icosahedron<TypeParam>();
        auto uniform = adaptive;
        const SphereProjection sphere;
        const auto stats = subdiv::adaptive_midpoint(adaptive,
                                                     [](const CandidateFace&) { return true; },
                                                     sphere, {.max_level = level});
        subdiv::subdivide(uniform, subdiv::Scheme::midpoint, level, sphere);
        EXPECT_EQ(stats.green, 0u);
        EXPECT_EQ(stats.forced, 0u);
        EXPECT_EQ(stats.deepest, level);
        EXPECT_EQ(adaptive.n_faces(), uniform.n_faces());
        EXPECT_EQ(adaptive.n_vertices(), uniform.n_vertices());
        expect_points_within(adaptive, uniform, "level " + std::to_string(level));
        if (point_tolerance<TypeParam> == 0.0) {
            EXPECT_EQ(face_set(adaptive), face_set(uniform)) << "level " << level;
        }
    }
}

// Partial refinement: every vertex is a vertex of the uniform level (midpoints are shared and
// placed exactly as the uniform kernel does), the mesh is conforming, and no angle is much below
// half the uniform mesh's smallest (green faces are halves of uniform faces, never split again).
TYPED_TEST(Adaptive, PartialRefinementUsesTheUniformVerticesAndKeepsItsAngles) {
    const SphereProjection sphere;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        auto m = shapes::icosahedron<TypeParam>();
        auto uniform = m;
        const auto stats = subdiv::adaptive_midpoint(m, HashSelector{0.4, seed}, sphere,
                                                     {.max_level = 4});
        subdiv::subdivide(uniform, subdiv::Scheme::midpoint, 4, sphere);
        EXPECT_GT(stats.selected, 0u);
        EXPECT_LE(stats.deepest, 4);
        EXPECT_LT(m.n_faces(), uniform.n_faces());
        expect_conforming_sphere(m, "seed " + std::to_string(seed));
        expect_points_within(m, uniform, "seed " + std::to_string(seed));
        // Measured 0.458 of the uniform minimum (green halves; midpoints on the sphere): bound 0.44.
        EXPECT_GE(min_angle_deg(m), 0.44 * min_angle_deg(uniform)) << "seed " << seed;
    }
}

// Without projection, hanging midpoints would lie exactly on the coarse edges: the geometric
// T-junction search finds none, on closed meshes and on a mesh with boundary.
TYPED_TEST(Adaptive, UnprojectedRefinementHasNoTJunctions) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        auto cube = test::triangulated_cube<TypeParam>();
        const double volume = core::signed_volume(cube);
        subdiv::adaptive_midpoint(cube, HashSelector{0.35, seed}, {}, {.max_level = 5});
        const auto c = test::check_conformity(cube);
        EXPECT_TRUE(c.ok()) << "seed " << seed << ": " << c.summary();
        EXPECT_EQ(c.t_junctions, 0u);
        EXPECT_EQ(c.euler, 2);
        EXPECT_NEAR(c.signed_volume, volume, 1e-5);  // unprojected refinement keeps the solid

        auto patch = test::grid_patch<TypeParam>(3);
        subdiv::adaptive_midpoint(patch, HalfSpace{1.5}, {}, {.max_level = 4});
        const auto p = test::check_conformity(patch, {.closed = false});
        EXPECT_TRUE(p.ok()) << p.summary();
        EXPECT_EQ(p.t_junctions, 0u);
        EXPECT_EQ(p.euler, 1);  // a disc
        EXPECT_TRUE(core::count_boundary_halfedges(patch) > 0u);
    }
}

// The negative control of the conformity check: one face split 1→4 by hand, its neighbours
// left alone, has T-junctions both topologically (unpaired edges) and geometrically.
TYPED_TEST(Adaptive, ConformityCheckRejectsANonConformingSplit) {
    std::vector<OpenMesh::Vec3d> points;
    std::vector<std::array<int, 3>> tris;
    test::corner_triples(test::triangulated_cube<TypeParam>(), points, tris);
    ASSERT_TRUE(test::check_conformity(points, tris).ok());
    const auto t = tris[0];
    int m[3];
    for (int k = 0; k < 3; ++k) {
        points.push_back(0.5 * (points[t[k]] + points[t[(k + 1) % 3]]));
        m[k] = static_cast<int>(points.size() - 1);
    }
    tris[0] = {t[0], m[0], m[2]};
    tris.push_back({t[1], m[1], m[0]});
    tris.push_back({t[2], m[2], m[1]});
    tris.push_back({m[0], m[1], m[2]});
    const auto c = test::check_conformity(points, tris);
    EXPECT_FALSE(c.ok());
    EXPECT_GE(c.t_junctions, 2u);  // the cube face's diagonal and one outer edge (no neighbour
                                   // on the third side: all three sides border other faces)
    // Topology alone (no geometry) catches it too.
    EXPECT_FALSE(test::check_conformity(points, tris, {.geometric_t_junctions = false}).ok());
    // And a flipped face is an orientation error.
    std::vector<std::array<int, 3>> flipped;
    test::corner_triples(test::triangulated_cube<TypeParam>(), points, flipped);
    std::swap(flipped[3][1], flipped[3][2]);
    EXPECT_FALSE(test::check_conformity(points, flipped).ok());
}

// Forced splits: a selector that drives the faces near one point of the sphere deep makes the
// closure refine their surroundings too (neighbours differ by at most one level); the mesh
// stays conforming, graded, and its angles do not degrade with depth.
TYPED_TEST(Adaptive, DeepLocalRefinementIsGraded) {
    const OpenMesh::Vec3d target = OpenMesh::Vec3d(0.3, 0.5, 0.8).normalized();
    const auto near_target = [&](const CandidateFace& f) {
        const auto g = (f.corners[0] + f.corners[1] + f.corners[2]) / 3.0;
        double longest = 0;
        for (int k = 0; k < 3; ++k)
            longest = std::max(longest, (f.corners[(k + 1) % 3] - f.corners[k]).norm());
        return (g - target).norm() < 1.5 * longest;
    };
    auto uniform = shapes::icosahedron<TypeParam>();
    subdiv::subdivide(uniform, subdiv::Scheme::midpoint, 3, SphereProjection());
    const double uniform_min = min_angle_deg(uniform);
    for (int level : {2, 5, 8}) {
        auto m = shapes::icosahedron<TypeParam>();
        const auto stats = subdiv::adaptive_midpoint(m, near_target, SphereProjection(),
                                                     {.max_level = level});
        EXPECT_EQ(stats.deepest, level);
        EXPECT_GT(stats.forced, 0u) << "level " << level;
        expect_conforming_sphere(m, "level " + std::to_string(level));
        // The uniform level 8 has 1.3 M faces; this has a few thousand at most.
        EXPECT_LT(m.n_faces(), 4000u);
        // Measured: 0.458 of the uniform mesh's smallest angle at every depth (a green half
        // of a uniform triangle whose midpoint moved onto the sphere); bound 0.44.
        EXPECT_GE(min_angle_deg(m), 0.44 * uniform_min) << "level " << level;
        // Graded: at any vertex the longest edge is at most a few times the shortest.
        for (auto v : m.vertices()) {
            double lo = 1e9, hi = 0;
            for (auto w : m.vv_range(v)) {
                const double l = (core::to_vec3d(m.point(w)) - core::to_vec3d(m.point(v))).norm();
                lo = std::min(lo, l), hi = std::max(hi, l);
            }
            EXPECT_LT(hi / lo, 4.5) << "vertex " << v.idx();
        }
    }
}

TYPED_TEST(Adaptive, NothingSelectedLeavesTheMesh) {
    auto m = shapes::octahedron<TypeParam>();
    const auto base = m;
    const auto stats = subdiv::adaptive_midpoint(m, [](const CandidateFace&) { return false; });
    EXPECT_EQ(stats.selected, 0u);
    EXPECT_EQ(face_set(m), face_set(base));
    EXPECT_EQ(m.n_vertices(), base.n_vertices());
}

// Strong guarantee: a projector that throws part-way, a selector that throws, and an exceeded
// face budget all leave the mesh exactly as it was.
TYPED_TEST(Adaptive, FailureLeavesTheMeshUnchanged) {
    const auto base = shapes::icosahedron<TypeParam>();
    auto m = base;
    int calls = 0;
    const auto picky = [&](const OpenMesh::Vec3d& p) {
        if (++calls > 40) core::fail<core::InvalidInput>("test projector: no more");
        return p;
    };
    EXPECT_THROW(subdiv::adaptive_midpoint(m, [](const CandidateFace&) { return true; }, picky,
                                           {.max_level = 3}),
                 core::InvalidInput);
    EXPECT_EQ(face_set(m), face_set(base));
    EXPECT_EQ(m.n_vertices(), base.n_vertices());

    EXPECT_THROW(subdiv::adaptive_midpoint(m,
                                           [](const CandidateFace& f) -> bool {
                                               if (f.level == 2)
                                                   throw std::runtime_error("selector failed");
                                               return true;
                                           },
                                           SphereProjection(), {.max_level = 3}),
                 std::runtime_error);
    EXPECT_EQ(face_set(m), face_set(base));

    try {
        subdiv::adaptive_midpoint(m, [](const CandidateFace&) { return true; }, SphereProjection(),
                                  {.max_level = 6, .max_faces = 1000});
        ADD_FAILURE() << "the face budget was not enforced";
    } catch (const core::InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("budget of 1000"), std::string::npos) << e.what();
    }
    EXPECT_EQ(face_set(m), face_set(base));

    EXPECT_THROW(subdiv::adaptive_midpoint(m, HalfSpace{}, {}, {.max_level = -1}),
                 core::InvalidInput);
    auto quad = test::triangulated_cube<OpenMesh::PolyMesh_ArrayKernelT<>>();
    quad.clear();
    std::vector<OpenMesh::PolyMesh_ArrayKernelT<>::VertexHandle> vs;
    for (int i = 0; i < 4; ++i) vs.push_back(quad.add_vertex({float(i & 1), float(i >> 1), 0.f}));
    quad.add_face({vs[0], vs[1], vs[3], vs[2]});
    EXPECT_THROW(subdiv::adaptive_midpoint(quad, HalfSpace{}), core::TopologyError);
}

// 1→3: conforming by construction. F + 2 faces per selected face, V + 1 vertex each, and the
// old edges survive (so a sphere's radial error along them never improves).
// A HintingSelector's hint reaches every child (offered or split by the closure alone), the
// corners' vertex indices name the same point whenever they recur, and a selector that leaves
// hints decides as it would without them: the same mesh as the plain selector. It leaves
// min(level + 1, 255), so a face of level L ≥ 1 sees a hint from 1 (an ancestor offered at
// level 0, then split by the closure only) to L (its parent offered). Negative control: a plain
// selector's faces all see hint 0.
struct LevelHint {
    explicit LevelHint(HashSelector s) : inner(s) {}
    HashSelector inner;
    mutable std::vector<std::array<double, 3>> points;  // per vertex index, as first seen
    mutable int bad_hints = 0, bad_vertices = 0, offered = 0;
    bool operator()(const CandidateFace& f) const {
        ++offered;
        if (f.level >= 1 && (f.hint < 1 || f.hint > f.level)) ++bad_hints;
        for (int k = 0; k < 3; ++k) {
            const auto v = static_cast<std::size_t>(f.vertices[k]);
            const std::array<double, 3> p{f.corners[k][0], f.corners[k][1], f.corners[k][2]};
            if (v >= points.size()) points.resize(v + 1, {NAN, NAN, NAN});
            if (std::isnan(points[v][0])) points[v] = p;
            else if (points[v] != p) ++bad_vertices;
        }
        return inner(f);
    }
    bool operator()(const CandidateFace& f, std::uint8_t& hint) const {
        const bool split = (*this)(f);
        hint = static_cast<std::uint8_t>(std::min(f.level + 1, 255));
        return split;
    }
};
static_assert(subdiv::HintingSelector<LevelHint>);
static_assert(!subdiv::HintingSelector<HashSelector>);

TYPED_TEST(Adaptive, HintsReachTheChildrenAndVerticesAreStable) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        auto hinted = shapes::icosahedron<TypeParam>();
        auto plain = hinted;
        const LevelHint select(HashSelector{0.4, seed});
        subdiv::adaptive_midpoint(hinted, select, SphereProjection(), {.max_level = 5});
        subdiv::adaptive_midpoint(plain, HashSelector{0.4, seed}, SphereProjection(),
                                  {.max_level = 5});
        EXPECT_GT(select.offered, 100) << "seed " << seed;
        EXPECT_EQ(select.bad_hints, 0) << "seed " << seed;
        EXPECT_EQ(select.bad_vertices, 0) << "seed " << seed;
        EXPECT_EQ(face_set(hinted), face_set(plain)) << "seed " << seed;
        expect_conforming_sphere(hinted, "hinted seed " + std::to_string(seed));
    }
    // Negative control: offered as a plain selector (the wrapper hides the two-argument call),
    // the faces of level ≥ 1 see hint 0, which the check counts.
    const LevelHint counted(HashSelector{0.4, 1});
    auto m = shapes::icosahedron<TypeParam>();
    subdiv::adaptive_midpoint(m, [&](const CandidateFace& f) { return counted(f); },
                              SphereProjection(), {.max_level = 5});
    EXPECT_GT(counted.bad_hints, 100);
    EXPECT_EQ(counted.bad_vertices, 0);
}

TYPED_TEST(Adaptive, OneToThreeIsConformingByConstruction) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        auto m = shapes::icosahedron<TypeParam>();
        const auto stats = subdiv::adaptive_1to3(m, subdiv::Centroid{}, HashSelector{0.5, seed},
                                                 SphereProjection(), {.max_level = 4});
        EXPECT_EQ(m.n_faces(), 20u + 2 * stats.selected);
        EXPECT_EQ(m.n_vertices(), 12u + stats.selected);
        expect_conforming_sphere(m, "1to3 seed " + std::to_string(seed));
    }
    auto m = test::triangulated_cube<TypeParam>();
    subdiv::adaptive_1to3(m, subdiv::Incenter{}, HalfSpace{0.2}, {}, {.max_level = 3});
    const auto c = test::check_conformity(m);
    EXPECT_TRUE(c.ok()) << c.summary();
}
