// Our rasterizer against Mesa's llvmpipe on the same scene, in the same run, with the same
// thread count: a level-6 midpoint sphere (tetrahedron base, 16 384 triangles, analytic
// normals) at 1024×1024 in each shading mode. Both sides are timed from MeshBuffers + Scene to
// an 8-bit RGB image in memory: ours is raster::render; llvmpipe's is the reference renderer's
// render() (vertex upload, draw, glReadPixels of the float colour, rounding), with its shader
// programs compiled once beforehand (a warm-up iteration), as a GL application would.
//
// Thread count: LP_NUM_THREADS when set, else std::thread::hardware_concurrency(); it is given
// to raster::RenderOptions::threads and exported as LP_NUM_THREADS before the first OSMesa
// context of the process exists (llvmpipe reads it once, when its screen is created).
// After the benchmarks, a table prints each mode's ours / llvmpipe ratio of median real times,
// and the ratio to llvmpipe's draw alone (clear, draw, glFinish; counter draw_ms), which leaves
// out the reference's CPU side (flat unwelding, upload) and its float readback.
//
//   build/bench/gl_reference_bench --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true

#include "gl_reference/image_compare.h"
#include "gl_reference/reference_renderer.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

using namespace subdivkit;

namespace {

int thread_count() {
    static const int n = [] {
        if (const char* env = std::getenv("LP_NUM_THREADS"); env != nullptr && *env != '\0')
            return std::atoi(env);
        const int hw = static_cast<int>(std::thread::hardware_concurrency());
        return hw > 0 ? hw : 1;
    }();
    return n;
}

gl_reference::ReferenceRenderer& llvmpipe() {
    static gl_reference::ReferenceRenderer* r = [] {
        setenv("LP_NUM_THREADS", std::to_string(thread_count()).c_str(), 1);
        return new gl_reference::ReferenceRenderer();  // lives until exit, with the GL context
    }();
    return *r;
}

const core::MeshBuffers& sphere_level6() {
    static const core::MeshBuffers buffers = [] {
        auto mesh = shapes::tetrahedron();
        const subdiv::SphereProjection sphere(core::unit_sphere());
        subdiv::subdivide(mesh, subdiv::Scheme::midpoint, 6, sphere);
        const auto n = normals::analytic_normals(mesh, sphere);
        return core::to_indexed_buffers(mesh, n);
    }();
    return buffers;
}

scene::Scene bench_scene(scene::Shading shading) {
    scene::Scene s;
    s.image.width = 1024;
    s.image.height = 1024;
    s.shading = shading;
    return s;
}

const scene::Shading modes[] = {scene::Shading::flat, scene::Shading::gouraud,
                                scene::Shading::phong, scene::Shading::blinn_phong};

scene::Shading mode_of(const benchmark::State& state) { return modes[state.range(0)]; }

void set_counters(benchmark::State& state) {
    state.SetLabel(std::string(scene::to_string(mode_of(state))) + ", " +
                   std::to_string(thread_count()) + " threads");
    state.SetItemsProcessed(state.iterations() *
                            static_cast<std::int64_t>(sphere_level6().triangle_count()));
}

void BM_Ours(benchmark::State& state) {
    const auto& mesh = sphere_level6();
    const scene::Scene s = bench_scene(mode_of(state));
    const raster::RenderOptions opts{.threads = thread_count()};
    for (auto _ : state) {
        auto image = raster::render(mesh, s, opts);
        benchmark::DoNotOptimize(image.rgb.data());
    }
    set_counters(state);
}

void BM_Llvmpipe(benchmark::State& state) {
    const auto& mesh = sphere_level6();
    const scene::Scene s = bench_scene(mode_of(state));
    auto& gl = llvmpipe();
    benchmark::DoNotOptimize(gl.render(mesh, s).rgb.data());  // compiles the program once
    gl_reference::ReferenceTimings sum, one;
    for (auto _ : state) {
        auto image = gl.render(mesh, s, &one);
        benchmark::DoNotOptimize(image.rgb.data());
        sum.prepare_ms += one.prepare_ms;
        sum.draw_ms += one.draw_ms;
        sum.readback_ms += one.readback_ms;
    }
    set_counters(state);
    const auto avg = benchmark::Counter::kAvgIterations;
    state.counters["prepare_ms"] = benchmark::Counter(sum.prepare_ms, avg);
    state.counters["draw_ms"] = benchmark::Counter(sum.draw_ms, avg);
    state.counters["readback_ms"] = benchmark::Counter(sum.readback_ms, avg);
}

/// Console output as usual, plus the real time of each run kept for the ratio table: the
/// median aggregate when --benchmark_repetitions gives one, else the single run.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& run : runs) {
            if (run.error_occurred) continue;
            const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
            if (run.run_type == Run::RT_Aggregate && !median) continue;
            const std::string name = run.run_name.function_name + "/" + run.run_name.args;
            if (median || !medians_.contains(name)) {
                times_ms_[name] = run.GetAdjustedRealTime() /  // in run.time_unit
                                  benchmark::GetTimeUnitMultiplier(run.time_unit) * 1e3;
                if (const auto it = run.counters.find("draw_ms"); it != run.counters.end())
                    draw_ms_[name] = it->second.value;
            }
            if (median) medians_[name] = true;
        }
    }

    void print_ratios() const {
        std::printf("\nours / llvmpipe, %d threads (LP_NUM_THREADS), 1024x1024, level-6 "
                    "midpoint sphere, %s real time:\n",
                    thread_count(), medians_.empty() ? "single-run" : "median");
        std::printf("%-12s %10s %13s %8s %14s %11s\n", "mode", "ours ms", "llvmpipe ms",
                    "ratio", "(draw only ms", "ratio)");
        for (std::size_t m = 0; m < std::size(modes); ++m) {
            const std::string arg = std::to_string(m);
            const auto ours = times_ms_.find("BM_Ours/" + arg);
            const auto gl = times_ms_.find("BM_Llvmpipe/" + arg);
            if (ours == times_ms_.end() || gl == times_ms_.end()) continue;
            const auto draw = draw_ms_.find(gl->first);
            const double draw_ms = draw == draw_ms_.end() ? 0.0 : draw->second;
            std::printf("%-12s %10.2f %13.2f %8.3f %14.2f %11.3f\n",
                        std::string(scene::to_string(modes[m])).c_str(), ours->second,
                        gl->second, ours->second / gl->second, draw_ms,
                        draw_ms > 0.0 ? ours->second / draw_ms : 0.0);
        }
    }

