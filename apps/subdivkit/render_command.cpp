// subdivkit render: a glTF/GLB triangle mesh and a scene file in, a PNG preview out, drawn by
// the bundled software rasterizer (lib/subdivkit/raster).

#include "adaptive_sphere.h"
#include "commands.h"
#include "interrupt.h"
#include "preview.h"

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/io/gltf_scene.h"
#include "subdivkit/raster/image.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <charconv>
#include <memory>
#include <string>

namespace subdivkit::cli {

namespace {

int parse_int(std::string_view text, std::string_view what) {
    int value = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size())
        core::fail<core::InvalidInput>(what, ": \"", text, "\" is not an integer");
    return value;
}

}  // namespace

scene::Scene load_scene(const std::string& scene_path, const SceneOverrides& o, const scene::Scene& base) {
    scene::Scene s = scene_path.empty() ? base : scene::read_scene(scene_path, base);
    if (o.shading) s.shading = scene::parse_shading(*o.shading);
    if (o.size) {
        const auto x = o.size->find('x');
        if (x == std::string::npos)
            core::fail<core::InvalidInput>("--size \"", *o.size, "\" is not WIDTHxHEIGHT, e.g. 512x512");
        s.image.width = parse_int(std::string_view(*o.size).substr(0, x), "--size width");
        s.image.height = parse_int(std::string_view(*o.size).substr(x + 1), "--size height");
    }
    if (o.ssaa) s.ssaa = *o.ssaa;
    if (o.wireframe) s.wireframe = true;
    try {
        scene::validate(s);
    } catch (const core::InvalidInput& e) {
        core::fail<core::InvalidInput>("scene after the command-line overrides: ", e.what());
    }
    return s;
}

raster::RenderStats write_preview(const core::MeshBuffers& mesh, const scene::Scene& scene,
                                  const std::string& png_path, int threads) {
    raster::RenderStats stats;
    const auto image = raster::render(mesh, scene, {.threads = threads, .stats = &stats});
    const PendingOutput pending(png_path);
    raster::write_png(png_path, image);
    return stats;
}

namespace {

struct RenderArgs {
    std::string model;
    std::string scene;
    SceneOverrides overrides;
    std::string shading, size;
    int ssaa = 0;
    int threads = 0;
    std::string output = "preview.png";
    AdaptiveArgs adaptive;  // --adaptive: no model; a sphere made for this scene's camera
};

void run_render(RenderArgs& args) {
    if (!args.shading.empty()) args.overrides.shading = args.shading;
    if (!args.size.empty()) args.overrides.size = args.size;
    if (args.ssaa != 0) args.overrides.ssaa = args.ssaa;
    if (args.threads < 0) core::fail<core::InvalidInput>("--threads ", args.threads, " is negative");
    if (args.adaptive.enabled == !args.model.empty())
        core::fail<core::InvalidInput>(args.model.empty() ? "render needs a model file or --adaptive"
                                                          : "--adaptive makes its own sphere: give no model file");
    // The glTF file's lights, camera and material first; the scene file overrides them.
    const auto s = args.adaptive.enabled ? load_scene(args.scene, args.overrides)
                                         : load_scene(args.scene, args.overrides, io::read_gltf_scene(args.model));
    const auto mesh = args.adaptive.enabled ? adaptive_sphere_buffers(args.adaptive, s, 1.0)
                                            : io::read_gltf(args.model);
    const auto st = write_preview(mesh, s, args.output, args.threads);
    fmt::print("wrote {}: {}x{}, {} shading, ssaa {}, {} triangles ({} culled, {} clipped, {} drawn)\n",
               args.output, s.image.width, s.image.height, scene::to_string(s.shading), s.ssaa,
               st.triangles, st.culled, st.clipped, st.rasterized);
    fmt::print("  time:   vertex {:.3f} ms, setup {:.3f} ms, raster {:.3f} ms, overlay {:.3f} ms, "
               "resolve {:.3f} ms ({} fragments)\n",
               st.vertex_ms, st.setup_ms, st.raster_ms, st.overlay_ms, st.resolve_ms, st.fragments);
}

}  // namespace

void add_render_command(CLI::App& app) {
    auto args = std::make_shared<RenderArgs>();
    auto* cmd = app.add_subcommand("render", "Render a glTF/GLB mesh to PNG with the software rasterizer");
    cmd->add_option("model", args->model, "Input mesh, .glb or .gltf (none with --adaptive)");
    add_adaptive_options(cmd, args->adaptive);
    cmd->add_option("--scene", args->scene,
                    "Scene JSON (docs/SCENE_FORMAT.md), on top of the glTF file's own lights, camera and material");
    cmd->add_option("--shading", args->shading, "Override: flat, gouraud, phong or blinn-phong");
    cmd->add_option("--size", args->size, "Override the image size, WIDTHxHEIGHT");
    cmd->add_option("--ssaa", args->ssaa, "Override: supersampling, N x N samples per pixel (1-8)");
    cmd->add_flag("--wireframe", args->overrides.wireframe, "Draw the triangle edges over the image");
    cmd->add_option("--threads", args->threads, "Render threads (0: one per core)")->capture_default_str();
    cmd->add_option("-o,--output", args->output, "Output PNG")->capture_default_str();
    cmd->callback([args] { run_render(*args); });
}

}  // namespace subdivkit::cli
