// The hot kernels of compare and bench: the exact triangle deviation, the surface quadrature,
// the sampled Hausdorff distance, the interpolated-normal error and our √3 step. Each reports
// triangles processed per second on a midpoint sphere of the given level (4·4^level faces).

#include "subdivkit/metrics/normal_error.h"
#include "subdivkit/metrics/quality.h"
#include "subdivkit/metrics/sphere_error.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/sqrt3.h"
#include "subdivkit/subdiv/subdivide.h"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

using namespace subdivkit;

namespace {

core::TriMesh sphere(int level) {
    auto m = shapes::tetrahedron();
    subdiv::subdivide(m, subdiv::Scheme::midpoint, level, subdiv::SphereProjection());
    return m;
}

void BM_MaxTriangleDeviation(benchmark::State& state) {
    const auto tris = metrics::triangles_of(sphere(static_cast<int>(state.range(0))));
    for (auto _ : state)
        benchmark::DoNotOptimize(metrics::max_triangle_deviation(tris, core::unit_sphere()));
    state.SetItemsProcessed(state.iterations() * std::int64_t(tris.size()));
}

void BM_SurfaceDeviation(benchmark::State& state) {
    const auto tris = metrics::triangles_of(sphere(static_cast<int>(state.range(0))));
    for (auto _ : state)
        benchmark::DoNotOptimize(metrics::surface_deviation(tris, core::unit_sphere(), 2));
    state.SetItemsProcessed(state.iterations() * std::int64_t(tris.size()));
}

void BM_Hausdorff(benchmark::State& state) {
    const auto tris = metrics::triangles_of(sphere(static_cast<int>(state.range(0))));
    for (auto _ : state)
        benchmark::DoNotOptimize(metrics::hausdorff_to_sphere(tris, core::unit_sphere(), 4096));
    state.SetItemsProcessed(state.iterations() * std::int64_t(tris.size()));
}

void BM_InterpolatedNormalError(benchmark::State& state) {
    const auto mesh = sphere(static_cast<int>(state.range(0)));
    std::vector<OpenMesh::Vec3d> normals;
    for (auto v : mesh.vertices()) normals.push_back(mesh.point(v));
    for (auto _ : state)
        benchmark::DoNotOptimize(metrics::interpolated_normal_error(mesh, normals,
                                                                    core::unit_sphere(), 4));
    state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.n_faces()));
}

void BM_TriangleQuality(benchmark::State& state) {
    const auto mesh = sphere(static_cast<int>(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(metrics::triangle_quality(mesh));
    state.SetItemsProcessed(state.iterations() * std::int64_t(mesh.n_faces()));
}

/// One √3 step from a √3 sphere of level − 1; faces produced per second.
void BM_Sqrt3Step(benchmark::State& state) {
    auto base = shapes::tetrahedron();
    subdiv::sqrt3_subdivide(base, static_cast<int>(state.range(0)) - 1, subdiv::SphereProjection());
    for (auto _ : state) {
        state.PauseTiming();
        auto mesh = base;
        state.ResumeTiming();
        subdiv::sqrt3_refine(mesh, subdiv::SphereProjection());
        benchmark::DoNotOptimize(mesh.n_faces());
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(base.n_faces()) * 3);
}

}  // namespace

BENCHMARK(BM_MaxTriangleDeviation)->Arg(5)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SurfaceDeviation)->Arg(5)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hausdorff)->Arg(5)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InterpolatedNormalError)->Arg(5)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TriangleQuality)->Arg(5)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sqrt3Step)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
