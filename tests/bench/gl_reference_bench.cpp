// Our rasterizer against Mesa's llvmpipe on the same scene, in the same run, with the same
// thread count, in each shading mode, for three scenes at two sizes (1024×1024 and 4K UHD,
// 3840×2160):
//   sphere6   a level-6 midpoint sphere (tetrahedron base, 16 384 triangles, analytic normals)
//   sphere4m  a level-10 midpoint sphere (tetrahedron base, 4 194 304 triangles, analytic
//             normals): at 1024² most of them cover no pixel centre
//   part2     data/scenes/objects/schemes_spotlight.json under `method: raster`, ssaa 1: four
//             objects (three spheres, a floor), one spotlight with attenuation
// Both sides are timed from MeshBuffers + Scene to an 8-bit RGB image in memory: ours is
// raster::render (part2: the objects as raster::DrawCall's into one image, as
// render::render_scene does after assembly); llvmpipe's is the reference renderer's render()
// (vertex upload, draw, glReadPixels of the float colour, rounding), with its shader programs
// compiled once beforehand (a warm-up iteration), as a GL application would. part2 is assembled
// once, outside the timing, for both.
//
// llvmpipe's draw alone (clear, draw, glFinish; counter draw_ms) leaves out the reference's CPU
// side (flat unwelding, upload) and its float readback. The reference draws one object a call,
// each call with its own clear, so for part2 its draw_ms is the sum over the objects less
// (objects − 1) clears (a clear-only call, `fill` false, timed beside it: counter clear_ms).
//
// Thread count: LP_NUM_THREADS when set, else std::thread::hardware_concurrency(); it is given
// to raster::RenderOptions::threads and exported as LP_NUM_THREADS before the first OSMesa
// context of the process exists (llvmpipe reads it once, when its screen is created), so one
// process measures one thread count.
// After the benchmarks, a table prints each case's ours / llvmpipe ratio of median real times,
// and the ratio to llvmpipe's draw alone, marking the cases over the target 0.7 (issue 17).
//
//   LP_NUM_THREADS=2 build/bench/gl_reference_bench --benchmark_repetitions=5
//       --benchmark_enable_random_interleaving=true [--benchmark_filter=/sphere6/1024/]

#include "gl_reference/image_compare.h"
#include "gl_reference/reference_renderer.h"
#include "subdivkit/assembly/assembly.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/scene/scene.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/sphere/direct.h"
#include "subdivkit/subdiv/subdivide.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

#ifndef SUBDIVKIT_SOURCE_DIR
#error "SUBDIVKIT_SOURCE_DIR must name the source tree"
#endif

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

/// The same construction at level 10, through the direct path (the generic one's mesh, normals to 1 ulp).
const core::MeshBuffers& sphere_4m() {
    static const core::MeshBuffers buffers =
        sphere::direct_sphere({.base = shapes::Base::tetrahedron, .level = 10, .threads = 2});
    return buffers;
}

enum Kind { sphere6, sphere4m, part2 };
const char* const kind_names[] = {"sphere6", "sphere4m", "part2"};
const int sizes[][2] = {{1024, 1024}, {3840, 2160}};
const char* const size_names[] = {"1024", "4k"};
const scene::Shading modes[] = {scene::Shading::flat, scene::Shading::gouraud,
                                scene::Shading::phong, scene::Shading::blinn_phong};

/// The Part 2 scene under method raster, without supersampling, and its objects in world space.
struct Part2 {
    scene::Scene scene;
    std::vector<assembly::Object> objects;
};
const Part2& part2_scene() {
    static const Part2 p = [] {
        Part2 out;
        out.scene = scene::read_scene(std::string(SUBDIVKIT_SOURCE_DIR) +
                                      "/data/scenes/objects/schemes_spotlight.json");
        out.scene.method = scene::Method::raster;
        out.scene.ssaa = 1;
        out.objects = assembly::assemble(out.scene);
        return out;
    }();
    return p;
}

struct Case {
    scene::Shading mode;
    Kind kind;
    int size;
};

scene::Scene bench_scene(const Case& c) {
    scene::Scene s = c.kind == part2 ? part2_scene().scene : scene::Scene{};
    s.image.width = sizes[c.size][0];
    s.image.height = sizes[c.size][1];
    s.shading = c.mode;
    return s;
}

/// One Part 2 object as a Part 1 draw: its materials, the meshes already in world space.
scene::Scene object_scene(const scene::Scene& s, const assembly::Object& o) {
    scene::Scene per_object = s;
    per_object.objects.clear();
    per_object.model_matrix = glm::dmat4(1.0);
    per_object.material = o.material;
    per_object.back_material = o.back_material;
    return per_object;
}

