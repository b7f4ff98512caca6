// Radiosity: solve time and memory against the patch count, and the form-factor stage against
// its bound, in the same run:
//   BM_Solve/<size>/<threads>: a whole radiosity::solve_scene of a closed room (box inward with
//     an emissive ceiling patch and a sphere) of about 1k, 10k or 100k patches (size 0, 1, 2),
//     to tolerance 1e-3, 256 rays a patch. Counters: patches, the stage times, the budgeted and
//     the stored form-factor bytes, and for sizes 0 and 1 `bound_ms`: exactly the solve's
//     form-factor rays (recorded) through rays::Engine::nearest and nothing else (no sampling,
//     no hit bookkeeping, no balancing, no direct light, no solve), over the same threads;
//     `x_bound` = whole solve / bound (target at 10k patches: ≤ 3).
//   BM_SchemesInRoom/<scheme>/<level>: a sphere of each scheme × level in a fixed room; the
//     room's radiosity error (area-weighted RMS over the room's patches, relative to their
//     mean) against the finest sphere (midpoint level 5), and the solve time.
//   BM_HemicubeCost/<size>: what the other form-factor method would cost: one hemicube face
//     (128 × 128) drawn by our rasterizer over the whole scene, × 5 faces × patches, projected.

#include "subdivkit/radiosity/radiosity.h"

#include "subdivkit/raster/render.h"
#include "subdivkit/rays/engine.h"
#include "subdivkit/scene/scene.h"

#include <benchmark/benchmark.h>

#include "bench/timed_parallel.h"

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace subdivkit;
using Clock = std::chrono::steady_clock;

struct Size {
    int box_cells, sphere_level;
};
// 12·n² room patches + 20·4^L sphere patches + 8 ceiling patches.
constexpr std::array<Size, 3> sizes{{{8, 2}, {20, 4}, {80, 5}}};

scene::Scene room(int box_cells, const std::string& scheme, int level) {
    auto s = scene::parse_scene(
        R"({"method": "radiosity", "lights": [], "radiosity": {"tolerance": 1e-3},
        "material": {"ka": [0,0,0], "ks": [0,0,0], "kd": [0.7, 0.7, 0.7]},
        "objects": [
          {"box": {"min": [-1,-1,-1], "max": [1,1,1]}, "inward": true},
          {"quad": [[-0.3,0.99,-0.3],[0.3,0.99,-0.3],[0.3,0.99,0.3],[-0.3,0.99,0.3]], "subdivisions": 2,
           "material": {"ke": [5,5,5], "kd": [0,0,0]}},
          {"sphere": {"radius": 0.4, "center": [0, -0.55, 0]}}]})");
    s.objects[0].subdivisions = box_cells;
    auto& sphere = std::get<scene::SphereGeometry>(s.objects[2].geometry);
    sphere.scheme = scheme;
    sphere.level = level;
    return s;
}

using bench::timed_parallel;

void BM_Solve(benchmark::State& state) {
    const Size size = sizes[static_cast<std::size_t>(state.range(0))];
    const int threads = static_cast<int>(state.range(1));
    const auto s = room(size.box_cells, "midpoint", size.sphere_level);
    const bool bound = state.range(0) < 2;  // the record of 100k patches' rays would take 1.4 GB
    radiosity::SolveStats st;
    std::vector<rays::Ray> record;
    double total_ms = 0;
    for (auto _ : state) {
        const auto t0 = Clock::now();
        auto solution = radiosity::solve_scene(
            s, nullptr, {.threads = threads, .memory_budget = std::uint64_t{4} << 30});
        total_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        st = solution.stats;
        benchmark::DoNotOptimize(solution.radiosity.data());
    }
    const double n = static_cast<double>(state.iterations());
    state.counters["patches"] = static_cast<double>(st.patches);
    state.counters["iterations"] = st.iterations;
    state.counters["solve_ms"] = total_ms / n;
    state.counters["ff_ms"] = st.form_factors.trace_ms;
    state.counters["balance_ms"] = st.form_factors.balance_ms;
    state.counters["iterate_ms"] = st.solve_ms;
    state.counters["budget_MiB"] = static_cast<double>(st.memory_bytes) / (1 << 20);
    state.counters["stored_MiB"] = static_cast<double>(st.nonzeros) * 12.0 / (1 << 20);
    state.counters["energy_err"] = st.energy.relative_error();
    if (bound) {
        // The same rays again, recorded (outside the timed solve: recording costs 56 bytes a ray).
        std::vector<core::MeshBuffers> meshes;
        for (const auto& o :
             radiosity::solve_scene(s, nullptr, {.threads = threads, .record = &record}).objects)
            meshes.push_back(o.mesh);
        const rays::Engine engine(meshes);
        std::atomic<std::uint64_t> sink{0};
        double best = 1e300;
        for (int k = 0; k < 3; ++k)
            best = std::min(best, timed_parallel(record.size(), threads, [&](std::size_t i) {
                                if (engine.nearest(record[i]).found())
                                    sink.fetch_add(1, std::memory_order_relaxed);
                            }));
        benchmark::DoNotOptimize(sink.load());
        state.counters["bound_ms"] = best * 1000.0;
        state.counters["x_bound"] = total_ms / n / (best * 1000.0);
        state.counters["rays_per_s"] = static_cast<double>(record.size()) / best;
    }
}

