#pragma once

#include <OpenMesh/Core/Geometry/VectorT.hh>

#include <cmath>
#include <limits>

namespace subdivkit::metrics {

/// The angle between two vectors in radians, in [0, π], as atan2(‖a × b‖, a · b): accurate
/// for nearly parallel vectors, where acos of a normalised dot product loses half its digits.
/// NaN when either vector is zero (the angle is undefined).
inline double angle_between(const OpenMesh::Vec3d& a, const OpenMesh::Vec3d& b) {
    if (a.sqrnorm() == 0.0 || b.sqrnorm() == 0.0) return std::numeric_limits<double>::quiet_NaN();
    return std::atan2(OpenMesh::cross(a, b).norm(), OpenMesh::dot(a, b));
}

}  // namespace subdivkit::metrics
