// The rasterizer's side of the render benchmark: a level-6 midpoint sphere (16384 triangles,
// analytic normals) at 1024 × 1024, each shading mode, the lecture's white light. Reports
// milliseconds per frame (the benchmark's time) and per stage (counters vertex_ms, setup_ms,
// raster_ms, resolve_ms: the mean over the iterations), and frames per second.
//   BM_Render/<mode>/<threads>/<skip>: skip = 1 drops inactive lighting terms (the default),
//   0 evaluates every term of every light (the same image, for what the skipping saves).

#include "smoke.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include <benchmark/benchmark.h>

namespace {

using namespace subdivkit;

const core::MeshBuffers& level6_sphere() {
    static const core::MeshBuffers buffers = [] {
        auto mesh = shapes::make_solid(shapes::Base::tetrahedron);
        const subdiv::SphereProjection sphere(core::Sphere{{0, 0, 0}, 1.0});
        subdiv::subdivide(mesh, subdiv::Scheme::midpoint, 6, sphere);
        return core::to_indexed_buffers(mesh, normals::analytic_normals(mesh, sphere));
    }();
    return buffers;
}

scene::Scene bench_scene(scene::Shading shading, bool extra_lights) {
    scene::Scene s;
    s.image.width = s.image.height = 1024;
    s.shading = shading;
    s.lights[0].ambient = {0.2, 0.2, 0.2};
    if (extra_lights) {
        // Lights that cost nothing once skipped: one contributing nothing, one with no
        // specular colour, both with attenuation (1, 0, 0).
        s.lights.push_back(scene::Light{
            .position = {-2, 1, 2, 1}, .diffuse = {0, 0, 0}, .specular = {0, 0, 0}});
        s.lights.push_back(scene::Light{
            .position = {0, -3, 1, 0}, .diffuse = {0.2, 0.2, 0.3}, .specular = {0, 0, 0}});
    }
    return s;
}

void BM_Render(benchmark::State& state) {
    const auto shading = static_cast<scene::Shading>(state.range(0));
    const int threads = static_cast<int>(state.range(1));
    const bool skip = state.range(2) != 0;
    const bool extra_lights = state.range(3) != 0;
    const auto& mesh = level6_sphere();
    const auto s = bench_scene(shading, extra_lights);
    raster::RenderStats stats, sum;
    for (auto _ : state) {
        auto image = raster::render(
            mesh, s, {.threads = threads, .skip_inactive_terms = skip, .stats = &stats});
        benchmark::DoNotOptimize(image.rgb.data());
        sum.vertex_ms += stats.vertex_ms;
        sum.setup_ms += stats.setup_ms;
        sum.raster_ms += stats.raster_ms;
        sum.resolve_ms += stats.resolve_ms;
    }
    const double n = static_cast<double>(state.iterations());
    state.counters["vertex_ms"] = sum.vertex_ms / n;
    state.counters["setup_ms"] = sum.setup_ms / n;
    state.counters["raster_ms"] = sum.raster_ms / n;
    state.counters["resolve_ms"] = sum.resolve_ms / n;
    state.counters["fragments"] = static_cast<double>(stats.fragments);
    state.counters["fps"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(mesh.triangle_count()));
    state.SetLabel(std::string(scene::to_string(shading)) + (skip ? "" : " all-terms") +
                   (extra_lights ? " +2 idle lights" : ""));
}

void modes(benchmark::internal::Benchmark* b) {
    b->ArgNames({"mode", "threads", "skip", "idle_lights"});
    for (int mode = 0; mode < 4; ++mode)
        for (int threads : {1, 2}) b->Args({mode, threads, 1, 0});
    for (int mode = 0; mode < 4; ++mode)
        for (int skip : {1, 0}) b->Args({mode, 1, skip, 1});
}

BENCHMARK(BM_Render)
    ->Apply(modes)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(subdivkit::bench::min_time(0.5));

}  // namespace

BENCHMARK_MAIN();
