#pragma once

#include "subdivkit/core/mesh.h"
#include "subdivkit/metrics/triangles.h"

#include <cstddef>
#include <map>
#include <span>

namespace subdivkit::metrics {

/// Shape of one triangle.
struct TriangleShape {
    double min_angle = 0, max_angle = 0;  ///< interior angles, radians (atan2 form)
    double aspect = 0;      ///< R / (2 r_in): circumradius over twice the inradius; 1 when
                            ///< equilateral, +∞ when degenerate
    double edge_ratio = 0;  ///< longest / shortest side; +∞ with a zero-length side
};
TriangleShape triangle_shape(const Triangle& t);

/// Triangle quality of a whole mesh. Angles in degrees.
struct Quality {
    double min_angle = 0, max_angle = 0;  ///< smallest and largest interior angle, degrees
    double max_aspect = 0, mean_aspect = 0;
    double max_edge_ratio = 0, mean_edge_ratio = 0;
    std::size_t degenerate = 0;          ///< triangles of zero area (left out of the means)
    std::map<int, std::size_t> valence;  ///< vertex valence (edges at the vertex) → vertex count
};

/// Angles, aspect and edge ratios over the triangles; the valence histogram is left empty.
Quality triangle_quality(std::span<const Triangle> triangles);

/// triangle_quality plus the valence histogram of the mesh's (non-isolated) vertices.
template <core::OpenMeshMesh Mesh>
Quality triangle_quality(const Mesh& mesh) {
    const auto triangles = triangles_of(mesh);
    Quality q = triangle_quality(std::span<const Triangle>(triangles));
    for (auto v : mesh.vertices())
        if (!mesh.is_isolated(v)) ++q.valence[static_cast<int>(mesh.valence(v))];
    return q;
}

}  // namespace subdivkit::metrics
