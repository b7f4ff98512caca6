// subdivkit sphere: a base solid refined by one of the lecture's schemes, projected onto a
// sphere, with vertex normals, written as glTF.

#include "adaptive_sphere.h"
#include "commands.h"
#include "interrupt.h"
#include "memory_budget.h"
#include "sphere_target.h"
#include "preview.h"
#include "stopwatch.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <memory>
#include <string>

namespace subdivkit::cli {

namespace {

struct SphereArgs {
    std::string scheme = "midpoint";
    int level = 5;
    std::string base = "tetrahedron";
    std::string normals = "analytic";
    double radius = 1.0;
    std::string output = "sphere.glb";
    SphereTargetArgs target;  // error targets and the flat path (sphere_target.h)
    AdaptiveArgs adaptive;    // refinement for one camera (adaptive_sphere.h)
    std::string scene;        // --scene: the camera --adaptive refines for
    std::string preview;        // PNG rendered from the buffers, when set
    std::string preview_scene;  // scene JSON for it; the format's defaults when empty
};

void run_sphere(const SphereArgs& request, const CLI::App* cmd) {
    SphereArgs args = request;
    // On SIGINT/SIGTERM the temporary file of the output (either path below) is removed.
    const PendingOutput pending(args.output);
    // Error targets choose base, scheme and level; midpoint spheres with analytic or no
    // normals skip the OpenMesh connectivity (the flat path).
    if (!(args.radius > 0.0) || !std::isfinite(args.radius))
        core::fail<core::InvalidInput>("--radius ", args.radius, " is not a positive number");
    if (args.level < 0) core::fail<core::InvalidInput>("--level ", args.level, " is negative");
    if (args.adaptive.enabled) {
        if (args.scene.empty()) core::fail<core::InvalidInput>("--adaptive needs --scene");
        for (const char* opt : {"--level", "--scheme", "--base", "--normals", "--max-error",
                                "--max-normal-angle", "--pixels"})
            if (cmd->count(opt))
                core::fail<core::InvalidInput>(opt, " cannot be combined with --adaptive");
        const auto s = load_scene(args.scene, {});
        const auto buffers = adaptive_sphere_buffers(args.adaptive, s, args.radius);
        io::write_gltf(args.output, buffers);
        fmt::print("wrote {}: adaptive midpoint sphere, radius {}, analytic normals\n",
                   args.output, args.radius);
        if (!args.preview.empty()) {
            const auto st = write_preview(buffers, load_scene(args.preview_scene, {}, s), args.preview);
            fmt::print("  preview: {} ({:.3f} ms)\n", args.preview, st.total_ms());
        }
        return;
    }
    apply_sphere_target(cmd, args.target, args.radius, args.scheme, args.base, args.level);
    if (flat_path_applies(args.target, args.scheme, args.normals) && args.preview.empty()) {
        run_flat_sphere(args.target, args.base, args.level, args.radius, args.normals, args.output);
        return;
    }
    const auto scheme = subdiv::parse_scheme(args.scheme);
    const auto base = shapes::parse_base(args.base);
    if (args.level < 0) core::fail<core::InvalidInput>("--level ", args.level, " is negative");
    if (!(args.radius > 0.0) || !std::isfinite(args.radius))
        core::fail<core::InvalidInput>("--radius ", args.radius, " is not a positive number");
    const bool flat = args.normals == "flat";
    const bool analytic = args.normals == "analytic";
    const bool none = args.normals == "none";
    const auto weighting = flat || analytic || none ? normals::Weighting::uniform
                                            : normals::parse_weighting(args.normals);

    // Check the size before allocating anything.
    const auto& solid = shapes::solid_data(base);
    const subdiv::Counts c0{solid.vertices.size(), solid.vertices.size() + solid.triangles.size() - 2,
                            solid.triangles.size()};
    const auto counts = subdiv::refined_counts(scheme, c0, args.level);
    const std::uint64_t buffer_vertices = flat ? 3 * counts.faces : counts.vertices;
    const std::uint64_t need = subdiv::estimated_mesh_bytes(counts, sizeof(core::TriMesh::Point)) +
                               buffer_vertices * 24 + counts.faces * 12 +
                               counts.vertices * sizeof(OpenMesh::Vec3d);
    require_memory(need, fmt::format("{} level {} ({} faces)", args.scheme, args.level, counts.faces));
    if (buffer_vertices > UINT32_MAX)
        core::fail<core::InvalidInput>("level ", args.level, " has ", buffer_vertices,
                                       " vertices, more than glTF's uint32 indices can address");

    const subdiv::SphereProjection sphere(core::Sphere{{0, 0, 0}, args.radius});
    Stopwatch clock;
    auto mesh = shapes::make_solid(base);
    for (auto v : mesh.vertices()) mesh.set_point(v, mesh.point(v) * args.radius);
    const double t_base = clock.lap();
    subdiv::subdivide(mesh, scheme, args.level, sphere);
    const double t_subdiv = clock.lap();

    core::MeshBuffers buffers;
    double t_normals = 0;
    if (flat) {
        const auto fn = normals::face_normals(mesh);
        t_normals = clock.lap();
        buffers = core::to_unwelded_buffers(mesh, fn);
    } else if (none) {
        buffers = core::to_indexed_buffers(mesh);
    } else {
        const auto vn = analytic ? normals::analytic_normals(mesh, sphere)
                                 : normals::vertex_normals(mesh, weighting);
        t_normals = clock.lap();
        buffers = core::to_indexed_buffers(mesh, vn);
    }
    const double t_buffers = clock.lap();
    io::write_gltf(args.output, buffers);
    const double t_write = clock.lap();

    fmt::print("wrote {}: {} scheme, level {}, base {}, {} normals, radius {}\n", args.output,
               args.scheme, args.level, args.base, args.normals, args.radius);
    fmt::print("  mesh:   {} vertices, {} faces, {} edges\n", mesh.n_vertices(), mesh.n_faces(),
               mesh.n_edges());
    fmt::print("  buffer: {} vertices, {} triangles\n", buffers.vertex_count(),
               buffers.triangle_count());
    fmt::print("  time:   base {:.3f} ms, subdivide {:.3f} ms, normals {:.3f} ms, "
               "buffers {:.3f} ms, write {:.3f} ms\n",
               t_base, t_subdiv, t_normals, t_buffers, t_write);
    if (!args.preview.empty()) {
        const auto st = write_preview(buffers, load_scene(args.preview_scene, {}), args.preview);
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
                    "analytic (true sphere normals), max, angle, area, uniform, flat, or none")
        ->capture_default_str();
    cmd->add_option("--radius", args->radius, "Sphere radius")->capture_default_str();
    cmd->add_option("-o,--output", args->output, "Output file, .glb or .gltf")->capture_default_str();
    cmd->add_option("--preview", args->preview, "Also render the mesh to this PNG");
    cmd->add_option("--preview-scene", args->preview_scene, "Scene JSON for --preview");
    add_sphere_target_options(cmd, args->target);
    add_adaptive_options(cmd, args->adaptive);
    cmd->add_option("--scene", args->scene, "--adaptive: scene JSON whose camera and image size "
                                            "the sphere is refined for");
    cmd->callback([args, cmd] { run_sphere(*args, cmd); });
}

}  // namespace subdivkit::cli