std::size_t triangles(Kind kind) {
    if (kind == sphere6) return sphere_level6().triangle_count();
    if (kind == sphere4m) return sphere_4m().triangle_count();
    std::size_t n = 0;
    for (const auto& o : part2_scene().objects) n += o.mesh.triangle_count();
    return n;
}

void set_counters(benchmark::State& state, const Case& c) {
    state.SetLabel(std::string(scene::to_string(c.mode)) + ", " + kind_names[c.kind] + ", " +
                   size_names[c.size] + ", " + std::to_string(thread_count()) + " threads");
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(triangles(c.kind)));
}

/// Ours, from meshes and scene to the 8-bit image.
raster::Image ours(const Case& c, const scene::Scene& s) {
    const raster::RenderOptions opts{.threads = thread_count()};
    if (c.kind == sphere6) return raster::render(sphere_level6(), s, opts);
    if (c.kind == sphere4m) return raster::render(sphere_4m(), s, opts);
    std::vector<raster::DrawCall> draws;
    for (const auto& o : part2_scene().objects) draws.push_back({&o.mesh, object_scene(s, o)});
    return raster::render(draws, opts);
}

/// Ours drawn into `fb` (for its coverage), resolved.
raster::Image ours_into(const Case& c, const scene::Scene& s, raster::Framebuffer& fb) {
    const raster::RenderOptions opts{.threads = thread_count()};
    fb.clear(s.image.background);
    if (c.kind == part2)
        for (const auto& o : part2_scene().objects)
            raster::draw(o.mesh, object_scene(s, o), fb, opts);
    else raster::draw(c.kind == sphere6 ? sphere_level6() : sphere_4m(), s, fb, opts);
    return raster::resolve(fb);
}

void BM_Ours(benchmark::State& state, const Case& c) {
    const scene::Scene s = bench_scene(c);
    for (auto _ : state) {
        auto image = ours(c, s);
        benchmark::DoNotOptimize(image.rgb.data());
    }
    set_counters(state, c);
}

/// llvmpipe's image; `t` gets the timings (part2: draw_ms over the objects less the extra
/// clears, `clear_ms` the clear of one call).
gl_reference::RenderedImage reference(const Case& c, const scene::Scene& s,
                                      gl_reference::ReferenceTimings* t = nullptr,
                                      double* clear_ms = nullptr) {
    auto& gl = llvmpipe();
    if (c.kind != part2) return gl.render(c.kind == sphere6 ? sphere_level6() : sphere_4m(), s, t);
    // Composite the objects' images by coverage (each call clears), for the agreement check;
    // the objects do not overlap on screen in this scene except the floor behind the spheres.
    gl_reference::ReferenceTimings sum, one;
    gl_reference::RenderedImage out;
    const auto& objects = part2_scene().objects;
    for (std::size_t i = objects.size(); i-- > 0;) {  // the floor first, then the spheres over it
        auto image = gl.render(objects[i].mesh, object_scene(s, objects[i]), &one);
        sum.prepare_ms += one.prepare_ms;
        sum.draw_ms += one.draw_ms;
        sum.readback_ms += one.readback_ms;
        if (out.rgb.empty()) {
            out = std::move(image);
            continue;
        }
        for (std::size_t p = 0; p < out.covered.size(); ++p)
            if (image.covered[p]) {
                out.covered[p] = 1;
                for (int k = 0; k < 3; ++k) out.rgb[3 * p + k] = image.rgb[3 * p + k];
            }
    }
    scene::Scene empty = s;
    empty.fill = false;
    gl.render(objects.front().mesh, empty, &one);
    sum.draw_ms -= static_cast<double>(objects.size() - 1) * one.draw_ms;
    if (clear_ms) *clear_ms = one.draw_ms;
    if (t) *t = sum;
    return out;
}

void BM_Llvmpipe(benchmark::State& state, const Case& c) {
    const scene::Scene s = bench_scene(c);
    benchmark::DoNotOptimize(reference(c, s).rgb.data());  // compiles the programs once
    gl_reference::ReferenceTimings sum, one;
    double clear_sum = 0, clear = 0;
    for (auto _ : state) {
        auto image = reference(c, s, &one, &clear);
        benchmark::DoNotOptimize(image.rgb.data());
        sum.prepare_ms += one.prepare_ms;
        sum.draw_ms += one.draw_ms;
        sum.readback_ms += one.readback_ms;
        clear_sum += clear;
    }
    set_counters(state, c);
    const auto avg = benchmark::Counter::kAvgIterations;
    state.counters["prepare_ms"] = benchmark::Counter(sum.prepare_ms, avg);
    state.counters["draw_ms"] = benchmark::Counter(sum.draw_ms, avg);
    state.counters["readback_ms"] = benchmark::Counter(sum.readback_ms, avg);
    if (c.kind == part2) state.counters["clear_ms"] = benchmark::Counter(clear_sum, avg);
}

