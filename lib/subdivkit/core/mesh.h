#pragma once

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "subdivkit/core/vec3.h"

#include <concepts>

namespace subdivkit::core {

/// Traits of the toolkit's own mesh: double-precision points and normals.
struct DoubleTraits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};

/// The toolkit's mesh: an OpenMesh triangle mesh with double points.
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;
/// OpenMesh's default triangle mesh (float points); every operator accepts it too.
using TriMeshF = OpenMesh::TriMesh_ArrayKernelT<>;

}  // namespace subdivkit::core

// The two meshes are compiled once, in core (core/mesh.cpp), not again in every translation
// unit that names them: a 91-line test of the generic operators compiled 1.1 MB of code, 0.9 MB
// of it OpenMesh's class templates for these two meshes (their kernels, attribute kernels and
// property vectors). Declared here as explicit instantiations, they cost each such unit about a
// quarter of its compile time less (8.6 → 6.3 CPU-s for tests/subdiv/sqrt3_test.cpp under ASan +
// UBSan); inline members are still compiled where the optimiser inlines them.
#define SUBDIVKIT_OPENMESH_INSTANTIATIONS(EXTERN, Traits)                                  \
    EXTERN template class OpenMesh::TriMesh_ArrayKernelT<Traits>;                          \
    EXTERN template class OpenMesh::TriMeshT<OpenMesh::AttribKernelT<                      \
        OpenMesh::FinalMeshItemsT<Traits, true>, OpenMesh::TriConnectivity>>;              \
    EXTERN template class OpenMesh::PolyMeshT<OpenMesh::AttribKernelT<                     \
        OpenMesh::FinalMeshItemsT<Traits, true>, OpenMesh::TriConnectivity>>;              \
    EXTERN template class OpenMesh::AttribKernelT<OpenMesh::FinalMeshItemsT<Traits, true>, \
                                                  OpenMesh::TriConnectivity>;
#define SUBDIVKIT_OPENMESH_PROPERTY_INSTANTIATIONS(EXTERN)       \
    EXTERN template class OpenMesh::PropertyT<OpenMesh::Vec3d>;  \
    EXTERN template class OpenMesh::PropertyT<OpenMesh::Vec3f>;  \
    EXTERN template class OpenMesh::PropertyT<OpenMesh::Vec2f>;  \
    EXTERN template class OpenMesh::PropertyT<OpenMesh::Vec3uc>; \
    EXTERN template class OpenMesh::PropertyT<float>;            \
    EXTERN template class OpenMesh::PropertyT<int>;              \
    EXTERN template class OpenMesh::PropertyT<OpenMesh::Attributes::StatusInfo>;
SUBDIVKIT_OPENMESH_INSTANTIATIONS(extern, subdivkit::core::DoubleTraits)
SUBDIVKIT_OPENMESH_INSTANTIATIONS(extern, OpenMesh::DefaultTraits)
SUBDIVKIT_OPENMESH_PROPERTY_INSTANTIATIONS(extern)

namespace subdivkit::core {

/// Any OpenMesh array-kernel mesh (TriMesh or PolyMesh, any traits) whose points are 3-vectors.
/// Operators that need triangles check the face valences at run time, so a PolyMesh holding
/// only triangles is accepted and one holding a quad is rejected with a clear error.
template <class M>
concept OpenMeshMesh = requires(M& m, const M& cm, typename M::VertexHandle v) {
    typename M::Point;
    { cm.point(v) } -> std::convertible_to<typename M::Point>;
    { m.n_faces() } -> std::convertible_to<std::size_t>;
    m.resize(std::size_t{}, std::size_t{}, std::size_t{});
}
&&M::Point::size_ == 3;

/// A sphere: centre and radius (> 0).
struct Sphere {
    OpenMesh::Vec3d center{0.0, 0.0, 0.0};
    double radius = 1.0;
};

inline Sphere unit_sphere() { return {}; }

/// Converts any OpenMesh point to double precision.
template <class P>
OpenMesh::Vec3d to_vec3d(const P& p) {
    return {static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2])};
}

/// Converts a double vector to the point type `P` of some mesh (one rounding per component).
template <class P>
P from_vec3d(const OpenMesh::Vec3d& p) {
    using S = typename P::value_type;
    return P(static_cast<S>(p[0]), static_cast<S>(p[1]), static_cast<S>(p[2]));
}

}  // namespace subdivkit::core
