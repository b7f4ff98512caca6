// Method dispatch: Part 1 scenes go to the rasterizer untouched; Part 2 scenes are assembled
// into world-space objects first, then drawn object by object or ray traced.

#include "subdivkit/render/scene_render.h"

#include "subdivkit/assembly/assembly.h"
#include "subdivkit/core/error.h"

#include <chrono>

namespace subdivkit::render {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void add(raster::RenderStats& sum, const raster::RenderStats& s) {
    sum.vertex_ms += s.vertex_ms;
    sum.setup_ms += s.setup_ms;
    sum.raster_ms += s.raster_ms;
    sum.overlay_ms += s.overlay_ms;
    sum.triangles += s.triangles;
    sum.culled += s.culled;
    sum.rejected += s.rejected;
    sum.clipped += s.clipped;
    sum.rasterized += s.rasterized;
    sum.fragments += s.fragments;
    sum.lit_vertices += s.lit_vertices;
}

}  // namespace

raster::Image render_scene(const scene::Scene& scene, const core::MeshBuffers* model,
                           const SceneRenderOptions& opts) {
    scene::validate(scene);
    if (!model && scene.objects.empty())
        core::fail<core::InvalidInput>("render: nothing to render (no model and no \"objects\" in the scene)");
    SceneRenderStats stats;
    stats.method = scene.method;
    stats.objects = scene.objects.size() + (model ? 1 : 0);
    raster::Image image;
    if (scene.method == scene::Method::raster && scene.objects.empty()) {
        image = raster::render(*model, scene,
                               {.threads = opts.threads, .stats = &stats.raster, .progress = opts.progress});
    } else {
        auto t0 = Clock::now();
        const auto objects = assembly::assemble(scene, model);
        stats.assembly_ms = ms_since(t0);
        if (scene.method == scene::Method::raytrace) {
            image = trace::render(objects, scene,
                                  {.threads = opts.threads, .stats = &stats.trace, .progress = opts.progress});
        } else {
            const int s = scene.ssaa;
            raster::Framebuffer fb(scene.image.width * s, scene.image.height * s);
            fb.clear(scene.image.background);
            scene::Scene per_object = scene;
            per_object.objects.clear();
            per_object.model_matrix = glm::dmat4(1.0);  // the meshes are in world space already
            for (const auto& o : objects) {
                per_object.material = o.material;
                per_object.back_material = o.back_material;
                raster::RenderStats one;
                raster::draw(o.mesh, per_object, fb,
                             {.threads = opts.threads, .stats = &one, .progress = opts.progress});
                add(stats.raster, one);
            }
            t0 = Clock::now();
            image = raster::resolve(fb, s);
            stats.raster.resolve_ms = ms_since(t0);
        }
    }
    if (opts.stats) *opts.stats = stats;
    return image;
}

}  // namespace subdivkit::render
