#pragma once
// Invariant checks of a refined sphere mesh, each independent of how the mesh was made: they
// read a plain copy of the points and the faces' corner triples (`Geometry`), never OpenMesh's
// halfedges, and the geometric predicates are CGAL's exact ones.

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/core/mesh.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace subdivkit::stress {

using Face = std::array<int, 3>;

/// A mesh as plain arrays: points converted exactly to double, faces as corner triples in face
/// order (counter-clockwise seen from the front).
struct Geometry {
    std::vector<core::Vec3> points;
    std::vector<Face> faces;
};

/// \throw core::TopologyError for a face that is not a triangle.
template <core::OpenMeshMesh Mesh>
Geometry geometry_of(const Mesh& mesh);

/// Faces classified by CGAL's exact predicates on the stored coordinates.
struct FaceClasses {
    std::size_t degenerate = 0;  ///< corners collinear (or equal): zero area, exactly
    std::size_t inverted = 0;    ///< not degenerate, but `centre` is not strictly behind the face
                                 ///< (its normal points inward or the plane passes through it)
};
/// \throw core::InvalidInput for a corner index out of range.
FaceClasses classify_faces(const Geometry& g, const core::Vec3& centre);

/// Combinatorial structure, from the corner triples alone.
struct TopologyCheck {
    bool closed_manifold = false;  ///< every edge in exactly two faces, every vertex one fan
    bool oriented = false;         ///< every directed edge used once and its reverse once
    long long euler = 0;           ///< V − E + F (E = distinct undirected edges)
    std::string problem;           ///< the first problem found, empty when none
};
TopologyCheck check_topology(const Geometry& g);

/// Number of pairs of faces that intersect other than in a shared edge or vertex, by CGAL's
/// Polygon Mesh Processing (`self_intersections`, exact predicates). Cost O(F log F) with a
/// large constant: call it on small levels only.
/// \pre check_topology(g).closed_manifold and no degenerate face.
std::size_t count_self_intersections(const Geometry& g);

/// max over vertices of |‖v − c‖ − r| / r, evaluated in long double (64-bit significand), so the
/// measurement itself adds far less error than the double values it judges.
double max_relative_radial_error(std::span<const core::Vec3> points, const core::Sphere& sphere);

/// The smallest interior angle over the faces, in degrees (the angle opposite each face's
/// shortest side, in the atan2 form). 0 for a face with a zero-length side; 180 for no faces.
double min_angle_degrees(const Geometry& g);

/// 64-bit FNV-1a hash of the mesh's point bytes (in their own precision) and corner indices:
/// equal hashes for bit-identical meshes.
template <core::OpenMeshMesh Mesh>
std::uint64_t mesh_hash(const Mesh& mesh);

// ---- templates ------------------------------------------------------------------------------

template <core::OpenMeshMesh Mesh>
Geometry geometry_of(const Mesh& mesh) {
    return {core::points_of(mesh), core::corner_indices_of(mesh, "stress")};
}

namespace detail {
struct Fnv1a {
    std::uint64_t h = 14695981039346656037ull;
    void add(const void* data, std::size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    }
};
}  // namespace detail

template <core::OpenMeshMesh Mesh>
std::uint64_t mesh_hash(const Mesh& mesh) {
    detail::Fnv1a fnv;
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        fnv.add(p.data(), sizeof(p[0]) * 3);
    }
    for (auto f : mesh.faces())
        for (auto v : mesh.fv_range(f)) {
            const int i = v.idx();
            fnv.add(&i, sizeof i);
        }
    return fnv.h;
}

}  // namespace subdivkit::stress
