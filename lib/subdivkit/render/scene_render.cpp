// Method dispatch: Part 1 scenes go to the rasterizer untouched; Part 2 scenes are assembled
// into world-space objects first, then drawn object by object, ray traced, or solved for
// radiosity and drawn with the solution's colours.

#include "subdivkit/render/scene_render.h"

#include "subdivkit/assembly/assembly.h"
#include "subdivkit/core/error.h"

#include <chrono>
#include <vector>

namespace subdivkit::render {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

raster::Image render_scene(const scene::Scene& scene, const core::MeshBuffers* model,
                           const SceneRenderOptions& opts) {
    scene::validate(scene);
    if (!model && scene.objects.empty())
        core::fail<core::InvalidInput>(
            "render: nothing to render (no model and no \"objects\" in the scene)");
    SceneRenderStats stats;
    stats.method = scene.method;
    stats.objects = scene.objects.size() + (model ? 1 : 0);
    raster::Image image;
    if (scene.method == scene::Method::radiosity) {
        radiosity::SolveOptions solve_opts = opts.radiosity;
        if (solve_opts.threads == 0) solve_opts.threads = opts.threads;
        const auto solution = radiosity::solve_scene(scene, model, solve_opts);
        stats.radiosity = solution.stats;
        stats.assembly_ms = solution.stats.assembly_ms;
        const auto t0 = Clock::now();
        image = radiosity::render(solution, scene, opts.threads);
        stats.draw_ms = ms_since(t0);
    } else if (scene.method == scene::Method::raster && scene.objects.empty()) {
        image = raster::render(
            *model, scene,
            {.threads = opts.threads, .stats = &stats.raster, .progress = opts.progress});
    } else {
        auto t0 = Clock::now();
        const auto objects = assembly::assemble(scene, model);
        stats.assembly_ms = ms_since(t0);
        if (scene.method == scene::Method::raytrace) {
            image = trace::render(
                objects, scene,
                {.threads = opts.threads, .stats = &stats.trace, .progress = opts.progress});
        } else {
            scene::Scene per_object = scene;
            per_object.objects.clear();
            per_object.model_matrix = glm::dmat4(1.0);  // the meshes are in world space already
            std::vector<raster::DrawCall> draws;
            for (const auto& o : objects) {
                per_object.material = o.material;
                per_object.back_material = o.back_material;
                per_object.two_sided = o.two_sided.value_or(scene.two_sided);
                per_object.cull = !o.two_sided   ? scene.cull
                                  : *o.two_sided ? scene::Cull::none
                                                 : scene::Cull::back;
                draws.push_back({&o.mesh, per_object});
            }
            image = raster::render(draws, {.threads = opts.threads,
                                           .stats = &stats.raster,
                                           .progress = opts.progress});
        }
    }
    if (opts.stats) *opts.stats = stats;
    return image;
}

}  // namespace subdivkit::render
