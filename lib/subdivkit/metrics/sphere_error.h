#pragma once

#include "subdivkit/core/mesh.h"
#include "subdivkit/metrics/triangles.h"

#include <span>

namespace subdivkit::metrics {

/// The point of triangle (a, b, c) nearest to `p` (exact up to rounding: the foot of the
/// perpendicular when it falls inside the triangle, else the nearest point of an edge or a
/// corner). A degenerate triangle is handled as the segment or point it is.
core::Vec3 closest_point_on_triangle(const core::Vec3& p, const Triangle& t);

/// Smallest and largest distance from `p` to the points of a triangle.
struct DistanceRange {
    double nearest = 0, farthest = 0;
};
/// The nearest distance is |p − closest_point_on_triangle|; the farthest is at a corner, since
/// the distance is convex on the triangle.
DistanceRange distance_range(const core::Vec3& p, const Triangle& t);

/// The exact largest radial deviation |‖x − c‖ − r| over all points x of the triangle. The
/// distances from c over a triangle fill the interval [nearest, farthest], so this is
/// max(|nearest − r|, |farthest − r|): the inside of a triangle counts, not only its corners.
double triangle_deviation(const Triangle& t, const core::Sphere& sphere);

/// Largest |‖v − c‖ − r| over the points (vertices); 0 for none.
double max_vertex_deviation(std::span<const core::Vec3> points, const core::Sphere& sphere);

/// Largest triangle_deviation over the triangles (the mesh-to-sphere one-sided Hausdorff
/// distance); 0 for none.
double max_triangle_deviation(std::span<const Triangle> triangles, const core::Sphere& sphere);

/// Deviation integrated over the surface, divided by the area.
struct SurfaceDeviation {
    double mean = 0;  ///< ∫ |‖x − c‖ − r| dA / A
    double rms = 0;   ///< √(∫ (‖x − c‖ − r)² dA / A)
    double area = 0;  ///< A, from the same quadrature's weights (the exact triangle areas)
};
/// Quadrature: each triangle is cut into splits² congruent sub-triangles (splits ≥ 1), and
/// Dunavant's 7-point degree-5 rule is applied on each. The integrand is smooth except where a
/// triangle crosses the sphere (the kink of |·| in the mean), where the rule loses order.
/// \throw core::InvalidInput for splits < 1.
SurfaceDeviation surface_deviation(std::span<const Triangle> triangles, const core::Sphere& sphere,
                                   int splits = 2);

/// The two one-sided Hausdorff distances between the mesh surface M and the sphere S.
struct Hausdorff {
    double mesh_to_sphere = 0;  ///< max over x ∈ M of d(x, S): exact (max_triangle_deviation)
    double sphere_to_mesh = 0;  ///< max over sampled q ∈ S of d(q, M): a lower bound, see below
    double distance() const {
        return mesh_to_sphere > sphere_to_mesh ? mesh_to_sphere : sphere_to_mesh;
    }
};
/// The sphere side is the maximum of the exact distance d(q, M) (nearest point over all
/// triangles, found with a bounding-volume hierarchy) over a set of sphere points: `samples`
/// Fibonacci-lattice points, plus the radial projection of every triangle's first corner, its
/// centroid and every triangle's nearest point to the centre (where, for a mesh inscribed in
/// the sphere, the farthest sphere point from that face lies). It is a lower bound of the true
/// value that converges as `samples` grows.
/// \throw core::InvalidInput for an empty mesh or samples < 0.
Hausdorff hausdorff_to_sphere(std::span<const Triangle> triangles, const core::Sphere& sphere,
                              int samples = 4096);

/// Distance from `p` to the nearest point of any triangle (brute force over the span).
double distance_to_triangles(const core::Vec3& p, std::span<const Triangle> triangles);

/// Area and enclosed volume against the sphere's 4πr² and 4/3·πr³.
struct AreaVolume {
    double area = 0;
    double volume = 0;        ///< signed: positive when the faces point outwards
    double area_error = 0;    ///< (area − 4πr²) / 4πr²
    double volume_error = 0;  ///< (volume − 4/3·πr³) / (4/3·πr³)
};
/// The volume is Σ (a − c) · ((b − c) × (d − c)) / 6 over the triangles, relative to the
/// sphere's centre; it is the enclosed volume for a closed, consistently oriented mesh.
AreaVolume area_volume(std::span<const Triangle> triangles, const core::Sphere& sphere);

/// Every geometric error of a mesh against a sphere.
struct SphereError {
    double max_vertex_deviation = 0;
    double max_deviation = 0;  ///< exact, over the triangles' points
    SurfaceDeviation surface;
    Hausdorff hausdorff;
    AreaVolume area_volume;
};

struct SphereErrorOptions {
    int quadrature_splits = 2;     ///< see surface_deviation
    int hausdorff_samples = 4096;  ///< see hausdorff_to_sphere
};

SphereError sphere_error(std::span<const core::Vec3> points, std::span<const Triangle> triangles,
                         const core::Sphere& sphere, const SphereErrorOptions& opts = {});

/// All of the above for an OpenMesh mesh, taken as given.
template <core::OpenMeshMesh Mesh>
SphereError sphere_error(const Mesh& mesh, const core::Sphere& sphere,
                         const SphereErrorOptions& opts = {}) {
    const auto points = core::points_of(mesh);
    const auto triangles = triangles_of(mesh);
    return sphere_error(points, triangles, sphere, opts);
}

}  // namespace subdivkit::metrics
