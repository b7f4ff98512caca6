// The explicit instantiations core/mesh.h declares: OpenMesh's class templates for
// core::TriMesh and core::TriMeshF, compiled here once for every module, test and user (a
// definition may follow the header's declaration of the same instantiation).
#include "subdivkit/core/mesh.h"

SUBDIVKIT_OPENMESH_INSTANTIATIONS(, subdivkit::core::DoubleTraits)
SUBDIVKIT_OPENMESH_INSTANTIATIONS(, OpenMesh::DefaultTraits)
SUBDIVKIT_OPENMESH_PROPERTY_INSTANTIATIONS()
