#pragma once
// The reference libraries' refinement, wrapped once: the compare schemes (one step, then every
// vertex projected, schemes.h) and the peer benchmark (tests/bench/peers.cpp: all levels in
// one call, as each library is meant to be used) both run these.

#include "subdivkit/core/mesh.h"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace subdivkit::compare {

/// A position as OpenSubdiv's PrimvarRefiner wants it: Clear() and AddWithWeight(). Double
/// precision; OpenSubdiv's stencil weights are float.
struct OsdPoint {
    double x = 0, y = 0, z = 0;
    void Clear() { x = y = z = 0; }
    void AddWithWeight(const OsdPoint& p, float w) {
        x += static_cast<double>(w) * p.x;
        y += static_cast<double>(w) * p.y;
        z += static_cast<double>(w) * p.z;
    }
};

/// How the refined points are placed: Loop's vertex weights (Interpolate), or linearly
/// (InterpolateVarying: edge midpoints, old vertices kept, i.e. our midpoint 1→4).
enum class OsdWeights { loop, linear };

struct OsdTopology;  // OpenSubdiv's TopologyRefiner, kept out of this header

/// OpenSubdiv Far's uniform Loop refinement of a triangle mesh, every level's points kept.
struct OsdRefinement {
    OsdRefinement();
    OsdRefinement(OsdRefinement&&) noexcept;
    OsdRefinement& operator=(OsdRefinement&&) noexcept;
    ~OsdRefinement();

    std::unique_ptr<OsdTopology> topology;
    std::vector<OsdPoint> points;  ///< level 0's, then level 1's, …
    int levels = 0;

    /// The last level's points.
    std::span<const OsdPoint> finest() const;
    /// The last level's triangles, three vertex indices each (into finest()).
    std::vector<std::uint32_t> finest_triangles() const;
};

/// Refines `triangles` over `vertices` `levels` times with one TopologyRefiner (Loop scheme,
/// boundary edges only), the points interpolated level by level; `after_level`, when set,
/// runs on each new level's points before the next level is interpolated from them.
/// \throw core::TopologyError when OpenSubdiv rejects the topology.
OsdRefinement osd_refine(std::span<const std::array<double, 3>> vertices,
                         std::span<const std::array<int, 3>> triangles, int levels,
                         OsdWeights weights,
                         const std::function<void(std::span<OsdPoint>)>& after_level = {});

/// OpenMesh's Subdivider::Uniform::LoopT applied `steps` times to `mesh`, garbage collected.
/// \throw core::InvalidInput when the subdivider refuses the mesh.
void om_loop(core::TriMesh& mesh, int steps);

}  // namespace subdivkit::compare
