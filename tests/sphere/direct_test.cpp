#include "subdivkit/sphere/direct.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/core/parallel.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"
#include "support/agreement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

using namespace subdivkit;
using shapes::Base;

namespace {

/// The generic path the direct one replays: an OpenMesh double mesh, subdivide, analytic
/// normals, indexed buffers.
core::MeshBuffers generic_sphere(Base base, int level, const core::Sphere& sphere, bool normals) {
    auto mesh = shapes::make_solid<core::TriMesh>(base);
    const bool at_origin = sphere.center == OpenMesh::Vec3d(0, 0, 0);
    for (auto v : mesh.vertices()) {
        const auto p = mesh.point(v) * sphere.radius;
        mesh.set_point(v, at_origin ? p : p + sphere.center);
    }
    const subdiv::SphereProjection project(sphere);
    subdiv::subdivide(mesh, subdiv::Scheme::midpoint, level, project);
    if (!normals) return core::to_indexed_buffers(mesh);
    const auto n = normals::analytic_normals(mesh, project);
    return core::to_indexed_buffers(mesh, n);
}

using test::same_bits;

void expect_identical(const core::MeshBuffers& a, const core::MeshBuffers& b) {
    EXPECT_TRUE(same_bits(a.positions, b.positions)) << "positions differ";
    EXPECT_TRUE(same_bits(a.normals, b.normals)) << "normals differ";
    EXPECT_TRUE(same_bits(a.indices, b.indices)) << "indices differ";
}

/// The agreement the two paths owe each other (support/agreement.h): indices and positions
/// bit for bit, normals within 1 float ulp. Returns how many normal components differ.
std::size_t expect_agreement(const core::MeshBuffers& direct, const core::MeshBuffers& generic) {
    const auto g = test::agreement(direct, generic);
    EXPECT_TRUE(g.same_indices) << "indices differ";
    EXPECT_TRUE(g.same_positions) << "positions differ";
    EXPECT_TRUE(g.same_normal_count) << "normal counts differ";
    EXPECT_LE(g.max_normal_ulps, 1u) << g.normals_differing << " normal components differ";
    return g.normals_differing;
}

std::uint64_t base_faces(Base b) {
    return b == Base::tetrahedron ? 4 : b == Base::octahedron ? 8 : 20;
}

}  // namespace

class DirectSphereLevels : public ::testing::TestWithParam<Base> {};

TEST_P(DirectSphereLevels, AgreesWithTheGenericOperatorToOneFloatUlp) {
    const Base base = GetParam();
    std::size_t differing = 0, components = 0;
    for (int level = 0; level <= 6; ++level) {
        SCOPED_TRACE(testing::Message() << shapes::to_string(base) << " level " << level);
        const auto want = generic_sphere(base, level, core::unit_sphere(), true);
        const auto got = sphere::direct_sphere({.base = base, .level = level});
        differing += expect_agreement(got, want);
        components += got.normals.size();
    }
    // The two normals are the nearest floats to the same exact normal but for rounding-boundary
    // cases: measured, none differ (of 3.3·10⁴, 6.6·10⁴ and 1.6·10⁵ components from the
    // tetrahedron, octahedron and icosahedron); the bound allows 3, 6 and 16.
    RecordProperty("normals_differing", std::to_string(differing));
    EXPECT_LE(double(differing), 1e-4 * double(components));
}

// Negative control: one normal component moved by 2 ulp, or one position by 1 ulp, is caught.
TEST(DirectSphere, AgreementCatchesTwoUlpNormalsAndOneUlpPositions) {
    const auto want = generic_sphere(Base::octahedron, 3, core::unit_sphere(), true);
    auto got = sphere::direct_sphere({.base = Base::octahedron, .level = 3});
    ASSERT_TRUE(test::agreement(got, want).ok());
    auto worse = got;
    float& n = worse.normals[7];
    n = std::nextafter(std::nextafter(n, 2.0f), 2.0f);
    EXPECT_EQ(test::agreement(worse, want).max_normal_ulps, 2u);
    EXPECT_FALSE(test::agreement(worse, want).ok());
    worse = got;
    worse.positions[5] = std::nextafter(worse.positions[5], 2.0f);
    EXPECT_FALSE(test::agreement(worse, want).ok());
    EXPECT_EQ(test::float_ulps(0.0f, -0.0f), 0u);
    EXPECT_EQ(test::float_ulps(-std::numeric_limits<float>::denorm_min(),
                               std::numeric_limits<float>::denorm_min()),
              2u);
}

