#pragma once

#include "subdivkit/core/error.h"
#include "subdivkit/core/mesh.h"

#include <OpenMesh/Core/Geometry/VectorT.hh>

#include <cmath>
#include <concepts>

namespace subdivkit::subdiv {

/// Moves a new vertex from where its rule put it to where it belongs (double precision).
/// Any callable `Vec3d(const Vec3d&)` is a projector; a user's own may throw to reject a point.
template <class P>
concept Projector = requires(const P& project, const OpenMesh::Vec3d& p) {
    { project(p) } -> std::convertible_to<OpenMesh::Vec3d>;
};

/// A projector that also knows the unit normal of its surface (for analytic vertex normals).
template <class P>
concept SurfaceProjector = Projector<P> && requires(const P& project, const OpenMesh::Vec3d& p) {
    { project.normal(p) } -> std::convertible_to<OpenMesh::Vec3d>;
};

/// Leaves new vertices where the rule put them (plain, unprojected subdivision).
struct NoProjection {
    OpenMesh::Vec3d operator()(const OpenMesh::Vec3d& p) const { return p; }
};

/// Moves a point radially onto a sphere, computed relative to its centre:
/// c + r·u with u = (p − c)·(1/‖p − c‖), the unit direction `normal(p)`: one square root and
/// one division per point, and the projected point's unit normal comes with it (the direct
/// sphere path writes u as the normal of every new vertex). The centre-relative form keeps a
/// small sphere far from the origin as accurate as its own coordinates allow. Accuracy against
/// long double: tests/sphere/projection_accuracy_test.
struct SphereProjection {
    core::Sphere sphere;

    SphereProjection() = default;
    explicit SphereProjection(const core::Sphere& s) : sphere(s) {
        if (!(s.radius > 0.0) || !std::isfinite(s.radius))
            core::fail<core::InvalidInput>("SphereProjection: radius ", s.radius,
                                           " is not a positive finite number");
        if (!std::isfinite(s.center[0]) || !std::isfinite(s.center[1]) ||
            !std::isfinite(s.center[2]))
            core::fail<core::InvalidInput>("SphereProjection: centre (", s.center,
                                           ") is not finite");
    }

    OpenMesh::Vec3d operator()(const OpenMesh::Vec3d& p) const {
        const OpenMesh::Vec3d d = p - sphere.center;
        const double len = d.norm();
        if (!(len > 0.0))
            core::fail<core::InvalidInput>("SphereProjection: point (", p,
                                           ") is at the projection centre; its direction is "
                                           "undefined");
        return on_sphere(d * (1.0 / len));
    }

    /// The outward unit normal at (the radial projection of) `p`: (p − c)·(1/‖p − c‖), one
    /// square root and one division (a reciprocal and three products instead of three
    /// quotients: within 2 ulp of the exact unit normal, tests/sphere/projection_accuracy_test).
    OpenMesh::Vec3d normal(const OpenMesh::Vec3d& p) const {
        const OpenMesh::Vec3d d = p - sphere.center;
        const double len = d.norm();
        if (!(len > 0.0))
            core::fail<core::InvalidInput>("SphereProjection::normal: point (", p,
                                           ") is at the centre");
        return d * (1.0 / len);
    }

    /// The point c + r·u of the sphere in the unit direction `u`: `operator()(p)` is
    /// `on_sphere(normal(p))`, bit for bit.
    OpenMesh::Vec3d on_sphere(const OpenMesh::Vec3d& u) const {
        return sphere.center + u * sphere.radius;
    }
};

}  // namespace subdivkit::subdiv