private:
    std::map<std::string, double> times_ms_;
    std::map<std::string, bool> medians_;
    std::map<std::string, double> draw_ms_;  // llvmpipe's clear + draw + glFinish alone
};

}  // namespace

/// Both renderers must draw the same picture for the ratio to mean anything: PSNR outside the
/// silhouette band, as raster_vs_gl_test measures it, once per mode before timing.
void print_agreement() {
    for (const scene::Shading mode : modes) {
        const scene::Scene s = bench_scene(mode);
        const auto gl = llvmpipe().render(sphere_level6(), s);
        raster::Framebuffer fb(s.image.width, s.image.height);
        fb.clear(s.image.background);
        raster::draw(sphere_level6(), s, fb, {.threads = thread_count()});
        const raster::Image image = raster::resolve(fb);
        gl_reference::RenderedImage ours{.width = image.width, .height = image.height,
                                         .rgb = image.rgb, .covered = {}};
        ours.covered.resize(image.rgb.size() / 3);
        for (int y = 0; y < fb.height(); ++y)
            for (int x = 0; x < fb.width(); ++x)
                ours.covered[static_cast<std::size_t>(y) * fb.width() + x] = fb.depth(x, y) < 1.0f;
        const auto c = gl_reference::compare_images(ours, gl, gl_reference::silhouette_band(ours, gl));
        std::printf("agreement %-12s PSNR %.1f dB, %zu of %zu pixels off by > 2/255%s\n",
                    std::string(scene::to_string(mode)).c_str(), c.psnr_db, c.differing_pixels,
                    c.compared_pixels, c.psnr_db < 40.0 ? "  <-- NOT THE SAME PICTURE" : "");
    }
}

int main(int argc, char** argv) {
    // Ours and llvmpipe alternate mode by mode, so a change in the machine's load hits both
    // sides of a ratio alike (--benchmark_enable_random_interleaving mixes repetitions too).
    for (int m = 0; m < static_cast<int>(std::size(modes)); ++m) {
        benchmark::RegisterBenchmark("BM_Ours", BM_Ours)->Arg(m)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark("BM_Llvmpipe", BM_Llvmpipe)->Arg(m)->Unit(benchmark::kMillisecond)->UseRealTime();
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    std::printf("llvmpipe: %s\n", llvmpipe().renderer_description().c_str());
    print_agreement();
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    reporter.print_ratios();
    benchmark::Shutdown();
    return 0;
}
