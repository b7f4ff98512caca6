#pragma once
// A scene to an image by the method it names (SCENE_FORMAT.md Part 2): the one place that
// chooses between the rasterizer, the ray tracer and radiosity, shared by the CLI and the Python module.

#include "subdivkit/core/buffers.h"
#include "subdivkit/radiosity/radiosity.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/scene/scene.h"
#include "subdivkit/trace/whitted.h"

#include <cstddef>

namespace subdivkit::render {

struct SceneRenderStats {
    scene::Method method = scene::Method::raster;
    std::size_t objects = 0;          // drawn or traced, the command-line mesh included
    double assembly_ms = 0;           // objects → world-space meshes
    raster::RenderStats raster;       // method raster: summed over the objects' draws
    trace::TraceStats trace;          // method raytrace
    radiosity::SolveStats radiosity;  // method radiosity: the solve (its assembly included)
    double draw_ms = 0;               // method radiosity: the rasterizer's image of the solution
    double total_ms() const {
        if (method == scene::Method::radiosity) return radiosity.total_ms() + draw_ms;
        return assembly_ms +
               (method == scene::Method::raster ? raster.total_ms() : trace.total_ms());
    }
};

struct SceneRenderOptions {
    int threads = 0;  // 0: one per core
    SceneRenderStats* stats = nullptr;
    radiosity::SolveOptions radiosity = {};  // method radiosity: memory budget, progress
    core::ProgressFn progress{};  // optional: raster::RenderOptions' or trace::TraceOptions' stages
};

/// Renders `scene` with `model` (the command-line mesh, optional) as one more object.
/// method raster: a scene without objects is exactly raster::render(*model, scene) (Part 1);
/// with objects, each is drawn into one framebuffer with its own materials. method raytrace:
/// trace::render of the assembled objects. method radiosity: radiosity::solve_scene, then
/// radiosity::render of the solution.
/// \throw core::InvalidInput for an invalid scene, an object that cannot be assembled (its key
///        path named), or nothing to render (no model and no objects).
raster::Image render_scene(const scene::Scene& scene, const core::MeshBuffers* model = nullptr,
                           const SceneRenderOptions& opts = {});

}  // namespace subdivkit::render