constexpr std::array<const char*, 3> schemes{"midpoint", "centroid", "incenter"};
int reference_level = 5;  // the finest sphere (2 in a smoke run)

/// The room's B (its first 12·8² patches) for a sphere of `scheme` and `level`.
std::vector<glm::dvec3> room_radiosity(const std::string& scheme, int level,
                                       std::vector<double>* area, double* ms) {
    const auto t0 = Clock::now();
    const auto sol = radiosity::solve_scene(room(8, scheme, level), nullptr, {.threads = 2});
    if (ms) *ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    const std::size_t room_patches = sol.objects[0].mesh.triangle_count();
    if (area)
        for (std::size_t i = 0; i < room_patches; ++i) area->push_back(sol.patches[i].area);
    return {sol.radiosity.begin(),
            sol.radiosity.begin() + static_cast<std::ptrdiff_t>(room_patches)};
}

void BM_SchemesInRoom(benchmark::State& state) {
    const std::string scheme = schemes[static_cast<std::size_t>(state.range(0))];
    const int level = static_cast<int>(state.range(1));
    static std::vector<double> area;
    static const auto reference = room_radiosity("midpoint", reference_level, &area, nullptr);
    double ms = 0;
    std::vector<glm::dvec3> b;
    for (auto _ : state) b = room_radiosity(scheme, level, nullptr, &ms);
    double err = 0, mean = 0, total = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
        const glm::dvec3 d = b[i] - reference[i];
        err += area[i] * glm::dot(d, d) / 3.0;
        mean += area[i] * (reference[i].x + reference[i].y + reference[i].z) / 3.0;
        total += area[i];
    }
    state.SetLabel(scheme + " level " + std::to_string(level));
    state.counters["room_rms_rel_err"] = std::sqrt(err / total) / (mean / total);
    state.counters["solve_ms"] = ms;
    state.counters["sphere_patches"] =
        20.0 * std::pow(scheme == std::string("midpoint") ? 4.0 : 3.0, level);
}

void BM_HemicubeCost(benchmark::State& state) {
    const Size size = sizes[static_cast<std::size_t>(state.range(0))];
    auto s = room(size.box_cells, "midpoint", size.sphere_level);
    const auto sol = radiosity::solve_scene(
        [&] {
            auto t = s;
            t.radiosity.rays = 1;
            return t;
        }(),
        nullptr, {.threads = 1});
    // One hemicube face from the centre of a floor patch, looking up: the whole scene drawn.
    s.method = scene::Method::raster;
    s.objects.clear();
    s.shading = scene::Shading::flat;
    s.image.width = s.image.height = 128;
    s.camera = {.eye = {0.01, -0.99, 0.01},
                .target = {0.01, 0.0, 0.01},
                .up = {0, 0, 1},
                .fovy = 90.0,
                .aspect = 1.0,
                .near = 1e-3,
                .far = 10.0};
    raster::Framebuffer fb(128, 128);
    double ms = 0;
    for (auto _ : state) {
        fb.clear(s.image.background);
        const auto t0 = Clock::now();
        for (const auto& o : sol.objects) raster::draw(o.mesh, s, fb, {.threads = 1});
        ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }
    state.counters["face_ms"] = ms;
    state.counters["projected_s"] = ms * 5.0 * static_cast<double>(sol.stats.patches) / 1000.0;
    state.counters["patches"] = static_cast<double>(sol.stats.patches);
}
}  // namespace

// With SUBDIVKIT_BENCH_SMOKE set (the ctest entry), only the smallest case of each: the
// benchmark must run, not measure.
int main(int argc, char** argv) {
    const bool smoke = std::getenv("SUBDIVKIT_BENCH_SMOKE") != nullptr;
    if (smoke) reference_level = 2;
    auto* solve = benchmark::RegisterBenchmark("BM_Solve", BM_Solve);
    solve
        ->ArgsProduct({smoke ? std::vector<std::int64_t>{0} : std::vector<std::int64_t>{0, 1, 2},
                       {1, 2}})
        ->ArgNames({"size", "threads"})
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(1);
    auto* schemes_bm = benchmark::RegisterBenchmark("BM_SchemesInRoom", BM_SchemesInRoom);
    if (smoke) {
        schemes_bm->Args({0, 1})->Args({1, 1});
    } else {
        schemes_bm->ArgsProduct({{0}, {0, 1, 2, 3, 4}})->ArgsProduct({{1, 2}, {0, 2, 4, 6}});
    }
    schemes_bm->ArgNames({"scheme", "level"})
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(1);
    auto* hemicube = benchmark::RegisterBenchmark("BM_HemicubeCost", BM_HemicubeCost);
    hemicube->DenseRange(0, smoke ? 0 : 1)
        ->ArgNames({"size"})
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
