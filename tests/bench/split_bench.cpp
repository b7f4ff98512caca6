// Faces produced per second by the generic OpenMesh kernels, one level from a sphere already
// refined to level − 1 (the last, most expensive step of subdivide), warm and cold.

#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include <benchmark/benchmark.h>

#include <cstdint>

using namespace subdivkit;

namespace {

template <class Mesh>
void BM_Midpoint(benchmark::State& state) {
    const int level = static_cast<int>(state.range(0));
    const subdiv::SphereProjection sphere(core::unit_sphere());
    auto base = shapes::tetrahedron<Mesh>();
    subdiv::subdivide(base, subdiv::Scheme::midpoint, level - 1, sphere);
    for (auto _ : state) {
        state.PauseTiming();
        Mesh mesh = base;
        state.ResumeTiming();
        subdiv::midpoint_1to4(mesh, sphere);
        benchmark::DoNotOptimize(mesh.n_faces());
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(base.n_faces()) * 4);
}

}  // namespace

BENCHMARK(BM_Midpoint<core::TriMesh>)
    ->Arg(6)
    ->Arg(8)
    ->Arg(9)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Midpoint<core::TriMeshF>)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
