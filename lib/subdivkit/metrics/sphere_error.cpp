// Geometric error of a triangle mesh against a sphere.
//
// Based on: the closest point of a triangle (Ericson, Real-Time Collision Detection, 2005,
// §5.1.5, here as "project onto the plane, else the nearest edge point"); Dunavant, "High
// degree efficient symmetrical Gaussian quadrature rules for the triangle" (1985), the 7-point
// degree-5 rule; the Fibonacci lattice on the sphere (González 2010).

#include "subdivkit/metrics/sphere_error.h"

#include "subdivkit/core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

namespace subdivkit::metrics {

using core::Vec3;

namespace {

Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double len2 = ab.sqrnorm();
    if (!(len2 > 0.0)) return a;
    const double t = std::clamp(OpenMesh::dot(p - a, ab) / len2, 0.0, 1.0);
    return a + t * ab;
}

void require_sphere(const core::Sphere& s, const char* who) {
    if (!(s.radius > 0.0) || !std::isfinite(s.radius))
        core::fail<core::InvalidInput>(who, ": sphere radius ", s.radius,
                                       " is not a positive finite number");
}

}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Triangle& t) {
    const Vec3 &a = t[0], &b = t[1], &c = t[2];
    const Vec3 n = OpenMesh::cross(b - a, c - a);
    const double n2 = n.sqrnorm();
    if (n2 > 0.0) {
        const Vec3 q = p - n * (OpenMesh::dot(p - a, n) / n2);  // foot of the perpendicular
        if (OpenMesh::dot(OpenMesh::cross(b - a, q - a), n) >= 0.0 &&
            OpenMesh::dot(OpenMesh::cross(c - b, q - b), n) >= 0.0 &&
            OpenMesh::dot(OpenMesh::cross(a - c, q - c), n) >= 0.0)
            return q;
    }
    Vec3 best = closest_on_segment(p, a, b);
    double best_d = (best - p).sqrnorm();
    for (const Vec3& x : {closest_on_segment(p, b, c), closest_on_segment(p, c, a)}) {
        const double d = (x - p).sqrnorm();
        if (d < best_d) best_d = d, best = x;
    }
    return best;
}

DistanceRange distance_range(const Vec3& p, const Triangle& t) {
    const double far = std::max({(t[0] - p).norm(), (t[1] - p).norm(), (t[2] - p).norm()});
    return {(closest_point_on_triangle(p, t) - p).norm(), far};
}

double triangle_deviation(const Triangle& t, const core::Sphere& sphere) {
    const DistanceRange d = distance_range(sphere.center, t);
    return std::max(std::abs(d.nearest - sphere.radius), std::abs(d.farthest - sphere.radius));
}

double max_vertex_deviation(std::span<const Vec3> points, const core::Sphere& sphere) {
    require_sphere(sphere, "max_vertex_deviation");
    double worst = 0.0;
    for (const Vec3& p : points)
        worst = std::max(worst, std::abs((p - sphere.center).norm() - sphere.radius));
    return worst;
}

double max_triangle_deviation(std::span<const Triangle> triangles, const core::Sphere& sphere) {
    require_sphere(sphere, "max_triangle_deviation");
    double worst = 0.0;
    for (const Triangle& t : triangles) worst = std::max(worst, triangle_deviation(t, sphere));
    return worst;
}

