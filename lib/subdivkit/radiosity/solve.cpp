// The radiosity solve: patches, direct light, form factors, then Jacobi iteration
//     B ← B + r,  r_i = e_i + ρ_i (D_i + Σ_j F_ij B_j) − B_i,  from B = 0,
// which converges because ρ_i ≤ 1 and Σ_j F_ij ≤ 1 (it stops early only in a closed room of
// white patches, ρ = 1 everywhere: then the tolerance is never met and solve() says so). Each
// iteration is one gathering pass over the sparse rows; the patches are cut into fixed chunks,
// so B is the same for every thread count.

#include "subdivkit/radiosity/radiosity.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/parallel.h"
#include "subdivkit/core/stopwatch.h"
#include "subdivkit/lighting/lighting.h"
#include "subdivkit/trace/whitted.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <utility>

namespace subdivkit::radiosity {

namespace {

using glm::dvec3;

int worker_count(int threads) {
    return threads > 0 ? threads
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

double max_component(const dvec3& v) { return std::max({v.x, v.y, v.z}); }

/// D_i at every patch centroid: the scene's lights through lighting::LightingProgram with
/// kd = 1 and no ambient, specular or emission, each light's term kept where its shadow ray
/// is free (none cast for a lone convex object, which cannot shadow its own lit facets).
std::vector<dvec3> direct_light(const rays::Engine& engine, std::span<const Patch> patches,
                                const scene::Scene& scene, bool shadows, double epsilon,
                                int threads, std::uint64_t& shadow_rays) {
    scene::Material unit;
    unit.ka = unit.ks = unit.ke = dvec3(0.0);
    unit.kd = dvec3(1.0);
    const lighting::LightingProgram program = lighting::prepare_lighting(scene, unit);
    std::vector<dvec3> d(patches.size(), dvec3(0.0));
    constexpr std::size_t grain = 1024;
    const std::size_t chunks = (patches.size() + grain - 1) / grain;
    std::vector<std::uint64_t> counts(chunks, 0);
    core::parallel_for(patches.size(), grain, threads, [&](std::size_t begin, std::size_t end) {
        std::uint64_t cast = 0;
        for (std::size_t i = begin; i < end; ++i) {
            const Patch& p = patches[i];
            if (p.area == 0.0) continue;
            const dvec3 c = p.centroid();
            auto visible = [&](const lighting::PreparedLight& l) {
                if (!shadows) return true;
                rays::Ray s;
                if (!trace::shadow_ray(l, c, p.normal, epsilon, s)) return true;
                ++cast;
                return !engine.occluded(s);
            };
            d[i] = program.shade_unclamped(c, p.normal, p.normal, visible);
        }
        counts[begin / grain] = cast;
    });
    for (const auto c : counts) shadow_rays += c;
    return d;
}

}  // namespace

double EnergyBalance::relative_error() const {
    const dvec3 in = emitted + direct;
    const dvec3 gap = glm::abs(in - absorbed - escaped);
    double worst = 0.0;
    for (int c = 0; c < 3; ++c)
        if (in[c] > 0.0) worst = std::max(worst, gap[c] / in[c]);
    return worst;
}

std::vector<dvec3> solve_system(const FormFactors& f, std::span<const double> area,
                                std::span<const dvec3> e, std::span<const dvec3> rho,
                                std::span<const dvec3> d, double tolerance, int max_iterations,
                                int threads, SolveStats& stats, const core::ProgressFn& progress) {
    const std::size_t n = f.patches();
    if (area.size() != n || e.size() != n || rho.size() != n || d.size() != n)
        core::fail<core::InvalidInput>("radiosity::solve_system: ", n, " rows but ", area.size(),
                                       " areas, ", e.size(), " emissions, ", rho.size(),
                                       " reflectances and ", d.size(), " direct terms");
    const int workers = worker_count(threads);
    std::vector<dvec3> b(n, dvec3(0.0)), r(n);
    constexpr std::size_t grain = 2048;
    const std::size_t chunks = (n + grain - 1) / grain;
    std::vector<double> chunk_r(chunks), chunk_b(chunks), chunk_unshot(chunks);
    stats.history.clear();
    // Progress: tenths of a decade gained from the first residual towards the tolerance,
    // reported when the count rises (and at the first and last residual).
    std::uint64_t total = 1, done = 0;
    const auto report = [&](const Iteration& step, bool converged) {
        if (!progress) return;
        const double first = stats.history.front().residual;
        std::uint64_t now = 0;
        if (converged) now = total;
        else if (step.residual > 0.0 && first > step.residual)
            now = std::min(total - 1,
                           static_cast<std::uint64_t>(10.0 * std::log10(first / step.residual)));
        if (step.iteration == 0) {
            total =
                first > tolerance
                    ? static_cast<std::uint64_t>(std::ceil(10.0 * std::log10(first / tolerance)))
                    : 1;
            now = converged ? total : 0;
        } else if (now <= done) {
            return;
        }
        done = now;
        char stage[96];
        const int len = std::snprintf(stage, sizeof stage,
                                      "solve%citeration %d, residual %.2e, unshot %.2e",
                                      core::progress_detail_separator, step.iteration,
                                      step.residual, step.unshot);
        progress(std::string_view(
                     stage, static_cast<std::size_t>(std::clamp(len, 0, int(sizeof stage) - 1))),
                 done, total);
    };
    for (int it = 0;; ++it) {
        core::parallel_for(n, grain, workers, [&](std::size_t begin, std::size_t end) {
            double worst = 0.0, largest = 0.0, unshot = 0.0;
            for (std::size_t i = begin; i < end; ++i) {
                dvec3 h(0.0);
                for (std::uint64_t k = f.rows[i]; k < f.rows[i + 1]; ++k)
                    h += f.values[k] * b[f.columns[k]];
                r[i] = e[i] + rho[i] * (d[i] + h) - b[i];
                worst = std::max(worst, max_component(glm::abs(r[i])));
                largest = std::max(largest, max_component(b[i]));
                unshot += area[i] * (std::abs(r[i].x) + std::abs(r[i].y) + std::abs(r[i].z)) / 3.0;
            }
            chunk_unshot[begin / grain] = unshot;
            chunk_r[begin / grain] = worst;
            chunk_b[begin / grain] = largest;
        });
        double worst = 0.0, largest = 0.0, unshot = 0.0;
        for (std::size_t c = 0; c < chunks; ++c) {
            unshot += chunk_unshot[c];
            worst = std::max(worst, chunk_r[c]);
            largest = std::max(largest, chunk_b[c]);
        }
        // max_i B_i: of the current B, or (at B = 0) of the first update, so that a dark scene
        // (no emission, no direct light) is solved at once with residual 0.
        if (largest == 0.0) largest = worst;
        Iteration step;
        step.iteration = it;
        step.residual = largest > 0.0 ? worst / largest : 0.0;
        step.unshot = unshot;
        stats.history.push_back(step);
        stats.iterations = it;
        stats.residual = step.residual;
        if (step.residual <= tolerance) {
            report(step, true);
            return b;
        }
        if (it >= max_iterations)
            core::fail<core::InvalidInput>(
                "radiosity: the residual is still ", step.residual, " after ", it,
                " iterations, above radiosity.tolerance ", tolerance,
                " (raise radiosity.max_iterations, or lower a reflectance of 1)");
        for (std::size_t i = 0; i < n; ++i) b[i] += r[i];
        report(step, false);
    }
}

EnergyBalance energy_balance(const FormFactors& f, std::span<const double> area,
                             std::span<const dvec3> e, std::span<const dvec3> rho,
                             std::span<const dvec3> d, std::span<const dvec3> b) {
    const std::size_t n = f.patches();
    if (area.size() != n || e.size() != n || rho.size() != n || d.size() != n || b.size() != n)
        core::fail<core::InvalidInput>(
            "radiosity::energy_balance: arrays of different lengths for ", n, " patches");
    EnergyBalance eb;
    for (std::size_t i = 0; i < n; ++i) {
        dvec3 h(0.0);
        for (std::uint64_t k = f.rows[i]; k < f.rows[i + 1]; ++k)
            h += f.values[k] * b[f.columns[k]];
        eb.emitted += area[i] * e[i];
        eb.direct += area[i] * d[i];
        eb.absorbed += area[i] * (dvec3(1.0) - rho[i]) * (d[i] + h);
        eb.escaped += area[i] * b[i] * (1.0 - f.row_sum(i));
    }
    return eb;
}

Solution solve(std::vector<assembly::Object> objects, const scene::Scene& scene,
               const SolveOptions& opts) {
    scene::validate(scene);
    const int threads = worker_count(opts.threads);
    Solution out;
    SolveStats& stats = out.stats;
    core::Stopwatch clock;
    std::size_t n = 0;
    for (const auto& o : objects) {
        n += o.mesh.triangle_count();
        const dvec3& kd = o.material.kd;
        if (kd.x > 1.0 || kd.y > 1.0 || kd.z > 1.0)
            core::fail<core::InvalidInput>(
                o.key_path, ".material.kd: [", kd.x, ", ", kd.y, ", ", kd.z,
                "] has a component over 1; radiosity needs reflectances in [0, 1]");
    }
    const std::uint64_t per_patch = bytes_per_patch(scene.radiosity.rays);
    stats.memory_bytes = per_patch * n;
    if (stats.memory_bytes > opts.memory_budget)
        core::fail<core::InvalidInput>("radiosity: ", n, " patches at ", scene.radiosity.rays,
                                       " rays a patch need ", stats.memory_bytes >> 20,
                                       " MiB, over the memory budget of ", opts.memory_budget >> 20,
                                       " MiB (at most ", opts.memory_budget / per_patch,
                                       " patches)");
    out.objects = std::move(objects);
    out.patches = make_patches(out.objects);
    stats.objects = out.objects.size();
    stats.patches = n;

    std::vector<core::MeshBuffers> meshes;
    meshes.reserve(out.objects.size());
    double extent = 1.0;
    for (const auto& o : out.objects) {
        meshes.push_back(o.mesh);
        for (const float x : o.mesh.positions)
            extent = std::max(extent, std::abs(static_cast<double>(x)));
    }
    const rays::Engine engine(meshes);
    meshes.clear();
    const double epsilon = trace::epsilon_scale * extent;
    stats.build_ms = clock.lap();

    const bool lone_convex = out.objects.size() == 1 && out.objects[0].convex;
    out.direct = direct_light(engine, out.patches, scene, !lone_convex, epsilon, threads,
                              stats.shadow_rays);
    stats.direct_ms = clock.lap();

    const FormFactors f = form_factors(engine, out.patches,
                                       {.rays = scene.radiosity.rays,
                                        .threads = threads,
                                        .epsilon = epsilon,
                                        .stats = &stats.form_factors,
                                        .record = opts.record});
    stats.nonzeros = f.nonzeros();
    clock.lap();

    std::vector<dvec3> e(n), rho(n);
    std::vector<double> area(n);
    for (std::size_t i = 0; i < n; ++i) {
        area[i] = out.patches[i].area;
        const auto& m = out.objects[out.patches[i].object].material;
        e[i] = m.ke;
        rho[i] = m.kd;
    }
    out.radiosity = solve_system(f, area, e, rho, out.direct, scene.radiosity.tolerance,
                                 scene.radiosity.max_iterations, threads, stats, opts.progress);
    stats.solve_ms = clock.lap();

    stats.energy = energy_balance(f, area, e, rho, out.direct, out.radiosity);
    return out;
}

Solution solve_scene(const scene::Scene& scene, const core::MeshBuffers* model,
                     const SolveOptions& opts) {
    scene::validate(scene);
    if (!model && scene.objects.empty())
        core::fail<core::InvalidInput>(
            "radiosity: nothing to solve (no model and no \"objects\" in the scene)");
    core::Stopwatch clock;
    const std::uint64_t allowed = opts.memory_budget / bytes_per_patch(scene.radiosity.rays);
    assembly::AssemblyOptions assembly_opts;
    const bool memory_bound = allowed < assembly_opts.max_triangles;
    assembly_opts.max_triangles = std::min(assembly_opts.max_triangles, allowed);
    std::vector<assembly::Object> objects;
    try {
        objects = assembly::assemble(scene, model, assembly_opts);
    } catch (const core::InvalidInput& e) {
        if (!memory_bound || std::string(e.what()).find("budget") == std::string::npos) throw;
        core::fail<core::InvalidInput>(e.what(), " (radiosity: ", allowed,
                                       " patches fit the memory budget of ",
                                       opts.memory_budget >> 20, " MiB at ", scene.radiosity.rays,
                                       " rays a patch)");
    }
    const double assembly_ms = clock.lap();
    Solution s = solve(std::move(objects), scene, opts);
    s.stats.assembly_ms = assembly_ms;
    return s;
}

}  // namespace subdivkit::radiosity
