// The ray tracer on the example scenes of data/scenes/objects at 1024 × 1024 (ssaa 1):
//   BM_RenderScene/<scene>/<method>/<threads>: a whole render_scene() (assembly, BVH build,
//     tracing or rasterizing); for raytrace the counters give the rays per second of the
//     tracing phase alone, by kind and in total.
//   BM_EngineBound/<scene>/<threads>: the engine's upper bound, exactly the rays that render
//     traced (recorded once), through rays::Engine (rtcIntersect1 / rtcOccluded1 and nothing
//     else: no shading, no recursion), split over the same threads; rays per second by kind.
// scenes: 0 shadow_floor, 1 mirror_spheres, 2 schemes_spotlight.

#include "subdivkit/assembly/assembly.h"
#include "subdivkit/rays/engine.h"
#include "subdivkit/render/scene_render.h"
#include "subdivkit/scene/scene.h"
#include "subdivkit/trace/whitted.h"

#include <benchmark/benchmark.h>

#include "bench/timed_parallel.h"

#include <array>
#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#ifndef SUBDIVKIT_SOURCE_DIR
#error "SUBDIVKIT_SOURCE_DIR must name the source tree"
#endif

namespace {

using namespace subdivkit;
using Clock = std::chrono::steady_clock;

constexpr std::array<const char*, 3> scene_names{"shadow_floor", "mirror_spheres",
                                                 "schemes_spotlight"};

scene::Scene bench_scene(std::int64_t index, scene::Method method) {
    auto s = scene::read_scene(std::string(SUBDIVKIT_SOURCE_DIR) + "/data/scenes/objects/" +
                               scene_names[static_cast<std::size_t>(index)] + ".json");
    s.image.width = s.image.height = 1024;
    s.ssaa = 1;
    s.method = method;
    return s;
}

void BM_RenderScene(benchmark::State& state) {
    const auto method = state.range(1) == 0 ? scene::Method::raster : scene::Method::raytrace;
    const auto s = bench_scene(state.range(0), method);
    const int threads = static_cast<int>(state.range(2));
    render::SceneRenderStats st;
    double trace_ms = 0;
    for (auto _ : state) {
        auto image = render::render_scene(s, nullptr, {.threads = threads, .stats = &st});
        benchmark::DoNotOptimize(image.rgb.data());
        trace_ms += st.trace.trace_ms;
    }
    state.SetLabel(std::string(scene_names[static_cast<std::size_t>(state.range(0))]) +
                   (method == scene::Method::raster ? " raster" : " raytrace"));
    if (method == scene::Method::raytrace) {
        const double seconds = trace_ms / 1000.0 / static_cast<double>(state.iterations());
        const auto& t = st.trace;
        state.counters["primary_per_s"] = static_cast<double>(t.primary) / seconds;
        state.counters["shadow_per_s"] = static_cast<double>(t.shadow) / seconds;
        state.counters["reflection_per_s"] = static_cast<double>(t.reflection) / seconds;
        state.counters["rays_per_s"] = static_cast<double>(t.primary + t.shadow + t.reflection) /
                                       seconds;
        state.counters["build_ms"] = t.build_ms;
    }
}
BENCHMARK(BM_RenderScene)
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {1, 2}})
    ->ArgNames({"scene", "raytrace", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

using bench::timed_parallel;

void BM_EngineBound(benchmark::State& state) {
    const auto s = bench_scene(state.range(0), scene::Method::raytrace);
    const int threads = static_cast<int>(state.range(1));
    const auto objects = assembly::assemble(s);
    trace::RayRecord record;
    (void)trace::render(objects, s, {.threads = threads, .record = &record});
    std::vector<core::MeshBuffers> meshes;
    for (const auto& o : objects) meshes.push_back(o.mesh);
    const rays::Engine engine(meshes);
    const rays::Facing accept = s.cull == scene::Cull::back    ? rays::Facing::front
                                : s.cull == scene::Cull::front ? rays::Facing::back
                                                               : rays::Facing::any;
    std::atomic<std::uint64_t> sink{0};
    double primary_s = 0, shadow_s = 0, reflection_s = 0;
    for (auto _ : state) {
        primary_s += timed_parallel(record.primary.size(), threads, [&](std::size_t i) {
            if (engine.nearest(record.primary[i], accept).found())
                sink.fetch_add(1, std::memory_order_relaxed);
        });
        shadow_s += timed_parallel(record.shadow.size(), threads, [&](std::size_t i) {
            if (engine.occluded(record.shadow[i])) sink.fetch_add(1, std::memory_order_relaxed);
        });
        reflection_s += timed_parallel(record.reflection.size(), threads, [&](std::size_t i) {
            if (engine.nearest(record.reflection[i]).found())
                sink.fetch_add(1, std::memory_order_relaxed);
        });
    }
    benchmark::DoNotOptimize(sink.load());
    const double n = static_cast<double>(state.iterations());
    state.SetLabel(scene_names[static_cast<std::size_t>(state.range(0))]);
    state.counters["primary_per_s"] = static_cast<double>(record.primary.size()) * n / primary_s;
    state.counters["shadow_per_s"] = record.shadow.empty()
                                         ? 0.0
                                         : static_cast<double>(record.shadow.size()) * n / shadow_s;
    state.counters["reflection_per_s"] = record.reflection.empty()
                                             ? 0.0
                                             : static_cast<double>(record.reflection.size()) * n /
                                                   reflection_s;
    state.counters["rays_per_s"] = static_cast<double>(record.primary.size() +
                                                       record.shadow.size() +
                                                       record.reflection.size()) *
                                   n / (primary_s + shadow_s + reflection_s);
}
BENCHMARK(BM_EngineBound)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->ArgNames({"scene", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
