// Triangle quality measures. The aspect ratio is R / (2 r_in) (Shewchuk, "What is a good
// linear finite element?", 2002, lists it among the standard ones): with sides a, b, c and
// semi-perimeter s, R = abc / (4A), r_in = A / s and A² = s(s − a)(s − b)(s − c), so
// R / (2 r_in) = abc / (8 (s − a)(s − b)(s − c)).

#include "subdivkit/metrics/quality.h"

#include "subdivkit/metrics/angle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace subdivkit::metrics {

TriangleShape triangle_shape(const Triangle& t) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    TriangleShape s;
    double lo = inf, hi = 0.0;
    for (int k = 0; k < 3; ++k) {
        double angle = angle_between(t[(k + 1) % 3] - t[k], t[(k + 2) % 3] - t[k]);
        if (std::isnan(angle)) angle = 0.0;  // a zero side: the corner has collapsed
        lo = std::min(lo, angle);
        hi = std::max(hi, angle);
    }
    s.min_angle = lo;
    s.max_angle = hi;
    const double a = (t[1] - t[2]).norm(), b = (t[2] - t[0]).norm(), c = (t[0] - t[1]).norm();
    const double shortest = std::min({a, b, c}), longest = std::max({a, b, c});
    s.edge_ratio = shortest > 0.0 ? longest / shortest : inf;
    // (s − a) etc. from the sides directly, each a sum of two sides minus the third.
    const double pa = 0.5 * (b + c - a), pb = 0.5 * (c + a - b), pc = 0.5 * (a + b - c);
    const double den = 8.0 * pa * pb * pc;
    s.aspect = den > 0.0 && OpenMesh::cross(t[1] - t[0], t[2] - t[0]).sqrnorm() > 0.0
                   ? a * b * c / den
                   : inf;
    return s;
}

Quality triangle_quality(std::span<const Triangle> triangles) {
    constexpr double deg = 180.0 / std::numbers::pi;
    Quality q;
    if (triangles.empty()) return q;
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0, sum_aspect = 0.0,
           sum_ratio = 0.0;
    std::size_t counted = 0;
    for (const Triangle& t : triangles) {
        const TriangleShape s = triangle_shape(t);
        lo = std::min(lo, s.min_angle);
        hi = std::max(hi, s.max_angle);
        q.max_aspect = std::max(q.max_aspect, s.aspect);
        q.max_edge_ratio = std::max(q.max_edge_ratio, s.edge_ratio);
        if (std::isinf(s.aspect)) {
            ++q.degenerate;
            continue;
        }
        sum_aspect += s.aspect;
        sum_ratio += s.edge_ratio;
        ++counted;
    }
    q.min_angle = lo * deg;
    q.max_angle = hi * deg;
    if (counted > 0) {
        q.mean_aspect = sum_aspect / double(counted);
        q.mean_edge_ratio = sum_ratio / double(counted);
    }
    return q;
}

}  // namespace subdivkit::metrics
