#include "subdivkit/normals/face_average.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/cpu.h"
#include "subdivkit/core/error.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"
#include "support/avx2_choice.h"
#include "support/meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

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

namespace {

/// The flat arrays of `mesh` that vertex_normals_uniform reads: double points, and the index
/// triples core::to_indexed_buffers writes (face order, circulator order).
struct FlatMesh {
    std::vector<core::Vec3> points;
    std::vector<std::uint32_t> triangles;
};

FlatMesh flat_of(const core::TriMesh& mesh) {
    return {core::points_of(mesh), core::to_indexed_buffers(mesh).indices};
}

bool same_bits(const std::vector<core::Vec3>& a, const std::vector<core::Vec3>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(core::Vec3)) == 0);
}

/// An independent reference: the same average in long double, from the points and triangles.
std::vector<std::array<long double, 3>> uniform_reference(const FlatMesh& m) {
    std::vector<std::array<long double, 3>> sum(m.points.size(), {0, 0, 0});
    for (std::size_t t = 0; t < m.triangles.size(); t += 3) {
        std::array<long double, 3> p[3];
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j) p[k][j] = m.points[m.triangles[t + k]][j];
        const long double e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
        const long double e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
        const long double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                  e1[0] * e2[1] - e1[1] * e2[0]};
        const long double len = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        if (!(len > 0)) continue;
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j) sum[m.triangles[t + k]][j] += c[j] / len;
    }
    for (auto& n : sum) {
        const long double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (auto& x : n) x = len > 0 ? x / len : 0;
    }
    return sum;
}

}  // namespace

// The connectivity-free averages are the halfedge ones bit for bit (every weighting), on
// spheres of both schemes and every base and on a cube, and the uniform one within 10⁻¹⁵ of
// a long double computation of the same average.
TEST(VertexNormalsUniform, IsTheMeshVersionBitForBitAndAgreesWithLongDouble) {
    std::vector<std::pair<std::string, core::TriMesh>> meshes;
    for (auto base :
         {shapes::Base::tetrahedron, shapes::Base::octahedron, shapes::Base::icosahedron})
        for (auto scheme : {subdiv::Scheme::midpoint, subdiv::Scheme::centroid})
            for (int level : {0, 2, 5}) {
                auto m = shapes::make_solid<core::TriMesh>(base);
                subdiv::subdivide(m, scheme, level, subdiv::SphereProjection());
                meshes.emplace_back(std::string(shapes::to_string(base)) + " " +
                                        std::string(subdiv::to_string(scheme)) + " " +
                                        std::to_string(level),
                                    std::move(m));
            }
    meshes.emplace_back("cube", test::triangulated_cube<core::TriMesh>());
    for (const auto& [name, mesh] : meshes) {
        SCOPED_TRACE(name);
        const FlatMesh flat = flat_of(mesh);
        const auto got = normals::vertex_normals_uniform(flat.points, flat.triangles);
        EXPECT_TRUE(same_bits(got, normals::vertex_normals(mesh, Weighting::uniform)));
        for (auto w : {Weighting::area, Weighting::angle, Weighting::max})
            EXPECT_TRUE(same_bits(normals::vertex_normals(flat.points, flat.triangles, w),
                                  normals::vertex_normals(mesh, w)))
                << normals::to_string(w);
        const auto ref = uniform_reference(flat);
        ASSERT_EQ(ref.size(), got.size());
        long double worst = 0;
        for (std::size_t v = 0; v < got.size(); ++v)
            for (int j = 0; j < 3; ++j)
                worst = std::max(worst, std::abs(static_cast<long double>(got[v][j]) - ref[v][j]));
        EXPECT_LT(worst, 1e-15L);
    }
}

