#pragma once
// The ray engine: an acceleration structure over world-space triangle meshes, built once, and
// the two queries a ray tracer needs, nearest hit and any hit. Our own interface over Intel
// Embree 3 (the only file that includes Embree's headers is engine.cpp), so that shading code
// never sees Embree and a second engine could replace it.

#include "subdivkit/core/buffers.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <span>

#include <glm/glm.hpp>

namespace subdivkit::rays {

/// origin + t · direction for t in [t_min, t_max]; direction need not be unit (t scales with it).
struct Ray {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0, 0.0, -1.0};
    double t_min = 0.0;
    double t_max = std::numeric_limits<double>::infinity();
};

/// The nearest intersection: mesh and triangle index, ray parameter, and barycentrics with
/// point = (1 − u − v)·A + u·B + v·C for the triangle's corners A, B, C in index order.
struct Hit {
    static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
    std::uint32_t mesh = none;
    std::uint32_t triangle = 0;
    double t = 0.0, u = 0.0, v = 0.0;
    bool found() const { return mesh != none; }
};

/// Which hits a nearest-hit query accepts: every one, or only front faces (counter-clockwise
/// seen from the ray's origin side) or only back faces; a rejected hit lets the ray go on.
enum class Facing { any, front, back };

/// Builds the structure once (single-threaded, so it is the same for every thread count) and
/// answers queries from any number of threads at once. Meshes are copied into the engine.
class Engine {
public:
    /// \throw core::InvalidInput for an index out of range or inconsistent buffers;
    ///        std::runtime_error when Embree fails (its error code in the message).
    explicit Engine(std::span<const core::MeshBuffers> meshes);
    ~Engine();
    Engine(const Engine&) = delete;
    Engine& operator=(const Engine&) = delete;

    /// The nearest hit with t in [t_min, t_max] among the faces `accept` admits.
    Hit nearest(const Ray& ray, Facing accept = Facing::any) const;
    /// Whether any surface intersects the ray within [t_min, t_max] (stops at the first).
    bool occluded(const Ray& ray) const;

    std::size_t triangle_count() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace subdivkit::rays