SurfaceDeviation surface_deviation(std::span<const Triangle> triangles, const core::Sphere& sphere,
                                   int splits) {
    require_sphere(sphere, "surface_deviation");
    if (splits < 1)
        core::fail<core::InvalidInput>("surface_deviation: quadrature splits ", splits,
                                       " must be at least 1");
    // Dunavant's degree-5 rule: barycentric (α, β, β) orbits with weights summing to 1.
    struct Node {
        double l0, l1, l2, w;
    };
    constexpr double a1 = 0.059715871789770, b1 = 0.470142064105115, w1 = 0.132394152788506;
    constexpr double a2 = 0.797426985353087, b2 = 0.101286507323456, w2 = 0.125939180544827;
    constexpr Node rule[7] = {{1.0 / 3, 1.0 / 3, 1.0 / 3, 0.225},
                              {a1, b1, b1, w1},
                              {b1, a1, b1, w1},
                              {b1, b1, a1, w1},
                              {a2, b2, b2, w2},
                              {b2, a2, b2, w2},
                              {b2, b2, a2, w2}};
    double sum_abs = 0.0, sum_sq = 0.0, area = 0.0;
    const double s = splits;
    for (const Triangle& t : triangles) {
        // Corners relative to the centre, so a sphere far from the origin loses no digits.
        const Vec3 a = t[0] - sphere.center, ab = (t[1] - t[0]) / s, ac = (t[2] - t[0]) / s;
        const double sub_area = 0.5 * OpenMesh::cross(ab, ac).norm();
        const auto lattice = [&](int i, int j) { return a + double(i) * ab + double(j) * ac; };
        const auto integrate = [&](const Vec3& p, const Vec3& q, const Vec3& r) {
            for (const Node& n : rule) {
                const double d = (n.l0 * p + n.l1 * q + n.l2 * r).norm() - sphere.radius;
                sum_abs += n.w * sub_area * std::abs(d);
                sum_sq += n.w * sub_area * d * d;
            }
            area += sub_area;
        };
        for (int i = 0; i < splits; ++i)
            for (int j = 0; i + j < splits; ++j) {
                integrate(lattice(i, j), lattice(i + 1, j), lattice(i, j + 1));
                if (i + j + 1 < splits)
                    integrate(lattice(i + 1, j), lattice(i + 1, j + 1), lattice(i, j + 1));
            }
    }
    if (!(area > 0.0)) return {};
    return {sum_abs / area, std::sqrt(sum_sq / area), area};
}

double distance_to_triangles(const Vec3& p, std::span<const Triangle> triangles) {
    double best = std::numeric_limits<double>::infinity();
    for (const Triangle& t : triangles)
        best = std::min(best, (closest_point_on_triangle(p, t) - p).sqrnorm());
    return std::sqrt(best);
}

namespace {

/// A bounding-volume hierarchy over triangles for nearest-point queries: median splits on the
/// longest axis of the centroids' box, leaves of at most 4 triangles.
class TriangleTree {
public:
    explicit TriangleTree(std::span<const Triangle> triangles) : tris_(triangles) {
        order_.resize(triangles.size());
        for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<std::uint32_t>(i);
        centroids_.reserve(triangles.size());
        for (const Triangle& t : triangles) centroids_.push_back((t[0] + t[1] + t[2]) / 3.0);
        nodes_.reserve(2 * triangles.size() / 4 + 2);
        if (!triangles.empty()) build(0, static_cast<std::uint32_t>(order_.size()));
    }

    /// Squared distance from p to the nearest triangle.
    double nearest_sqr(const Vec3& p) const {
        double best = std::numeric_limits<double>::infinity();
        if (nodes_.empty()) return best;
        std::vector<std::uint32_t> stack{0};
        while (!stack.empty()) {
            const Node& n = nodes_[stack.back()];
            stack.pop_back();
            if (box_sqr(n, p) >= best) continue;
            if (n.leaf) {
                for (std::uint32_t i = n.begin; i < n.end; ++i) {
                    const Triangle& t = tris_[order_[i]];
                    best = std::min(best, (closest_point_on_triangle(p, t) - p).sqrnorm());
                }
                continue;
            }
            // Visit the nearer child first (pushed last).
            const double dl = box_sqr(nodes_[n.left], p), dr = box_sqr(nodes_[n.right], p);
            if (dl < dr) {
                stack.push_back(n.right);
                stack.push_back(n.left);
            } else {
                stack.push_back(n.left);
                stack.push_back(n.right);
            }
        }
        return best;
    }

private:
    struct Node {
        Vec3 lo, hi;
        std::uint32_t begin = 0, end = 0, left = 0, right = 0;
        bool leaf = false;
    };

    static double box_sqr(const Node& n, const Vec3& p) {
        double d = 0.0;
        for (int k = 0; k < 3; ++k) {
            const double e = std::max({n.lo[k] - p[k], 0.0, p[k] - n.hi[k]});
            d += e * e;
        }
        return d;
    }

