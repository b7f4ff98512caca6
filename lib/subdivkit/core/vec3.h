#pragma once
// The toolkit's one 3-vector: OpenMesh's double vector, the point and normal type of
// core::TriMesh. Every module names it `core::Vec3`; none declares its own.

#include <OpenMesh/Core/Geometry/VectorT.hh>

namespace subdivkit::core {

using Vec3 = OpenMesh::Vec3d;

}  // namespace subdivkit::core
