// The explicit instantiations core/mesh.h declares: OpenMesh's class templates for
// core::TriMesh and core::TriMeshF, compiled here once for every module, test and user (a
// definition may follow the header's declaration of the same instantiation).

// An explicit instantiation compiles every member, also those no caller uses. One of them,
// OpenMesh's PropertyT<Vec3uc>::push_back (reached through the attribute kernel's colours),
// appends a default-constructed colour, which OpenMesh's VectorT leaves uninitialised: GCC 12
// at -O3 says so, about OpenMesh's code. That warning alone is off, in this file alone; GCC
// places it in the standard headers, so the pragma comes before every include and the file is
// compiled on its own, outside the unity build (lib/CMakeLists.txt).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "subdivkit/core/mesh.h"

SUBDIVKIT_OPENMESH_INSTANTIATIONS(, subdivkit::core::DoubleTraits)
SUBDIVKIT_OPENMESH_INSTANTIATIONS(, OpenMesh::DefaultTraits)
SUBDIVKIT_OPENMESH_PROPERTY_INSTANTIATIONS()
