// The arithmetic both sphere paths share (subdiv::SphereProjection: the projection and its
// normal), against the same formulas in long double (64-bit significand, 11 bits more than
// double): c + r·d/‖d‖ and d/‖d‖ with d = p − c. Errors are in units of the double ulp of the
// radius (2⁻⁵²·r for positions, 2⁻⁵² for unit normals); the bounds are what the measured
// maximum needs with a margin of about 2×.

#include "subdivkit/shapes/solids.h"
#include "subdivkit/sphere/direct.h"
#include "subdivkit/subdiv/projectors.h"
#include "subdivkit/subdiv/subdivide.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace subdivkit;
using V = OpenMesh::Vec3d;

namespace {

constexpr double kUlp = std::numeric_limits<double>::epsilon();  // 2⁻⁵²

struct Exact {
    long double p[3], n[3];
};

Exact exact(const V& q, const core::Sphere& s) {
    long double d[3], sq = 0;
    for (int k = 0; k < 3; ++k) {
        d[k] = static_cast<long double>(q[k]) - static_cast<long double>(s.center[k]);
        sq += d[k] * d[k];
    }
    const long double len = std::sqrt(sq);
    Exact e{};
    for (int k = 0; k < 3; ++k) {
        e.n[k] = d[k] / len;
        e.p[k] = static_cast<long double>(s.center[k]) +
                 static_cast<long double>(s.radius) * e.n[k];
    }
    return e;
}

struct Worst {
    double position = 0, normal = 0, normal_length = 0;
};

/// Worst errors of project(q) and project.normal(project(q)) over `points`, against long
/// double; the normal is compared with the exact normal at the projected double point.
template <class Points>
Worst measure(const Points& points, const core::Sphere& s) {
    const subdiv::SphereProjection project(s);
    Worst w;
    for (const V& q : points) {
        const V p = project(q);
        const Exact e = exact(q, s);
        const V n = project.normal(p);
        const Exact en = exact(p, s);
        long double len2 = 0;
        for (int k = 0; k < 3; ++k) {
            w.position = std::max(w.position,
                                  double(std::fabs(static_cast<long double>(p[k]) - e.p[k]) /
                                         static_cast<long double>(s.radius)) /
                                      kUlp);
            w.normal = std::max(w.normal,
                                double(std::fabs(static_cast<long double>(n[k]) - en.n[k])) / kUlp);
            len2 += static_cast<long double>(n[k]) * n[k];
        }
        w.normal_length = std::max(w.normal_length,
                                   double(std::fabs(std::sqrt(len2) - 1.0L)) / kUlp);
    }
    return w;
}

std::vector<V> random_points(std::size_t n, double scale, const V& centre, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> r(0.01, 3.0);
    std::vector<V> out;
    out.reserve(n);
    while (out.size() < n) {
        const V d(g(rng), g(rng), g(rng));
        if (d.norm() == 0) continue;
        out.push_back(centre + d * (scale * r(rng)));
    }
    return out;
}

}  // namespace

TEST(ProjectionAccuracy, WithinAFewUlpOfLongDoubleOnRandomPoints) {
    for (const core::Sphere s : {core::Sphere{{0, 0, 0}, 1.0}, core::Sphere{{0, 0, 0}, 1e-3},
                                 core::Sphere{{0, 0, 0}, 7.5}}) {
        SCOPED_TRACE(testing::Message() << "radius " << s.radius);
        const auto w = measure(random_points(200000, s.radius, s.center, 7), s);
        RecordProperty("position_ulp", std::to_string(w.position));
        RecordProperty("normal_ulp", std::to_string(w.normal));
        EXPECT_LE(w.position, 2.0);
        EXPECT_LE(w.normal, 2.0);
        EXPECT_LE(w.normal_length, 2.0);
        EXPECT_GT(w.position, 0.0) << "the reference must see the rounding (negative control)";
    }
}

// Far from the origin the centre-relative form keeps the error relative to the radius, not to
// the coordinates (a small sphere at 10⁶).
TEST(ProjectionAccuracy, OffCentreSphereKeepsItsRelativeAccuracy) {
    const core::Sphere s{{1e3, -2e3, 5e2}, 0.25};
    const auto w = measure(random_points(100000, s.radius, s.center, 11), s);
    // The coordinates' own rounding (ulp(2000) = 2⁻⁴¹) is 2¹¹·2⁻⁵²·r/r·8 at this radius; the
    // formula loses nothing beyond it.
    const double coordinate_ulps = std::ldexp(1.0, -41) / (s.radius * kUlp);
    EXPECT_LE(w.position, coordinate_ulps);
    EXPECT_LE(w.normal, 2.0 * coordinate_ulps);
}

