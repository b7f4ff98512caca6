// subdivkit scene: a scene file (SCENE_FORMAT.md, Part 1 or 2) written as one glTF file, with
// an optional command-line mesh as one more object; `render OUT.glb` reads it back.

#include "commands.h"
#include "interrupt.h"
#include "preview.h"

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/io/gltf_scene.h"
#include "subdivkit/render/scene_export.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <memory>
#include <string>

namespace subdivkit::cli {

void export_scene_gltf(const std::string& out, const scene::Scene& s,
                       const core::MeshBuffers* model, bool embed) {
    std::vector<std::string> notes;
    {
        const PendingOutput pending(out);
        notes = render::export_gltf(out, s, model, embed);
    }
    fmt::print("wrote {}: {} object(s), {} light(s), the camera (method {})\n", out,
               s.objects.size() + (model ? 1 : 0), s.lights.size(), scene::to_string(s.method));
    if (!notes.empty()) {
        fmt::print(
            "  glTF only approximates (the exact values are in its extras, which `subdivkit render` reads):\n");
        for (const auto& n : notes) fmt::print("    {}\n", n);
    }
}

namespace {

struct SceneArgs {
    std::string scene;
    std::string model;
    std::string output;
    bool embed = false;
};

void run_scene(const SceneArgs& args) {
    if (args.output.empty())
        core::fail<core::InvalidInput>("scene: give the output file with -o OUT.glb");
    const auto s = load_scene(
        args.scene, {}, args.model.empty() ? scene::Scene{} : io::read_gltf_scene(args.model));
    core::MeshBuffers mesh;
    if (!args.model.empty()) mesh = io::read_gltf(args.model);
    export_scene_gltf(args.output, s, args.model.empty() ? nullptr : &mesh, args.embed);
}

}  // namespace

void add_scene_command(CLI::App& app) {
    auto args = std::make_shared<SceneArgs>();
    auto* cmd = app.add_subcommand("scene",
                                   "Write a scene file (its objects, lights and camera) as one "
                                   "glTF/GLB file that `render` reads back");
    cmd->add_option("scene", args->scene, "Scene JSON (docs/SCENE_FORMAT.md)")->required();
    cmd->add_option("model", args->model, "A glTF/GLB mesh as one more object (optional)");
    cmd->add_option("-o,--output", args->output, "Output .glb or .gltf")->required();
    cmd->add_flag("--embed", args->embed, "For .gltf: embed the buffer instead of a sidecar .bin");
    cmd->callback([args] { run_scene(*args); });
}

}  // namespace subdivkit::cli