// Negative controls: the bit comparison is not vacuous. The same triangles with their corners
// rotated (the same faces mathematically) or listed in another order give other bits
// somewhere, while still agreeing with the reference to rounding.
TEST(VertexNormalsUniform, CornerOrderAndFaceOrderChangeTheBits) {
    auto mesh = shapes::icosahedron();
    subdiv::subdivide(mesh, subdiv::Scheme::midpoint, 4, subdiv::SphereProjection());
    const FlatMesh flat = flat_of(mesh);
    const auto want = normals::vertex_normals(mesh, Weighting::uniform);
    FlatMesh rotated = flat;
    for (std::size_t t = 0; t < rotated.triangles.size(); t += 3)
        std::rotate(rotated.triangles.begin() + static_cast<std::ptrdiff_t>(t),
                    rotated.triangles.begin() + static_cast<std::ptrdiff_t>(t + 1),
                    rotated.triangles.begin() + static_cast<std::ptrdiff_t>(t + 3));
    EXPECT_FALSE(same_bits(normals::vertex_normals_uniform(rotated.points, rotated.triangles),
                           want));
    FlatMesh reversed = flat;
    const std::size_t nt = reversed.triangles.size() / 3;
    for (std::size_t t = 0; t < nt / 2; ++t)
        for (int k = 0; k < 3; ++k)
            std::swap(reversed.triangles[3 * t + k], reversed.triangles[3 * (nt - 1 - t) + k]);
    const auto rev = normals::vertex_normals_uniform(reversed.points, reversed.triangles);
    EXPECT_FALSE(same_bits(rev, want));
    for (std::size_t v = 0; v < rev.size(); ++v) EXPECT_LT((rev[v] - want[v]).norm(), 1e-15);
}

TEST(VertexNormalsUniform, RejectsBadArrays) {
    const std::vector<core::Vec3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const std::vector<std::uint32_t> ok{0, 1, 2}, short_by_one{0, 1}, out_of_range{0, 1, 3};
    const auto n = normals::vertex_normals_uniform(points, ok);
    for (const auto& v : n) EXPECT_EQ(v, core::Vec3(0, 0, 1));
    EXPECT_THROW(normals::vertex_normals_uniform(points, short_by_one), core::InvalidInput);
    EXPECT_THROW(normals::vertex_normals_uniform(points, out_of_range), core::InvalidInput);
    // A vertex no face uses gets (0, 0, 0), as in vertex_normals.
    const std::vector<core::Vec3> four{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};
    EXPECT_EQ(normals::vertex_normals_uniform(four, ok)[3], core::Vec3(0.0));
}

namespace {

using Avx2Choice = test::ScopedAvx2<normals::detail::force_avx2>;

/// Arrays whose faces exercise every lane and tail: random points, some faces of zero area
/// (a repeated corner, three collinear points), corners shared by neighbouring faces of one
/// group, and face counts that are not multiples of 2 or 4.
FlatMesh awkward_arrays(std::size_t faces, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> coord(-1.0, 1.0);
    FlatMesh m;
    for (int v = 0; v < 40; ++v) m.points.emplace_back(coord(rng), coord(rng), coord(rng));
    m.points.emplace_back(0.0, 0.0, 0.0);
    m.points.emplace_back(1.0, 1.0, 1.0);
    m.points.emplace_back(2.0, 2.0, 2.0);  // 40, 41, 42: collinear
    std::uniform_int_distribution<std::uint32_t> vertex(0, 39);
    for (std::size_t f = 0; f < faces; ++f) {
        std::uint32_t t[3] = {vertex(rng), vertex(rng), vertex(rng)};
        if (f % 7 == 3) t[2] = t[0];                       // zero area: a repeated corner
        if (f % 11 == 5) t[0] = 40, t[1] = 41, t[2] = 42;  // zero area: collinear
        m.triangles.insert(m.triangles.end(), t, t + 3);
    }
    return m;
}

}  // namespace