/// A case's benchmark name after BM_Ours/ or BM_Llvmpipe/: scene/size/mode.
std::string case_name(int m, int k, int z) {
    return std::string(kind_names[k]) + "/" + size_names[z] + "/" +
           std::string(scene::to_string(modes[m]));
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
            const std::string& name = run.run_name.function_name;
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
        std::printf(
            "\nours / llvmpipe, %d threads (LP_NUM_THREADS), %s real time; target: ours / "
            "draw only <= 0.7\n",
            thread_count(), medians_.empty() ? "single-run" : "median");
        std::printf("%-9s %-5s %-12s %10s %13s %8s %14s %11s\n", "scene", "size", "mode", "ours ms",
                    "llvmpipe ms", "ratio", "(draw only ms", "ratio)");
        for (int k = 0; k < 3; ++k)
            for (int z = 0; z < 2; ++z)
                for (int m = 0; m < static_cast<int>(std::size(modes)); ++m) {
                    const std::string arg = case_name(m, k, z);
                    const auto ours = times_ms_.find("BM_Ours/" + arg);
                    const auto gl = times_ms_.find("BM_Llvmpipe/" + arg);
                    if (ours == times_ms_.end() || gl == times_ms_.end()) continue;
                    const auto draw = draw_ms_.find(gl->first);
                    const double draw_ms = draw == draw_ms_.end() ? 0.0 : draw->second;
                    const double ratio = draw_ms > 0.0 ? ours->second / draw_ms : 0.0;
                    std::printf("%-9s %-5s %-12s %10.2f %13.2f %8.3f %14.2f %11.3f%s\n",
                                kind_names[k], size_names[z],
                                std::string(scene::to_string(modes[m])).c_str(), ours->second,
                                gl->second, ours->second / gl->second, draw_ms, ratio,
                                ratio > 0.7 ? "  over target" : "");
                }
    }

private:
    std::map<std::string, double> times_ms_;
    std::map<std::string, bool> medians_;
    std::map<std::string, double> draw_ms_;  // llvmpipe's clear + draw + glFinish alone
};

/// Both renderers must draw the same picture for the ratio to mean anything: PSNR outside the
/// silhouette band, as raster_vs_gl_test measures it, once per mode and scene at 1024² before
/// timing (part2: llvmpipe's objects composited by coverage, a few pixels where a sphere
/// meets the floor's silhouette aside).
void print_agreement() {
    for (int k = 0; k < 3; ++k)
        for (const scene::Shading mode : modes) {
            const Case c{mode, static_cast<Kind>(k), 0};
            const scene::Scene s = bench_scene(c);
            const auto gl = reference(c, s);
            raster::Framebuffer fb(s.image.width, s.image.height);
            const raster::Image image = ours_into(c, s, fb);
            gl_reference::RenderedImage mine{
                .width = image.width, .height = image.height, .rgb = image.rgb, .covered = {}};
            mine.covered.resize(image.rgb.size() / 3);
            for (int y = 0; y < fb.height(); ++y)
                for (int x = 0; x < fb.width(); ++x)
                    mine.covered[static_cast<std::size_t>(y) * fb.width() + x] = fb.depth(x, y) <
                                                                                 1.0f;
            const auto cmp = gl_reference::compare_images(mine, gl,
                                                          gl_reference::silhouette_band(mine, gl));
            std::printf("agreement %-9s %-12s PSNR %.1f dB, %zu of %zu pixels off by > 2/255%s\n",
                        kind_names[k], std::string(scene::to_string(mode)).c_str(), cmp.psnr_db,
                        cmp.differing_pixels, cmp.compared_pixels,
                        cmp.psnr_db < 40.0 ? "  <-- NOT THE SAME PICTURE" : "");
        }
}

}  // namespace

int main(int argc, char** argv) {
    // Ours and llvmpipe alternate case by case, so a change in the machine's load hits both
    // sides of a ratio alike (--benchmark_enable_random_interleaving mixes repetitions too).
    for (int k = 0; k < 3; ++k)
        for (int z = 0; z < 2; ++z)
            for (int m = 0; m < static_cast<int>(std::size(modes)); ++m) {
                const std::string name = case_name(m, k, z);
                const Case c{modes[m], static_cast<Kind>(k), z};
                benchmark::RegisterBenchmark(("BM_Ours/" + name).c_str(), BM_Ours, c)
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime();
                benchmark::RegisterBenchmark(("BM_Llvmpipe/" + name).c_str(), BM_Llvmpipe, c)
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime();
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
