// subdivkit sphere: a base solid refined by one of the lecture's schemes, projected onto a
// sphere, with vertex normals, written as glTF. The request is parsed here, once, and run by
// the library's sphere pipeline (lib/subdivkit/sphere/pipeline.h).

#include "adaptive_sphere.h"
#include "commands.h"
#include "interrupt.h"
#include "preview.h"
#include "progress.h"

#include "subdivkit/core/error.h"
#include "subdivkit/core/stopwatch.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/sphere/pipeline.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>

namespace subdivkit::cli {

namespace {

struct SphereArgs {
    std::string scheme{subdiv::to_string(sphere::kDefaultScheme)};
    int level = sphere::kDefaultLevel;
    std::string base{shapes::to_string(sphere::kDefaultBase)};
    std::string normals = "analytic";
    double radius = 1.0;
    std::optional<double> max_error, max_normal_angle, pixels;
    int threads = 1;
    bool generic = false;
    std::string output = "sphere.glb";
    AdaptiveArgs adaptive;      // refinement for one camera (adaptive_sphere.h)
    std::string scene;          // --scene: the camera --adaptive refines for
    std::string preview;        // PNG rendered from the buffers, when set
    std::string preview_scene;  // scene JSON for it; the format's defaults when empty
};

/// The command line as a typed request: every name is parsed here and nowhere else.
sphere::Request to_request(const SphereArgs& args, const CLI::App* cmd) {
    sphere::Request r;
    if (cmd->count("--scheme")) r.scheme = subdiv::parse_scheme(args.scheme);
    if (cmd->count("--base")) r.base = shapes::parse_base(args.base);
    if (cmd->count("--level")) r.level = args.level;
    r.normals = sphere::parse_normals(args.normals);
    r.max_error = args.max_error;
    r.max_normal_angle = args.max_normal_angle;
    r.pixels = args.pixels;
    r.radius = args.radius;
    r.threads = args.threads;
    r.force_generic = args.generic;
    return r;
}

void run_sphere(const SphereArgs& args, const CLI::App* cmd) {
    // On SIGINT/SIGTERM the temporary file of the output is removed.
    const PendingOutput pending(args.output);
    if (args.adaptive.enabled) {
        if (args.scene.empty()) core::fail<core::InvalidInput>("--adaptive needs --scene");
        if (!(args.radius > 0.0) || !std::isfinite(args.radius))
            core::fail<core::InvalidInput>("--radius ", args.radius, " is not a positive number");
        for (const char* opt : {"--level", "--scheme", "--base", "--normals", "--max-error",
                                "--max-normal-angle", "--pixels"})
            if (cmd->count(opt))
                core::fail<core::InvalidInput>(opt, " cannot be combined with --adaptive");
        const auto s = load_scene(args.scene, {});
        const auto buffers = adaptive_sphere_buffers(args.adaptive, s, args.radius);
        io::write_gltf(args.output, buffers);
        fmt::print("wrote {}: adaptive midpoint sphere, radius {}, analytic normals\n", args.output,
                   args.radius);
        if (!args.preview.empty()) {
            const auto st = write_preview(buffers, load_scene(args.preview_scene, {}, s),
                                          args.preview);
            fmt::print("  preview: {} ({:.3f} ms)\n", args.preview, st.total_ms());
        }
        return;
    }
    const sphere::Plan plan = sphere::plan(to_request(args, cmd));
    const std::string scheme{subdiv::to_string(plan.scheme)}, base{shapes::to_string(plan.base)};
    if (plan.target)
        fmt::print(
            "target: chose {} {} level {} ({} faces): radial error {:.3g} ({:.3g} of the "
            "radius), facet angle {:.3g} degrees{}\n",
            base, scheme, plan.level, plan.target->faces, plan.target->error.radial * plan.radius,
            plan.target->error.radial, plan.target->error.normal_deg,
            plan.target->error.estimated ? " (extrapolated)" : "");

    stage_reached("subdividing");
    Progress progress("sphere");
    if (sphere::streams(plan) && args.preview.empty()) {
        // Nothing needs the buffers but the file: the last level is made chunk by chunk into
        // reused buffers and written, never held whole (io::MeshSource), in one pass (the
        // JSON's bounds are gathered on the way and the JSON written last, at a length that
        // does not depend on them); on two threads one makes a chunk while the other writes
        // one. Faster than holding the buffers on one thread too (README, "Streaming the
        // file": no fresh pages to fault in and zero).
        core::Stopwatch clock;
        auto opts = sphere::direct_options(plan);
        opts.progress = progress.sink();
        const sphere::DirectLastLevel last(opts);
        const io::MeshSource source{
            .vertices = last.vertex_count(),
            .triangles = last.triangle_count(),
            .normals = last.has_normals(),
            .triangle_step = sphere::DirectLastLevel::triangle_step,
            .fill_vertices = [&](std::uint64_t b, std::uint64_t e, float* p,
                                 float* n) { last.vertices(b, e, p, n); },
            .fill_triangles = [&](std::uint64_t b, std::uint64_t e,
                                  std::uint32_t* t) { last.triangles(b, e, t); }};
        io::write_gltf(args.output, source, {}, plan.threads);
        progress.finish();
        fmt::print("wrote {}: {} scheme, level {}, base {}, {} normals, radius {}\n", args.output,
                   scheme, plan.level, base, sphere::to_string(plan.normals), plan.radius);
        fmt::print("  buffer: {} vertices, {} triangles (direct path, {} thread{}, streamed)\n",
                   source.vertices, source.triangles, plan.threads, plan.threads == 1 ? "" : "s");
        fmt::print("  time:   made and written in {:.3f} ms\n", clock.lap());
        return;
    }
    const auto result = sphere::build(plan, progress.sink());
    progress.finish();
    core::Stopwatch clock;
    io::write_gltf(args.output, result.buffers);
    const double t_write = clock.lap();

    const auto& b = result.buffers;
    fmt::print("wrote {}: {} scheme, level {}, base {}, {} normals, radius {}\n", args.output,
               scheme, plan.level, base, sphere::to_string(plan.normals), plan.radius);
    if (plan.path == sphere::Path::direct) {
        fmt::print("  buffer: {} vertices, {} triangles (direct path, {} thread{})\n",
                   b.vertex_count(), b.triangle_count(), plan.threads,
                   plan.threads == 1 ? "" : "s");
        if (result.ms.normals > 0)
            fmt::print("  time:   buffers {:.3f} ms, normals {:.3f} ms, write {:.3f} ms\n",
                       result.ms.buffers, result.ms.normals, t_write);
        else
            fmt::print("  time:   buffers {:.3f} ms, write {:.3f} ms\n", result.ms.buffers,
                       t_write);
    } else {
        fmt::print("  mesh:   {} vertices, {} faces, {} edges\n", result.mesh_counts.vertices,
                   result.mesh_counts.faces, result.mesh_counts.edges);
        fmt::print("  buffer: {} vertices, {} triangles (generic path)\n", b.vertex_count(),
                   b.triangle_count());
        fmt::print(
            "  time:   base {:.3f} ms, subdivide {:.3f} ms, normals {:.3f} ms, "
            "buffers {:.3f} ms, write {:.3f} ms\n",
            result.ms.base, result.ms.subdivide, result.ms.normals, result.ms.buffers, t_write);
    }
    if (!args.preview.empty()) {
        const auto st = write_preview(b,
                                      args.preview_scene.empty()
                                          ? default_preview_scene()
                                          : load_scene(args.preview_scene, {}),
                                      args.preview);
        fmt::print("  preview: {} ({:.3f} ms)\n", args.preview, st.total_ms());
    }
}

}  // namespace

void add_sphere_command(CLI::App& app) {
    auto args = std::make_shared<SphereArgs>();
    auto* cmd = app.add_subcommand("sphere", "Write a sphere mesh refined from a base solid");
    cmd->add_option("--scheme", args->scheme, "midpoint (1->4), centroid (1->3) or incenter (1->3)")
        ->capture_default_str();
    cmd->add_option("--level", args->level, "Times the scheme is applied")->capture_default_str();
    cmd->add_option("--base", args->base, "tetrahedron, octahedron or icosahedron")
        ->capture_default_str();
    cmd->add_option("--normals", args->normals,
                    "analytic (true sphere normals), uniform, area, angle, max, flat, or none")
        ->capture_default_str();
    cmd->add_option("--radius", args->radius, "Sphere radius")->capture_default_str();
    cmd->add_option("--max-error", args->max_error,
                    "Choose base, scheme and the smallest level whose radial deviation from the "
                    "sphere is under this (model units)");
    cmd->add_option("--max-normal-angle", args->max_normal_angle,
                    "... whose facets' normals are off the sphere's by less than this (degrees)");
    cmd->add_option("--pixels", args->pixels,
                    "... whose silhouette deviates by under half a pixel when the sphere is this "
                    "many pixels across on screen");
    cmd->add_option("--threads", args->threads, "Threads for the direct path (1 or 2; same output)")
        ->capture_default_str();
    cmd->add_flag("--generic", args->generic,
                  "Build through the OpenMesh operators even where the direct path applies");
    cmd->add_option("-o,--output", args->output, "Output file, .glb or .gltf")
        ->capture_default_str();
    cmd->add_option("--preview", args->preview, "Also render the mesh to this PNG");
    cmd->add_option("--preview-scene", args->preview_scene, "Scene JSON for --preview");
    add_adaptive_options(cmd, args->adaptive);
    cmd->add_option("--scene", args->scene,
                    "--adaptive: scene JSON whose camera and image size "
                    "the sphere is refined for");
    cmd->callback([args, cmd] { run_sphere(*args, cmd); });
}

}  // namespace subdivkit::cli
