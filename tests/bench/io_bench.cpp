// glTF write and read rates: bytes of file per second (and triangles per second), for
// midpoint spheres from the tetrahedron with analytic normals, in wall-clock time (the work is
// mostly memory and file-system traffic). Files go to a temporary folder.

#include "subdivkit/core/buffers.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <unistd.h>

using namespace subdivkit;
namespace fs = std::filesystem;

namespace {

core::MeshBuffers sphere_buffers(int level) {
    auto mesh = shapes::tetrahedron();
    const subdiv::SphereProjection sphere;
    subdiv::subdivide(mesh, subdiv::Scheme::midpoint, level, sphere);
    return core::to_indexed_buffers(mesh, normals::analytic_normals(mesh, sphere));
}

fs::path bench_dir() {
    const auto dir = fs::temp_directory_path() / ("subdivkit_io_bench_" + std::to_string(getpid()));
    fs::create_directories(dir);
    return dir;
}

void BM_WriteGltf(benchmark::State& state, const char* ext) {
    const auto mesh = sphere_buffers(static_cast<int>(state.range(0)));
    const auto dir = bench_dir();
    const auto path = dir / (std::string("sphere") + ext);
    for (auto _ : state) io::write_gltf(path, mesh);
    const auto bytes = fs::file_size(path) +
                       (fs::exists(dir / "sphere.bin") ? fs::file_size(dir / "sphere.bin") : 0);
    state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(bytes));
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(mesh.triangle_count()));
    fs::remove_all(dir);
}

void BM_ReadGltf(benchmark::State& state, const char* ext) {
    const auto mesh = sphere_buffers(static_cast<int>(state.range(0)));
    const auto dir = bench_dir();
    const auto path = dir / (std::string("sphere") + ext);
    io::write_gltf(path, mesh);
    for (auto _ : state) benchmark::DoNotOptimize(io::read_gltf(path).indices.data());
    const auto bytes = fs::file_size(path) +
                       (fs::exists(dir / "sphere.bin") ? fs::file_size(dir / "sphere.bin") : 0);
    state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(bytes));
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(mesh.triangle_count()));
    fs::remove_all(dir);
}

}  // namespace

BENCHMARK_CAPTURE(BM_WriteGltf, glb, ".glb")
    ->DenseRange(5, 9, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_WriteGltf, gltf_bin, ".gltf")
    ->DenseRange(5, 9, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_ReadGltf, glb, ".glb")
    ->DenseRange(5, 9, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_ReadGltf, gltf_bin, ".gltf")
    ->DenseRange(5, 9, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
