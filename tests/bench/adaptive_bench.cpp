// Adaptive (view-dependent, red–green) against uniform spheres, side by side in one run:
// a unit sphere seen from 3 radii at 512², 1080p and 4K, and close-ups from 1.2 radii where it
// fills the frame. For each, the uniform level `subdivkit sphere --pixels` picks (its diameter
// on screen; the direct path, analytic normals) and the adaptive mesh for the same target
// (0.5 px; "geometric": the same bound inside the silhouette, "shading": the interior judged by
// the shading it shows, 1/255, see view::ViewTarget::interior_shading_error; both reproduce the
// uniform level within 3 px of the outline, view::AdaptiveSphereOptions::match_uniform, and
// "shading-no-band" is the shading criterion on the icosahedron without that). Time per
// iteration = generate + render (one render thread); counters: faces, gen_ms, render_ms,
// err_px (the criterion's worst over the silhouette faces, for uniform meshes too), mask_px
// (the rendered mask against the true outline, measured independently:
// tests/support/sphere_outline.h), diff255 (largest difference from the uniform level's image
// outside a one-pixel band around the outline, 8-bit levels).

#include "smoke.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/metrics/triangles.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/sphere/pipeline.h"
#include "subdivkit/view/sphere_view.h"
#include "support/sphere_outline.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <utility>
#include <vector>

namespace {

using namespace subdivkit;
using Clock = std::chrono::steady_clock;

struct View {
    const char* name;
    int width, height;
    double distance;
};
constexpr View kViews[] = {{"512sq_3r", 512, 512, 3.0},
                           {"1080p_3r", 1920, 1080, 3.0},
                           {"4K_3r", 3840, 2160, 3.0},
                           {"1080p_closeup", 1920, 1080, 1.2},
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

enum Method { uniform = 0, geometric = 1, shading = 2, shading_no_band = 3 };

core::MeshBuffers generate(Method method, const scene::Scene& s) {
    if (method == uniform)
        return sphere::uniform_for_pixels(
            view::SphereView(s, core::unit_sphere()).screen_diameter());
    view::AdaptiveSphereOptions o;
    if (method != geometric) o.target.interior_shading_error = 1.0;
    if (method == shading_no_band) o.match_uniform = false;
    return view::adaptive_sphere_buffers(s, o).buffers;
}

void BM_Sphere(benchmark::State& state) {
    const auto method = static_cast<Method>(state.range(0));
    const View& v = kViews[state.range(1)];
    const auto s = scene_of(v);
    state.SetLabel(std::string(v.name) + (method == uniform     ? " uniform"
                                          : method == geometric ? " adaptive-geometric"
                                          : method == shading   ? " adaptive-shading"
                                                                : " adaptive-shading-no-band"));
    double gen_ms = 0, render_ms = 0;
    std::size_t faces = 0;
    raster::Image image;
    for (auto _ : state) {
        const auto t0 = Clock::now();
        const auto buffers = generate(method, s);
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
    const auto mesh = generate(method, s);
    const auto triangles = view::triangles_of(mesh);
    state.counters["err_px"] = view::view_error(triangles, view).worst_silhouette_pixel_error;
    // Where the faces go: those the view cannot see (not facing, or outside the frustum: kept
    // only by the closure's grading), and the edges between a seen and an unseen face (a
    // closure that fanned the unseen faces instead of grading them would need about one
    // triangle per such edge, plus the base faces). "ideal": over the seen faces, the sum of
    // each face's error over its limit (pixel error / 0.5 px, or its shading bound / 1 where
    // that lets it through): the faces a refinement could do with if every face were exactly
    // at its limit (the error falls with the face's area), so faces / ideal is what the
    // 4× steps of 1→4 splitting and the grading cost.
    std::vector<char> seen(triangles.size());
    std::vector<double> ideal_of(triangles.size(), 0.0);
    double ideal = 0.0;
    std::size_t seen_faces = 0;
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        const auto& t = triangles[f];
        seen[f] = view.visible(t);
        if (!seen[f]) continue;
        ++seen_faces;
        double e = view.pixel_error(t) / 0.5;
        if (method != geometric && !view.on_silhouette(t))
            if (const auto b = view.shading_error(t)) e = std::min(e, *b / 1.0);
        ideal_of[f] = std::min(e, 1.0);
        ideal += ideal_of[f];
    }
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edge_seen;
    for (std::size_t f = 0; f < triangles.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            auto a = mesh.indices[3 * f + k], b = mesh.indices[3 * f + (k + 1) % 3];
            if (a > b) std::swap(a, b);
            edge_seen[{a, b}] += seen[f] ? 1 : 2;  // 3: one seen face and one unseen
        }
    std::size_t boundary = 0;
    for (const auto& [edge, sides] : edge_seen) boundary += sides == 3;
    // The faces the grazing band holds at the uniform level (visible, within 3 px of the
    // outline: view::SphereView::in_grazing_band): a refinement that keeps the band (by any
    // scheme) keeps these uniform triangles, so they bound from below what it can save.
    // "ideal_off_band": the ideal of the seen faces outside the band, what a finer-grained
    // scheme could bring down.
    std::size_t band_faces = 0;
    double ideal_off_band = ideal;
    if (const auto ref = view::uniform_reference(s, core::unit_sphere())) {
        const view::SphereView band(s, core::unit_sphere(), {}, view::GrazingBand{ref->level});
        for (std::size_t f = 0; f < triangles.size(); ++f)
            if (seen[f] && band.in_grazing_band(triangles[f])) {
                ++band_faces;
                ideal_off_band -= ideal_of[f];
            }
    }
    state.counters["band"] = static_cast<double>(band_faces);
    state.counters["ideal_off_band"] = ideal_off_band;
    state.counters["unseen"] = static_cast<double>(triangles.size() - seen_faces);
    state.counters["boundary"] = static_cast<double>(boundary);
    state.counters["ideal"] = ideal;
    const test::SphereOutline outline(s, core::unit_sphere());
    state.counters["mask_px"] = test::mask_error(image, outline, {0, 0, 0}, 0.5).worst_px;
    const auto uniform_image = raster::render(generate(uniform, s), s, {.threads = 1});
    state.counters["diff255"] = test::max_difference_off_outline(image, uniform_image, outline,
                                                                 1.0);
}

void views(benchmark::internal::Benchmark* b) {
    for (int v = 0; v < 5; ++v)
        for (int m = 0; m < 4; ++m) b->Args({m, v});
}
BENCHMARK(BM_Sphere)
    ->Apply(views)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(subdivkit::bench::min_time(0.5));

}  // namespace

BENCHMARK_MAIN();
