#pragma once
// Whitted ray tracing of an assembled scene (docs/SCENE_FORMAT.md, Part 2 "method raytrace"):
// primary rays through sample centres, nearest hit, the shared local light model
// (lighting::LightingProgram) with per-light shadow visibility, recursive mirror reflection
// with kr to raytrace.max_depth, background on a miss, one clamp at the end. Ray queries go
// through rays::Engine; nothing here knows Embree.

#include "subdivkit/assembly/assembly.h"
#include "subdivkit/core/progress.h"
#include "subdivkit/lighting/lighting.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/rays/engine.h"
#include "subdivkit/scene/scene.h"

#include <cstdint>
#include <span>
#include <vector>

namespace subdivkit::trace {

/// Rays traced, by kind, and what was skipped as not needed.
struct TraceStats {
    double build_ms = 0, trace_ms = 0, resolve_ms = 0;  // wall clock
    std::uint64_t primary = 0;                          // one per sample
    std::uint64_t shadow = 0;                           // any-hit queries towards a light
    std::uint64_t reflection = 0;                       // nearest-hit queries along R
    std::uint64_t hits = 0;  // primary and reflection rays that hit a surface
    /// Shadow rays not traced because the light's direct term was exactly zero at the point
    /// (N·L ≤ 0 without a specular term there, outside a spot cone, kd·Ld = ks·Ls = 0).
    std::uint64_t shadow_skipped_zero = 0;
    /// Shadow rays not traced because the scene is one convex object (it cannot shadow itself
    /// where its facets face the light; SCENE_FORMAT.md allows skipping them).
    std::uint64_t shadow_skipped_convex = 0;
    std::size_t triangles = 0;
    double total_ms() const { return build_ms + trace_ms + resolve_ms; }
};

/// Every ray a render traced, by kind, in tile order (so the same for every thread count): for
/// measuring the engine alone on exactly the tracer's rays (tests/bench/trace_bench.cpp).
struct RayRecord {
    std::vector<rays::Ray> primary, shadow, reflection;
};

struct TraceOptions {
    int threads = 0;     // 0: std::thread::hardware_concurrency()
    int tile_size = 32;  // samples per tile side; tiles are independent, so the image does not
                         // depend on the thread count
    TraceStats* stats = nullptr;
    RayRecord* record = nullptr;  // filled when set (costs memory: 3 × 56 bytes per ray)
    core::ProgressFn progress{};  // optional: "tiles traced", per tile
};

/// Offset of a secondary ray's origin along the geometric normal, on the side the ray leaves
/// from: epsilon_scale · max(1, the largest absolute world coordinate of the scene).
inline constexpr double epsilon_scale = 1e-5;

/// The shadow ray from point `p` (unit geometric normal `ng`) towards light `l`: it leaves p
/// by `epsilon` along ±ng on the light's side and, for a positional light, ends `epsilon`
/// short of it (the open segment to the light). False when a positional light is within
/// epsilon of p (nothing can be between them: the light is visible).
bool shadow_ray(const lighting::PreparedLight& l, const glm::dvec3& p, const glm::dvec3& ng,
                double epsilon, rays::Ray& out);

/// Ray traces `objects` under `scene` (camera, lights, shading, ssaa, raytrace options; the
/// objects carry their own materials). Primary rays honour `cull` and the near/far planes
/// like the rasterizer; secondary rays see every face.
/// \throw core::InvalidInput for an invalid scene (scene::validate, e.g. gouraud shading).
raster::Image render(std::span<const assembly::Object> objects, const scene::Scene& scene,
                     const TraceOptions& opts = {});

}  // namespace subdivkit::trace