// The float output: every direct-path normal at level 7 is the float nearest to the exact unit
// normal (long double) at its double vertex, as the generic path's double mesh holds it
// (subdivide), but for rounding-boundary cases, and never more than ½ float ulp + a hair off.
TEST(ProjectionAccuracy, DirectPathNormalsAreTheNearestFloatsToTheExactNormal) {
    const int level = 7;
    const auto b = sphere::direct_sphere({.base = shapes::Base::icosahedron, .level = level});
    auto mesh = shapes::make_solid(shapes::Base::icosahedron);
    subdiv::subdivide(mesh, subdiv::Scheme::midpoint, level, subdiv::SphereProjection());
    ASSERT_EQ(mesh.n_vertices(), b.vertex_count());
    std::size_t not_nearest = 0, total = 0;
    double worst = 0;
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        const long double len = std::sqrt(static_cast<long double>(p[0]) * p[0] +
                                          static_cast<long double>(p[1]) * p[1] +
                                          static_cast<long double>(p[2]) * p[2]);
        for (int k = 0; k < 3; ++k) {
            const long double n = static_cast<long double>(p[k]) / len;
            const float got = b.normals[3 * std::size_t(v.idx()) + k];
            const double err = double(std::fabs(got - n) / std::numeric_limits<float>::epsilon());
            worst = std::max(worst, err);
            not_nearest += got != static_cast<float>(n);
            ++total;
        }
    }
    RecordProperty("normal_float_eps", std::to_string(worst));
    RecordProperty("not_nearest", std::to_string(not_nearest));
    EXPECT_LE(worst, 0.5 + 1e-6);
    EXPECT_LE(double(not_nearest), 1e-5 * double(total));
}

namespace {

/// |got − exact| in float ulps of the exact value (ulp(x) = 2^(e − 23) for x in [2^e, 2^(e+1))).
double float_ulps_off(float got, long double exact) {
    const long double a = std::fabs(exact);
    if (a == 0) return got == 0 ? 0.0 : std::numeric_limits<double>::infinity();
    const long double ulp = std::ldexp(1.0L, std::ilogb(a) - 23);
    return double(std::fabs(static_cast<long double>(got) - exact) / ulp);
}

/// Worst float-ulp error of `normal(q)` against q/‖q‖ in long double over random points.
template <class Normalise>
double worst_float_normal(const Normalise& normal, unsigned seed) {
    double worst = 0;
    for (const V& q : random_points(200000, 1.0, V(0, 0, 0), seed)) {
        const Exact e = exact(q, core::unit_sphere());
        const V n = normal(q);
        for (int k = 0; k < 3; ++k)
            worst = std::max(worst, float_ulps_off(static_cast<float>(n[k]), e.n[k]));
    }
    return worst;
}

}  // namespace

// The direct path's normal of a new vertex is the unit direction it was projected along,
// SphereProjection::normal of the unprojected midpoint, rounded to float: within ½ float ulp
// of the exact direction and a hair (a few double ulps, 2⁻²⁹ float ulp each) more. Negative
// control: the same normalisation done in float arithmetic misses that bound.
TEST(ProjectionAccuracy, DirectNormalIsTheExactDirectionToHalfAFloatUlp) {
    const subdiv::SphereProjection project;
    const double ours = worst_float_normal([&](const V& q) { return project.normal(q); }, 5);
    RecordProperty("float_ulp", std::to_string(ours));
    EXPECT_LE(ours, 0.5 + 1e-7);
    EXPECT_GT(ours, 0.49) << "random points must reach a rounding boundary";
    const double in_float = worst_float_normal(
        [](const V& q) {
            const float x = float(q[0]), y = float(q[1]), z = float(q[2]);
            const float inv = 1.0f / std::sqrt(x * x + y * y + z * z);
            return V(x * inv, y * inv, z * inv);
        },
        5);
    RecordProperty("float_ulp_in_float_arithmetic", std::to_string(in_float));
    EXPECT_GT(in_float, 0.5 + 1e-7);
}