// AVX2 (four faces a step) and SSE2 (two) give the bits of the scalar loop, which is the
// halfedge version's (above): the same IEEE operations lane by lane. Checked on spheres and on
// awkward arrays of every length up to 13 and some longer ones. Control: one coordinate 1 ulp
// off changes the bits on either lane width, so the comparison can fail.
TEST(VertexNormalsUniform, Avx2AndSse2GiveTheSameBits) {
    if (!core::cpu_has_avx2()) {
        EXPECT_THROW(normals::detail::force_avx2(true), core::InvalidInput);
        EXPECT_NO_THROW(normals::detail::force_avx2(std::nullopt));
        return;
    }
    std::vector<FlatMesh> cases;
    for (std::size_t n = 0; n <= 13; ++n) cases.push_back(awkward_arrays(n, unsigned(n)));
    for (std::size_t n : {100u, 257u, 1001u}) cases.push_back(awkward_arrays(n, unsigned(n)));
    cases.push_back(flat_of(sphere(subdiv::Scheme::midpoint, 4)));
    cases.push_back(flat_of(sphere(subdiv::Scheme::centroid, 3)));
    for (std::size_t i = 0; i < cases.size(); ++i) {
        SCOPED_TRACE(i);
        const FlatMesh& m = cases[i];
        std::vector<core::Vec3> wide, narrow;
        {
            Avx2Choice on(true);
            wide = normals::vertex_normals_uniform(m.points, m.triangles);
        }
        {
            Avx2Choice off(false);
            narrow = normals::vertex_normals_uniform(m.points, m.triangles);
        }
        EXPECT_TRUE(same_bits(wide, narrow));
        for (const auto& n : wide)
            for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(n[k]));
        if (m.triangles.size() < 300) continue;  // a few faces may absorb 1 ulp
        // The control: the first non-degenerate face's corner moved by 1 ulp in x.
        FlatMesh moved = m;
        core::Vec3& p = moved.points[moved.triangles[0]];
        p[0] = std::nextafter(p[0], 2.0);
        for (const bool avx2 : {true, false}) {
            Avx2Choice choice(avx2);
            EXPECT_FALSE(same_bits(normals::vertex_normals_uniform(moved.points, moved.triangles),
                                   wide))
                << "avx2 " << avx2;
        }
    }
}

// The float version rounds the double normals (as core::to_indexed_buffers does), for every
// weighting; out of the wrong size, and a bad index anywhere in a group of four faces or in
// the tail, are rejected on either lane width.
TEST(VertexNormalsUniform, FloatOutputAndBadIndicesOnEveryLaneWidth) {
    const FlatMesh m = flat_of(sphere(subdiv::Scheme::midpoint, 2));
    for (auto w : {Weighting::uniform, Weighting::area, Weighting::angle, Weighting::max}) {
        const auto d = normals::vertex_normals(m.points, m.triangles, w);
        std::vector<float> f(3 * m.points.size());
        normals::vertex_normals(m.points, m.triangles, w, f);
        for (std::size_t v = 0; v < d.size(); ++v)
            for (int k = 0; k < 3; ++k)
                EXPECT_EQ(f[3 * v + std::size_t(k)], static_cast<float>(d[v][k]));
        std::vector<float> short_out(3 * m.points.size() - 1);
        EXPECT_THROW(normals::vertex_normals(m.points, m.triangles, w, short_out),
                     core::InvalidInput);
    }
    std::vector<bool> widths{false};
    if (core::cpu_has_avx2()) widths.push_back(true);
    const std::size_t nf = m.triangles.size() / 3;  // 80: groups of four, then none left
    for (const bool avx2 : widths)
        for (const std::size_t bad :
             {std::size_t{0}, std::size_t{5}, std::size_t{3 * 42 + 2}, m.triangles.size() - 1}) {
            Avx2Choice choice(avx2);
            FlatMesh broken = m;
            broken.triangles[bad] = static_cast<std::uint32_t>(m.points.size());
            FlatMesh odd = broken;  // 79 faces: a tail after the groups
            odd.triangles.resize(3 * (nf - 1));
            try {
                normals::vertex_normals_uniform(broken.points, broken.triangles);
                ADD_FAILURE() << "no throw for index " << bad;
            } catch (const core::InvalidInput& e) {
                EXPECT_NE(std::string(e.what()).find("triangle " + std::to_string(bad / 3) + " "),
                          std::string::npos)
                    << e.what();
            }
            if (bad < odd.triangles.size()) {
                EXPECT_THROW(normals::vertex_normals_uniform(odd.points, odd.triangles),
                             core::InvalidInput);
            }
        }
}
