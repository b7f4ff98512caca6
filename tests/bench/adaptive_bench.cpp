// Adaptive (view-dependent, red–green) against uniform spheres, side by side in one run:
// a unit sphere seen from 3 radii at 512², 1080p and 4K, and close-ups from 1.2 radii where it
// fills the frame. For each, the uniform level `subdivkit sphere --pixels` picks (its diameter
// on screen; the direct path, analytic normals) and the adaptive mesh for the same target
// (0.5 px; "strict": the same bound inside the silhouette, "phong": 4 px inside, see
// view::ViewTarget::interior_pixel_error). Time per iteration = generate + render (one render
// thread); counters: faces, gen_ms, render_ms, err_px (the criterion's worst over visible faces,
// for uniform meshes too), mask_px (the rendered mask against the true outline, measured
// independently: tests/support/sphere_outline.h).

#include "subdivkit/core/buffers.h"
#include "subdivkit/sphere/error_table.h"
#include "subdivkit/sphere/direct.h"
#include "subdivkit/metrics/triangles.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/view/sphere_view.h"
#include "support/sphere_outline.h"
#include "smoke.h"

#include <benchmark/benchmark.h>

#include <chrono>

namespace {

using namespace subdivkit;
using Clock = std::chrono::steady_clock;

struct View {
    const char* name;
    int width, height;
    double distance;
};
constexpr View kViews[] = {{"512sq_3r", 512, 512, 3.0},     {"1080p_3r", 1920, 1080, 3.0},
                           {"4K_3r", 3840, 2160, 3.0},      {"1080p_closeup", 1920, 1080, 1.2},
                           {"4K_closeup", 3840, 2160, 1.2}};

scene::Scene scene_of(const View& v) {
    scene::Scene s;
    s.image.width = v.width;
    s.image.height = v.height;
    s.camera.eye = {0.0, 0.3 * v.distance / 3.0, v.distance};
    s.camera.target = {0.0, 0.0, 0.0};
    s.lights[0].ambient = {0.2, 0.2, 0.2};
    return s;
}

enum Method { uniform = 0, strict = 1, phong = 2 };

core::MeshBuffers generate(Method method, const scene::Scene& s, core::TriMesh* mesh_out) {
    if (method == uniform) {
        const view::SphereView v(s, core::unit_sphere());
        sphere::ErrorTarget target;
        target.pixels = v.screen_diameter();
        const auto c = sphere::choose_refinement(target, {shapes::Base::tetrahedron, shapes::Base::octahedron,
                                                    shapes::Base::icosahedron},
                                           {subdiv::Scheme::midpoint}, 12);
        return sphere::direct_sphere({.base = c.base, .level = c.level, .sphere = {}, .normals = true});
    }
    view::AdaptiveSphereOptions o;
    if (method == phong) o.target.interior_pixel_error = 4.0;
    auto a = view::adaptive_sphere(s, o);
    auto buffers = core::to_indexed_buffers(a.mesh, normals::analytic_normals(a.mesh, subdiv::SphereProjection()));
    if (mesh_out) *mesh_out = std::move(a.mesh);
    return buffers;
}

void BM_Sphere(benchmark::State& state) {
    const auto method = static_cast<Method>(state.range(0));
    const View& v = kViews[state.range(1)];
    const auto s = scene_of(v);
    state.SetLabel(std::string(v.name) + (method == uniform ? " uniform" : method == strict ? " adaptive-strict" : " adaptive-phong"));
    double gen_ms = 0, render_ms = 0;
    std::size_t faces = 0;
    raster::Image image;
    for (auto _ : state) {
        const auto t0 = Clock::now();
        const auto buffers = generate(method, s, nullptr);
        const auto t1 = Clock::now();
        image = raster::render(buffers, s, {.threads = 1});
        const auto t2 = Clock::now();
        faces = buffers.triangle_count();
        const double g = std::chrono::duration<double, std::milli>(t1 - t0).count();
        const double r = std::chrono::duration<double, std::milli>(t2 - t1).count();
        gen_ms += g, render_ms += r;
        state.SetIterationTime((g + r) / 1000.0);
    }
    const double n = static_cast<double>(state.iterations());
    state.counters["faces"] = static_cast<double>(faces);
    state.counters["gen_ms"] = gen_ms / n;
    state.counters["render_ms"] = render_ms / n;
    // Errors, once, outside the timing.
    const view::SphereView view(s, core::unit_sphere());
    std::vector<metrics::Triangle> tris;
    const auto buffers = generate(method, s, nullptr);
    for (std::size_t t = 0; t < buffers.triangle_count(); ++t) {
        metrics::Triangle tri;
        for (int k = 0; k < 3; ++k) {
            const auto i = buffers.indices[3 * t + k];
            tri[k] = {buffers.positions[3 * i], buffers.positions[3 * i + 1], buffers.positions[3 * i + 2]};
        }
        tris.push_back(tri);
    }
    state.counters["err_px"] = view::view_error(tris, view).worst_silhouette_pixel_error;
    state.counters["mask_px"] =
        test::mask_error(image, test::SphereOutline(s, core::unit_sphere()), {0, 0, 0}, 0.5).worst_px;
}

void views(benchmark::internal::Benchmark* b) {
    for (int v = 0; v < 5; ++v)
        for (int m = 0; m < 3; ++m) b->Args({m, v});
}
BENCHMARK(BM_Sphere)->Apply(views)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(subdivkit::bench::min_time(0.5));

}  // namespace

BENCHMARK_MAIN();