TEST_P(DirectSphereLevels, TwoThreadsGiveTheSameBitsAsOne) {
    const Base base = GetParam();
    for (int level : {0, 1, 2, 5, 9}) {  // 2 threads are used from 2^17 faces before the last level
        SCOPED_TRACE(testing::Message() << "level " << level);
        const auto one = sphere::direct_sphere({.base = base, .level = level, .threads = 1});
        const auto two = sphere::direct_sphere({.base = base, .level = level, .threads = 2});
        expect_identical(one, two);
    }
}

TEST_P(DirectSphereLevels, IsAClosedManifoldSphereWithTheClosedFormCounts) {
    const Base base = GetParam();
    const int level = 5;
    const auto b = sphere::direct_sphere({.base = base, .level = level});
    const std::uint64_t f = base_faces(base) << (2 * level);
    ASSERT_EQ(b.triangle_count(), f);
    ASSERT_EQ(b.vertex_count(), 2 + f / 2);  // Euler: V − E + F = 2 with E = 3F/2
    // Rebuilt by OpenMesh from the index triples: every triangle must be accepted, and the
    // result closed, outward, and on the sphere to float precision.
    const auto mesh = core::from_arrays<core::TriMesh>(std::span<const float>(b.positions),
                                                       std::span<const std::uint32_t>(b.indices));
    EXPECT_TRUE(core::is_closed_manifold(mesh));
    EXPECT_GT(core::signed_volume(mesh), 0.0);
    for (std::size_t v = 0; v < b.vertex_count(); ++v) {
        const OpenMesh::Vec3d p(b.positions[3 * v], b.positions[3 * v + 1], b.positions[3 * v + 2]);
        const OpenMesh::Vec3d n(b.normals[3 * v], b.normals[3 * v + 1], b.normals[3 * v + 2]);
        ASSERT_NEAR(p.norm(), 1.0, 2e-7) << "vertex " << v;
        ASSERT_NEAR((p - n).norm(), 0.0, 2e-7) << "unit sphere: the normal is the point";
    }
}

INSTANTIATE_TEST_SUITE_P(AllBases, DirectSphereLevels,
                         ::testing::Values(Base::tetrahedron, Base::octahedron, Base::icosahedron),
                         [](const auto& p) { return std::string(shapes::to_string(p.param)); });

TEST(DirectSphere, OffCentreSphereMatchesTheGenericOperator) {
    const core::Sphere s{{1.5, -2.0, 0.25}, 0.75};
    for (int level : {1, 4}) {
        const auto want = generic_sphere(Base::icosahedron, level, s, true);
        const auto got = sphere::direct_sphere(
            {.base = Base::icosahedron, .level = level, .sphere = s, .threads = 2});
        expect_agreement(got, want);
    }
}

TEST(DirectSphere, WithoutNormalsWritesNone) {
    const auto want = generic_sphere(Base::octahedron, 4, core::unit_sphere(), false);
    const auto got =
        sphere::direct_sphere({.base = Base::octahedron, .level = 4, .normals = false});
    EXPECT_TRUE(got.normals.empty());
    expect_identical(got, want);
}

TEST(DirectSphere, ReusedBuffersGiveTheSameResultAtEveryLevel) {
    core::MeshBuffers reused;
    for (int level : {6, 3, 6, 0, 5}) {
        sphere::direct_sphere({.level = level}, reused);
        expect_identical(reused, sphere::direct_sphere({.level = level}));
    }
}

TEST(DirectSphere, SizeIsTheClosedForm) {
    const auto s = sphere::direct_size({.level = 10});
    EXPECT_EQ(s.faces, 4u << 20);
    EXPECT_EQ(s.vertices, 2u + (2u << 20));
    EXPECT_EQ(s.output_bytes, s.vertices * 24 + s.faces * 12);
    EXPECT_LE(s.peak_bytes, s.output_bytes * 13 / 10);
}

