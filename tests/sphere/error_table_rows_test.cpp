// Every row of sphere::level_error's table that choose_refinement (and so the CLI's --max-error,
// --pixels and --max-normal-angle) can pick: midpoint levels 0–9 and 1→3 levels 0–11, from every
// base, recomputed here from a second generator with a second error formula; and the
// extrapolation beyond the table checked against a real computation one level deeper.
//
// Generator: each base triangle is refined on its own, depth first, with the library's vertex
// rules and projector (EdgeMidpoint, Centroid, Incenter; SphereProjection onto the unit sphere).
// An edge's midpoint is computed from the same two end points on either side of it, so the
// triangles are those subdiv::subdivide builds, without its halfedge mesh (checked against it
// at level 3 below). Every level is measured in the same descent.
//
// Error of one triangle: support/inscribed_triangle.h (the circumcentre, or the midpoint of
// the longest side of an obtuse triangle), independent of the table's closest-point routine.

#include "subdivkit/sphere/error_table.h"

#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/rules.h"
#include "subdivkit/subdiv/subdivide.h"

#include <gtest/gtest.h>

#include "support/inscribed_triangle.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

using namespace subdivkit;
using shapes::Base;
using subdiv::Scheme;
using V = OpenMesh::Vec3d;

namespace {

/// Deepest table row per scheme (what level_error returns exactly, not estimated).
int last_tabulated(Scheme scheme) { return scheme == Scheme::midpoint ? 9 : 11; }

struct Extremes {
    double least_distance = 2.0;  // min over triangles of the distance from the centre
    double least_cos = 2.0;       // min over corners of cos(angle(n, corner))
};

test::Point point(const V& p) { return {p[0], p[1], p[2]}; }

void measure(const V& a, const V& b, const V& c, Extremes& e) {
    const test::Point pa = point(a), pb = point(b), pc = point(c);
    e.least_distance = std::min(e.least_distance, test::inscribed_nearest_distance(pa, pb, pc));
    e.least_cos = std::min(e.least_cos, test::facet_least_cos(pa, pb, pc));
}

struct Refiner {
    Scheme scheme;
    int deepest;
    std::vector<Extremes>* levels;  // [0, deepest]
    subdiv::SphereProjection onto{core::unit_sphere()};

    void visit(const V& a, const V& b, const V& c, int level) const {
        measure(a, b, c, (*levels)[static_cast<std::size_t>(level)]);
        if (level == deepest) return;
        if (scheme == Scheme::midpoint) {
            const subdiv::EdgeMidpoint mid;
            const V ab = onto(mid(a, b)), bc = onto(mid(b, c)), ca = onto(mid(c, a));
            visit(a, ab, ca, level + 1);
            visit(ab, b, bc, level + 1);
            visit(ca, bc, c, level + 1);
            visit(ab, bc, ca, level + 1);
        } else {
            const V m = onto(scheme == Scheme::centroid ? subdiv::Centroid{}(a, b, c)
                                                        : subdiv::Incenter{}(a, b, c));
            visit(a, b, m, level + 1);
            visit(b, c, m, level + 1);
            visit(c, a, m, level + 1);
        }
    }
};

/// Measured errors at levels 0 … deepest.
std::vector<sphere::LevelError> measured_errors(Scheme scheme, Base base, int deepest) {
    std::vector<Extremes> levels(static_cast<std::size_t>(deepest) + 1);
    const Refiner refiner{.scheme = scheme, .deepest = deepest, .levels = &levels};
    const shapes::SolidData& d = shapes::solid_data(base);
    for (const auto& t : d.triangles)
        refiner.visit(d.vertices[static_cast<std::size_t>(t[0])],
                      d.vertices[static_cast<std::size_t>(t[1])],
                      d.vertices[static_cast<std::size_t>(t[2])], 0);
    std::vector<sphere::LevelError> out;
    for (const Extremes& e : levels)
        out.push_back({.radial = 1.0 - e.least_distance,
                       .normal_deg = std::acos(std::min(1.0, e.least_cos)) * 180.0 /
                                     std::numbers::pi,
                       .estimated = false});
    return out;
}

std::string name_of(Scheme scheme, Base base) {
    return std::string(subdiv::to_string(scheme)) + "_" + std::string(shapes::to_string(base));
}

}  // namespace

class ErrorTable : public ::testing::TestWithParam<std::tuple<Scheme, Base>> {};

