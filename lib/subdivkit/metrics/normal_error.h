#pragma once

#include "subdivkit/core/error.h"
#include "subdivkit/core/mesh.h"
#include "subdivkit/metrics/triangles.h"

#include <array>
#include <cstddef>
#include <span>

namespace subdivkit::metrics {

/// Statistics of an angular error, in radians.
struct AngleStats {
    double max = 0, mean = 0, rms = 0;
    std::size_t samples = 0;    ///< samples the statistics are over
    std::size_t undefined = 0;  ///< samples skipped because a normal was zero (no direction)
};

/// The angle (atan2(‖a × b‖, a · b)) between each vertex's normal and the sphere's true normal
/// there, (v − c)/‖v − c‖ (the normal at the vertex's radial projection, so a vertex off the
/// sphere is judged by the direction it is in). Plain mean and RMS over the vertices.
/// \throw core::InvalidInput when the counts differ.
AngleStats vertex_normal_error(std::span<const core::Vec3> points,
                               std::span<const core::Vec3> normals, const core::Sphere& sphere);

/// Inside triangles: the angle between the interpolated, re-normalised vertex normal
/// normalize(Σ λᵢ nᵢ) (what Phong shading uses) and the true normal at the radially projected
/// point, normalize(x − c). Sampled at the centroids of the density² congruent sub-triangles
/// of each triangle (density ≥ 1; barycentric λ = ((i + 1/3), (j + 1/3)) / density and
/// mirrored), so no sample lies on an edge; mean and RMS are weighted by triangle area.
/// \throw core::InvalidInput for density < 1, an index out of range or differing counts.
AngleStats interpolated_normal_error(std::span<const core::Vec3> points,
                                     std::span<const std::array<int, 3>> faces,
                                     std::span<const core::Vec3> normals,
                                     const core::Sphere& sphere, int density = 4);

template <core::OpenMeshMesh Mesh>
AngleStats vertex_normal_error(const Mesh& mesh, std::span<const core::Vec3> normals,
                               const core::Sphere& sphere) {
    const auto points = core::points_of(mesh);
    return vertex_normal_error(points, normals, sphere);
}

template <core::OpenMeshMesh Mesh>
AngleStats interpolated_normal_error(const Mesh& mesh, std::span<const core::Vec3> normals,
                                     const core::Sphere& sphere, int density = 4) {
    const auto points = core::points_of(mesh);
    const auto faces = core::corner_indices_of(mesh, "metrics");
    return interpolated_normal_error(points, faces, normals, sphere, density);
}

}  // namespace subdivkit::metrics