TEST(DirectSphere, LimitsAreEnforced) {
    // V = 2 + 2·4^L from the tetrahedron: 4^15 · 2 + 2 < 2³², 4^16 · 2 + 2 is not.
    EXPECT_EQ(sphere::max_direct_level(Base::tetrahedron), 15);
    EXPECT_EQ(sphere::max_direct_level(Base::octahedron), 14);   // V = 2 + 4·4^L
    EXPECT_EQ(sphere::max_direct_level(Base::icosahedron), 14);  // V = 2 + 10·4^L
    EXPECT_THROW(sphere::direct_sphere({.level = -1}), core::InvalidInput);
    EXPECT_THROW(sphere::direct_sphere({.level = 16}), core::InvalidInput);
    EXPECT_THROW(sphere::direct_sphere({.level = 2, .sphere = {{0, 0, 0}, 0.0}}),
                 core::InvalidInput);
    EXPECT_THROW(sphere::direct_sphere({.level = 2, .sphere = {{0, NAN, 0}, 1.0}}),
                 core::InvalidInput);
}

namespace {

/// Forces the direct path's AVX2 on or off for one scope.
struct Avx2Choice {
    explicit Avx2Choice(bool on) { sphere::detail::force_avx2(on); }
    ~Avx2Choice() { sphere::detail::force_avx2(std::nullopt); }
    Avx2Choice(const Avx2Choice&) = delete;
    Avx2Choice& operator=(const Avx2Choice&) = delete;
};

core::MeshBuffers direct_with(bool avx2, const sphere::DirectOptions& opts) {
    const Avx2Choice choice(avx2);
    EXPECT_EQ(sphere::detail::uses_avx2(), avx2);
    return sphere::direct_sphere(opts);
}

}  // namespace

TEST(DirectSphere, Avx2EqualsSse2BitForBit) {
    if (!sphere::detail::cpu_has_avx2()) GTEST_SKIP() << "no AVX2 on this CPU";
    int cases = 0;
    for (const Base base : {Base::tetrahedron, Base::octahedron, Base::icosahedron})
        for (const int level : {0, 1, 2, 3, 6})
            for (const bool normals : {true, false})
                for (const core::Sphere& s :
                     {core::unit_sphere(), core::Sphere{{1.5, -2.0, 0.25}, 0.75}}) {
                    SCOPED_TRACE(testing::Message() << shapes::to_string(base) << " level " << level
                                                    << " normals " << normals);
                    const sphere::DirectOptions opts{
                        .base = base, .level = level, .sphere = s, .normals = normals};
                    expect_identical(direct_with(true, opts), direct_with(false, opts));
                    ++cases;
                }
    // Two threads share the last level from 2¹⁷ faces before it (level 9 from the tetrahedron).
    const sphere::DirectOptions big{.level = 9, .threads = 2};
    const auto avx2 = direct_with(true, big);
    expect_identical(avx2, direct_with(false, big));
    // The control: a radius 1 ulp larger changes the AVX2 output.
    const double r = std::nextafter(1.0, 2.0);
    const auto moved = direct_with(true, {.level = 9, .sphere = {{0, 0, 0}, r}, .threads = 2});
    EXPECT_FALSE(same_bits(moved.positions, avx2.positions));
    EXPECT_GT(cases, 0);
    EXPECT_TRUE(sphere::detail::uses_avx2());  // the CPU's choice again
}

// Runs on every CPU (a skip fails the test command): forcing AVX2 on throws exactly where the
// CPU lacks it, and forcing it off always works.
TEST(DirectSphere, ForcingAvx2ThrowsExactlyWithoutIt) {
    if (sphere::detail::cpu_has_avx2()) {
        EXPECT_NO_THROW(sphere::detail::force_avx2(true));
        EXPECT_TRUE(sphere::detail::uses_avx2());
    } else {
        EXPECT_THROW(sphere::detail::force_avx2(true), core::InvalidInput);
    }
    EXPECT_NO_THROW(sphere::detail::force_avx2(false));
    EXPECT_FALSE(sphere::detail::uses_avx2());
    sphere::detail::force_avx2(std::nullopt);
    EXPECT_EQ(sphere::detail::uses_avx2(), sphere::detail::cpu_has_avx2());
}

