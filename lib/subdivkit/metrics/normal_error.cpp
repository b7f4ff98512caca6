// Angular error of vertex normals against a sphere's true normals, at the vertices and inside
// the triangles (as Phong shading interpolates them).

#include "subdivkit/metrics/normal_error.h"

#include "subdivkit/metrics/angle.h"

#include <algorithm>
#include <cmath>

namespace subdivkit::metrics {

using core::Vec3;

namespace {

struct Accumulator {
    double max = 0, sum = 0, sum_sq = 0, weight = 0;
    std::size_t samples = 0, undefined = 0;

    void add(double angle, double w) {
        if (std::isnan(angle)) {
            ++undefined;
            return;
        }
        max = std::max(max, angle);
        sum += w * angle;
        sum_sq += w * angle * angle;
        weight += w;
        ++samples;
    }
    AngleStats stats() const {
        AngleStats s;
        s.max = max;
        s.samples = samples;
        s.undefined = undefined;
        if (weight > 0.0) {
            s.mean = sum / weight;
            s.rms = std::sqrt(sum_sq / weight);
        }
        return s;
    }
};

}  // namespace

AngleStats vertex_normal_error(std::span<const Vec3> points, std::span<const Vec3> normals,
                               const core::Sphere& sphere) {
    if (points.size() != normals.size())
        core::fail<core::InvalidInput>("vertex_normal_error: ", normals.size(), " normals for ",
                                       points.size(), " vertices");
    Accumulator acc;
    for (std::size_t i = 0; i < points.size(); ++i)
        acc.add(angle_between(normals[i], points[i] - sphere.center), 1.0);
    return acc.stats();
}

AngleStats interpolated_normal_error(std::span<const Vec3> points,
                                     std::span<const std::array<int, 3>> faces,
                                     std::span<const Vec3> normals, const core::Sphere& sphere,
                                     int density) {
    if (density < 1)
        core::fail<core::InvalidInput>("interpolated_normal_error: density ", density,
                                       " must be at least 1");
    if (points.size() != normals.size())
        core::fail<core::InvalidInput>("interpolated_normal_error: ", normals.size(),
                                       " normals for ", points.size(), " vertices");
    const double s = density;
    Accumulator acc;
    for (std::size_t f = 0; f < faces.size(); ++f) {
        for (int k = 0; k < 3; ++k)
            if (faces[f][k] < 0 || static_cast<std::size_t>(faces[f][k]) >= points.size())
                core::fail<core::InvalidInput>("interpolated_normal_error: face ", f,
                                               " refers to vertex ", faces[f][k], " of ",
                                               points.size());
        const Vec3 a = points[faces[f][0]] - sphere.center, b = points[faces[f][1]] - sphere.center,
                   c = points[faces[f][2]] - sphere.center;
        const Vec3 &na = normals[faces[f][0]], &nb = normals[faces[f][1]],
                   &nc = normals[faces[f][2]];
        const double w = 0.5 * OpenMesh::cross(b - a, c - a).norm() / (s * s);
        const auto sample = [&](double u, double v) {  // barycentric weights of b and c
            const double t = 1.0 - u - v;
            const Vec3 x = t * a + u * b + v * c;
            const Vec3 n = t * na + u * nb + v * nc;
            acc.add(angle_between(n, x), w);
        };
        for (int i = 0; i < density; ++i)
            for (int j = 0; i + j < density; ++j) {
                sample((i + 1.0 / 3.0) / s, (j + 1.0 / 3.0) / s);
                if (i + j + 1 < density) sample((i + 2.0 / 3.0) / s, (j + 2.0 / 3.0) / s);
            }
    }
    return acc.stats();
}

}  // namespace subdivkit::metrics