    std::uint32_t build(std::uint32_t begin, std::uint32_t end) {
        Node n;
        n.lo = Vec3(std::numeric_limits<double>::infinity());
        n.hi = -n.lo;
        Vec3 clo = n.lo, chi = n.hi;
        for (std::uint32_t i = begin; i < end; ++i) {
            for (const Vec3& p : tris_[order_[i]]) {
                n.lo.minimize(p);
                n.hi.maximize(p);
            }
            clo.minimize(centroids_[order_[i]]);
            chi.maximize(centroids_[order_[i]]);
        }
        const auto index = static_cast<std::uint32_t>(nodes_.size());
        n.begin = begin;
        n.end = end;
        nodes_.push_back(n);
        if (end - begin <= 4) {
            nodes_[index].leaf = true;
            return index;
        }
        const Vec3 extent = chi - clo;
        const int axis = extent[0] >= extent[1] && extent[0] >= extent[2] ? 0
                         : extent[1] >= extent[2]                         ? 1
                                                                          : 2;
        const std::uint32_t mid = begin + (end - begin) / 2;
        std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                         [&](std::uint32_t x, std::uint32_t y) {
                             return centroids_[x][axis] < centroids_[y][axis];
                         });
        const std::uint32_t left = build(begin, mid);
        const std::uint32_t right = build(mid, end);
        nodes_[index].left = left;
        nodes_[index].right = right;
        return index;
    }

    std::span<const Triangle> tris_;
    std::vector<std::uint32_t> order_;
    std::vector<Vec3> centroids_;
    std::vector<Node> nodes_;
};

}  // namespace

Hausdorff hausdorff_to_sphere(std::span<const Triangle> triangles, const core::Sphere& sphere,
                              int samples) {
    require_sphere(sphere, "hausdorff_to_sphere");
    if (triangles.empty())
        core::fail<core::InvalidInput>("hausdorff_to_sphere: the mesh has no triangles");
    if (samples < 0)
        core::fail<core::InvalidInput>("hausdorff_to_sphere: sample count ", samples,
                                       " is negative");
    Hausdorff h;
    h.mesh_to_sphere = max_triangle_deviation(triangles, sphere);

    const TriangleTree tree(triangles);
    double worst = 0.0;
    const auto probe = [&](const Vec3& direction) {
        const double len = direction.norm();
        if (!(len > 0.0) || !std::isfinite(len)) return;
        const Vec3 q = sphere.center + direction * (sphere.radius / len);
        worst = std::max(worst, tree.nearest_sqr(q));
    };
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < samples; ++i) {
        const double z = 1.0 - (2.0 * i + 1.0) / samples;
        const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
        const double phi = golden * i;
        probe(Vec3(rho * std::cos(phi), rho * std::sin(phi), z));
    }
    for (const Triangle& t : triangles) {
        probe((t[0] + t[1] + t[2]) / 3.0 - sphere.center);
        probe(closest_point_on_triangle(sphere.center, t) - sphere.center);
        probe(t[0] - sphere.center);
    }
    h.sphere_to_mesh = std::sqrt(worst);
    return h;
}

AreaVolume area_volume(std::span<const Triangle> triangles, const core::Sphere& sphere) {
    require_sphere(sphere, "area_volume");
    double twice_area = 0.0, six_volume = 0.0;
    for (const Triangle& t : triangles) {
        const Vec3 a = t[0] - sphere.center, b = t[1] - sphere.center, c = t[2] - sphere.center;
        twice_area += OpenMesh::cross(b - a, c - a).norm();
        six_volume += OpenMesh::dot(a, OpenMesh::cross(b, c));
    }
    const double r = sphere.radius;
    const double area_ref = 4.0 * std::numbers::pi * r * r;
    const double volume_ref = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    AreaVolume out;
    out.area = 0.5 * twice_area;
    out.volume = six_volume / 6.0;
    out.area_error = (out.area - area_ref) / area_ref;
    out.volume_error = (out.volume - volume_ref) / volume_ref;
    return out;
}

SphereError sphere_error(std::span<const Vec3> points, std::span<const Triangle> triangles,
                         const core::Sphere& sphere, const SphereErrorOptions& opts) {
    SphereError e;
    e.max_vertex_deviation = max_vertex_deviation(points, sphere);
    e.max_deviation = max_triangle_deviation(triangles, sphere);
    e.surface = surface_deviation(triangles, sphere, opts.quadrature_splits);
    if (!triangles.empty())
        e.hausdorff = hausdorff_to_sphere(triangles, sphere, opts.hausdorff_samples);
    e.area_volume = area_volume(triangles, sphere);
    return e;
}

}  // namespace subdivkit::metrics
