#pragma once
// The error of one flat facet of a refined sphere, in closed form, for tests that check the
// error table (tests/sphere) and the files the CLI writes (tests/cli).
//
// For a triangle abc whose corners lie on a sphere about the origin, the foot of the
// perpendicular from the centre onto its plane is the circumcentre (it is equidistant from the
// corners). The nearest point of the triangle to the centre is that foot when the triangle is
// not obtuse; otherwise the circumcentre lies beyond the longest side, on its perpendicular
// bisector, and the nearest point is that side's midpoint. This is independent of a general
// closest-point-on-triangle routine (Ericson, Real-Time Collision Detection, 5.1.5).

#include <algorithm>
#include <array>
#include <cmath>

namespace subdivkit::test {

using Point = std::array<double, 3>;

inline Point minus(const Point& a, const Point& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline double dot(const Point& a, const Point& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline double norm(const Point& a) { return std::sqrt(dot(a, a)); }
inline Point cross(const Point& a, const Point& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Point unit_normal(const Point& a, const Point& b, const Point& c) {
    const Point n = cross(minus(b, a), minus(c, a));
    const double len = norm(n);
    return {n[0] / len, n[1] / len, n[2] / len};
}
inline double midpoint_distance(const Point& a, const Point& b) {
    return norm({0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])});
}

/// Distance from the origin to the nearest point of triangle abc, whose corners lie on one
/// sphere about the origin.
inline double inscribed_nearest_distance(const Point& a, const Point& b, const Point& c) {
    // The angle at a corner is obtuse when the two sides leaving it point apart.
    if (dot(minus(b, a), minus(c, a)) < 0.0) return midpoint_distance(b, c);
    if (dot(minus(c, b), minus(a, b)) < 0.0) return midpoint_distance(c, a);
    if (dot(minus(a, c), minus(b, c)) < 0.0) return midpoint_distance(a, b);
    return std::abs(dot(unit_normal(a, b, c), a));
}

/// cos of the largest angle between the facet's unit normal and its corners' directions (the
/// sphere's normals there); acos of it is the facet angle.
inline double facet_least_cos(const Point& a, const Point& b, const Point& c) {
    const Point n = unit_normal(a, b, c);
    return std::min({dot(n, a) / norm(a), dot(n, b) / norm(b), dot(n, c) / norm(c)});
}

}  // namespace subdivkit::test
