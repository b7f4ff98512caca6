// subdivkit radiosity: a scene of objects solved for radiosity (SCENE_FORMAT.md Part 2,
// `method: radiosity`, whatever the file's own method), written as a glTF with the radiosity
// baked in as COLOR_0 (KHR_materials_unlit), and optionally a PNG preview from the scene's
// camera. Progress (iteration, residual, energy still unshot) goes to stderr on a terminal,
// through cli::Progress.

#include "commands.h"
#include "interrupt.h"
#include "preview.h"
#include "progress.h"
#include "radiosity_report.h"

#include "subdivkit/core/error.h"
#include "subdivkit/radiosity/radiosity.h"
#include "subdivkit/raster/image.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <memory>
#include <string>

namespace subdivkit::cli {

namespace {

struct RadiosityArgs {
    std::string scene;
    std::string output;
    std::string preview;
    SceneOverrides overrides;
    std::string shading, size;
    int threads = 0;
    double budget_mib = 1024;
};

void run_radiosity(RadiosityArgs& args) {
    if (!args.shading.empty()) args.overrides.shading = args.shading;
    if (!args.size.empty()) args.overrides.size = args.size;
    if (args.threads < 0)
        core::fail<core::InvalidInput>("--threads ", args.threads, " is negative");
    if (!(args.budget_mib > 0) || args.budget_mib > 1e9)
        core::fail<core::InvalidInput>("--memory-budget ", args.budget_mib,
                                       " MiB is outside (0, 1e9]");
    auto s = load_scene(args.scene, args.overrides);
    s.method = scene::Method::radiosity;
    scene::validate(s);
    radiosity::SolveOptions opts;
    opts.threads = args.threads;
    opts.memory_budget = static_cast<std::uint64_t>(args.budget_mib * 1024.0 * 1024.0);
    Progress progress("radiosity");
    opts.progress = progress.sink();
    const auto solution = radiosity::solve_scene(s, nullptr, opts);
    progress.finish();
    {
        const PendingOutput pending(args.output);
        radiosity::write_gltf(solution, args.output);
    }
    fmt::print("wrote {}: {} patches, COLOR_0 per vertex, KHR_materials_unlit\n", args.output,
               solution.stats.patches);
    if (!args.preview.empty()) {
        const auto image = radiosity::render(solution, s, args.threads);
        const PendingOutput pending(args.preview);
        raster::write_png(args.preview, image);
        fmt::print("wrote {}: {}x{}, {} shading\n", args.preview, s.image.width, s.image.height,
                   s.shading == scene::Shading::flat ? "flat (patch B)" : "gouraud (vertex B)");
    }
    print_radiosity_stats(solution.stats);
}

}  // namespace

void add_radiosity_command(CLI::App& app) {
    auto args = std::make_shared<RadiosityArgs>();
    auto* cmd = app.add_subcommand("radiosity",
                                   "Solve a scene of objects for radiosity and bake it into a glTF "
                                   "(COLOR_0, KHR_materials_unlit)");
    cmd->add_option("scene", args->scene,
                    "Scene JSON with \"objects\" (docs/SCENE_FORMAT.md Part 2)")
        ->required();
    cmd->add_option("-o,--output", args->output, "Output .glb or .gltf")->required();
    cmd->add_option("--preview", args->preview,
                    "Also write the scene camera's image of the solution (PNG)");
    cmd->add_option("--shading", args->shading,
                    "Preview: flat (each patch's B) or gouraud (vertex B)");
    cmd->add_option("--size", args->size, "Preview size override, WIDTHxHEIGHT");
    cmd->add_option("--memory-budget", args->budget_mib, "Memory the solve may use, MiB")
        ->capture_default_str();
    cmd->add_option("--threads", args->threads, "Threads (0: one per core)")->capture_default_str();
    cmd->callback([args] { run_radiosity(*args); });
}

}  // namespace subdivkit::cli