// The last level as a producer of ranges (what the streaming glTF writer drives): any ranges,
// in any order and from two threads, give direct_sphere's bits.
TEST(DirectLastLevel, RangesInAnyOrderGiveDirectSpheresBits) {
    for (const Base base : {Base::tetrahedron, Base::octahedron, Base::icosahedron})
        for (const int level : {0, 1, 2, 5, 7})
            for (const bool normals : {true, false}) {
                const sphere::DirectOptions opts{.base = base,
                                                 .level = level,
                                                 .sphere = {{0.5, -1.0, 2.0}, 2.5},
                                                 .normals = normals};
                SCOPED_TRACE(std::string(shapes::to_string(base)) + " level " +
                             std::to_string(level) + (normals ? "" : ", no normals"));
                const auto whole = sphere::direct_sphere(opts);
                const sphere::DirectLastLevel last(opts);
                ASSERT_EQ(last.vertex_count(), whole.vertex_count());
                ASSERT_EQ(last.triangle_count(), whole.triangle_count());
                EXPECT_EQ(last.has_normals(), normals);
                core::MeshBuffers parts;
                parts.positions.assign(whole.positions.size(), -7.0f);
                if (normals) parts.normals.assign(whole.normals.size(), -7.0f);
                parts.indices.assign(whole.indices.size(), 0xDEADBEEFu);
                // Vertices in ranges of odd, growing sizes, back to front (across the boundary
                // between old and new vertices wherever it falls).
                std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges;
                for (std::uint64_t b = 0, n = 1; b < last.vertex_count(); b += n, n = 2 * n + 1)
                    ranges.emplace_back(b, std::min(last.vertex_count(), b + n));
                for (auto r = ranges.rbegin(); r != ranges.rend(); ++r)
                    last.vertices(r->first, r->second, parts.positions.data() + 3 * r->first,
                                  normals ? parts.normals.data() + 3 * r->first : nullptr);
                // Triangles four at a time on odd faces, then the rest.
                const std::uint64_t t = last.triangle_count();
                for (std::uint64_t b = 4; b < t; b += 8)
                    last.triangles(b, b + 4, parts.indices.data() + 3 * b);
                for (std::uint64_t b = 0; b < t; b += 8)
                    last.triangles(b, b + 4, parts.indices.data() + 3 * b);
                expect_identical(parts, whole);
            }
}

TEST(DirectLastLevel, RangesFromTwoThreadsAndBadRanges) {
    const sphere::DirectOptions opts{.base = Base::octahedron, .level = 8, .threads = 2};
    const auto whole = sphere::direct_sphere(opts);
    const sphere::DirectLastLevel last(opts);
    core::MeshBuffers parts;
    parts.positions.resize(whole.positions.size());
    parts.normals.resize(whole.normals.size());
    parts.indices.resize(whole.indices.size());
    const std::uint64_t nv = last.vertex_count(), nt = last.triangle_count();
    core::parallel_for(8, 1, 2, [&](std::size_t k, std::size_t) {
        const std::uint64_t b = nv * k / 8, e = nv * (k + 1) / 8;
        last.vertices(b, e, parts.positions.data() + 3 * b, parts.normals.data() + 3 * b);
        const std::uint64_t tb = nt / 4 * k / 8 * 4, te = nt / 4 * (k + 1) / 8 * 4;
        last.triangles(tb, te, parts.indices.data() + 3 * tb);
    });
    expect_identical(parts, whole);
    float f[6];
    std::uint32_t i[24];
    EXPECT_THROW(last.vertices(nv - 1, nv + 1, f, f + 3), core::InvalidInput);
    EXPECT_THROW(last.triangles(2, 6, i), core::InvalidInput);
    EXPECT_THROW(last.triangles(nt - 4, nt + 4, i), core::InvalidInput);
    EXPECT_NO_THROW(last.triangles(nt - 8, nt - 4, i));  // control: a valid range
}