// Relative 1e-9 on the radial error: the table and this computation each round positions and
// distances in double (absolute ~1e-16 on a radial error ≥ 1e-6, i.e. ≤ 1e-10 relative).
// 1e-7 degrees on the angle.
TEST_P(ErrorTable, EveryRowMatchesASecondComputationAndTheExtrapolationOneLevelDeeper) {
    const auto [scheme, base] = GetParam();
    const int last = last_tabulated(scheme);
    const auto real = measured_errors(scheme, base, last + 1);
    for (int level = 0; level <= last; ++level) {
        SCOPED_TRACE(testing::Message() << name_of(scheme, base) << " level " << level);
        const auto got = sphere::level_error(scheme, base, level);
        const auto& want = real[static_cast<std::size_t>(level)];
        EXPECT_FALSE(got.estimated);
        EXPECT_NEAR(got.radial, want.radial, 1e-9 * want.radial);
        EXPECT_NEAR(got.normal_deg, want.normal_deg, 1e-7);
    }
    // One level past the table, where level_error extrapolates.
    const auto guess = sphere::level_error(scheme, base, last + 1);
    const auto& deeper = real[static_cast<std::size_t>(last) + 1];
    EXPECT_TRUE(guess.estimated);
    std::printf(
        "[ extrap.  ] %-22s level %2d: radial real %.9e extrapolated %.9e (%+.4f %%), "
        "angle real %.9f extrapolated %.9f deg (%+.4f %%)\n",
        name_of(scheme, base).c_str(), last + 1, deeper.radial, guess.radial,
        100.0 * (guess.radial / deeper.radial - 1.0), deeper.normal_deg, guess.normal_deg,
        100.0 * (guess.normal_deg / deeper.normal_deg - 1.0));
    if (scheme == Scheme::midpoint) {
        // The asymptote (÷4 radial, ÷2 angle per level): measured one level on, the guess is
        // 0.0017 % (tetrahedron), 0.0004 % (octahedron), 0.0001 % (icosahedron) under the real
        // radial error and less under the angle; 1e-4 keeps a margin of 6.
        EXPECT_NEAR(guess.radial / deeper.radial, 1.0, 1e-4);
        EXPECT_NEAR(guess.normal_deg / deeper.normal_deg, 1.0, 1e-4);
    } else {
        // The base's edges are never split: the radial error stays at its level-1 value, and the
        // facet angle keeps rising towards the 90° reported.
        EXPECT_NEAR(guess.radial, deeper.radial, 1e-9 * deeper.radial);
        EXPECT_GT(deeper.normal_deg, sphere::level_error(scheme, base, last).normal_deg);
        EXPECT_LT(deeper.normal_deg, guess.normal_deg);
    }
}

INSTANTIATE_TEST_SUITE_P(
    EveryRow, ErrorTable,
    ::testing::Combine(::testing::Values(Scheme::midpoint, Scheme::centroid, Scheme::incenter),
                       ::testing::Values(Base::tetrahedron, Base::octahedron, Base::icosahedron)),
    [](const auto& param_info) {
        return name_of(std::get<0>(param_info.param), std::get<1>(param_info.param));
    });

// The per-triangle generator makes the triangles subdiv::subdivide makes: at level 3 the
// measured extremes over subdivide's mesh equal the generator's (the same vertices; a face may
// start at another corner, which changes the normal's last bits only).
TEST(ErrorTableGenerator, MatchesSubdivideAtLevelThree) {
    for (Scheme scheme : {Scheme::midpoint, Scheme::centroid, Scheme::incenter})
        for (Base base : {Base::tetrahedron, Base::octahedron, Base::icosahedron}) {
            SCOPED_TRACE(name_of(scheme, base));
            auto mesh = shapes::make_solid<core::TriMesh>(base);
            subdiv::subdivide(mesh, scheme, 3, subdiv::SphereProjection(core::unit_sphere()));
            Extremes e;
            std::size_t faces = 0;
            for (auto f : mesh.faces()) {
                std::array<V, 3> p;
                int k = 0;
                for (auto v : mesh.fv_range(f)) p[static_cast<std::size_t>(k++)] = mesh.point(v);
                measure(p[0], p[1], p[2], e);
                ++faces;
            }
            const auto generated = measured_errors(scheme, base, 3);
            EXPECT_EQ(faces, shapes::solid_data(base).triangles.size() *
                                 (scheme == Scheme::midpoint ? 64u : 27u));
            EXPECT_NEAR(1.0 - e.least_distance, generated[3].radial, 1e-12 * generated[3].radial);
            EXPECT_NEAR(std::acos(std::min(1.0, e.least_cos)) * 180.0 / std::numbers::pi,
                        generated[3].normal_deg, 1e-10);
        }
}

// The closed form for one triangle, against hand values: the octahedron's face (acute: the
// plane distance 1/√3) and an obtuse triangle (nearest point: the midpoint of its long side,
// farther than the plane's nearest point, which lies outside the triangle).
TEST(InscribedTriangle, NearestDistanceHandCases) {
    const test::Point a{1, 0, 0}, b{0, 1, 0}, c{0, 0, 1};
    EXPECT_NEAR(test::inscribed_nearest_distance(a, b, c), 1.0 / std::sqrt(3.0), 1e-15);
    EXPECT_NEAR(test::facet_least_cos(a, b, c), 1.0 / std::sqrt(3.0), 1e-15);
    const double t = 0.2, h = std::sqrt(0.5);  // p: on the sphere, near the middle of arc ab
    const test::Point p{h * std::cos(t), h * std::cos(t), std::sin(t)};
    for (int turn = 0; turn < 3; ++turn) {  // whichever corner is the obtuse one
        const test::Point q[3] = {a, b, p};
        const auto d = test::inscribed_nearest_distance(q[turn], q[(turn + 1) % 3],
                                                        q[(turn + 2) % 3]);
        EXPECT_NEAR(d, std::sqrt(0.5), 1e-15) << turn;
        EXPECT_GT(d, std::abs(test::dot(test::unit_normal(a, b, p), a)));  // the plane is nearer
    }
}
