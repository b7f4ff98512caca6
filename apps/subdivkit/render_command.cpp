// subdivkit render: a glTF/GLB triangle mesh and/or a scene file of objects in, a PNG out,
// drawn by the bundled software rasterizer or ray traced (lib/subdivkit/render dispatches on
// the scene's `method`, or on --method).

#include "adaptive_sphere.h"
#include "commands.h"
#include "gltf_input.h"
#include "interrupt.h"
#include "preview.h"
#include "progress.h"
#include "radiosity_report.h"

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/io/gltf_scene.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/render/scene_render.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <charconv>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <string>
#include <utility>

namespace subdivkit::cli {

namespace {

int parse_int(std::string_view text, std::string_view what) {
    int value = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size())
        core::fail<core::InvalidInput>(what, ": \"", text, "\" is not an integer");
    return value;
}

/// Whether the scene file (already read and checked by load_scene) sets any of `keys` at its
/// top level.
bool scene_file_sets(const std::string& path, std::initializer_list<const char*> keys) {
    if (path.empty()) return false;
    std::ifstream in(path);
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_object()) return false;
    for (const char* key : keys)
        if (j.contains(key)) return true;
    return false;
}

}  // namespace

scene::Scene load_scene(const std::string& scene_path, const SceneOverrides& o,
                        const scene::Scene& base) {
    scene::Scene s = scene_path.empty() ? base : scene::read_scene(scene_path, base);
    if (o.shading) s.shading = scene::parse_shading(*o.shading);
    if (o.size) {
        const auto x = o.size->find('x');
        if (x == std::string::npos)
            core::fail<core::InvalidInput>("--size \"", *o.size,
                                           "\" is not WIDTHxHEIGHT, e.g. 512x512");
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

scene::Scene default_preview_scene() {
    scene::Scene s;
    s.image.background = {0.3, 0.3, 0.35};
    for (auto& light : s.lights) light.ambient = {0.2, 0.2, 0.2};
    return s;
}

raster::RenderStats write_preview(const core::MeshBuffers& mesh, const scene::Scene& scene,
                                  const std::string& png_path, int threads) {
    raster::RenderStats stats;
    stage_reached("rendering");
    Progress progress("preview");
    const auto image = raster::render(
        mesh, scene, {.threads = threads, .stats = &stats, .progress = progress.sink()});
    progress.finish();
    const PendingOutput pending(png_path);
    raster::write_png(png_path, image);
    return stats;
}

namespace {

struct RenderArgs {
    std::string model;
    std::string scene;
    SceneOverrides overrides;
    std::string shading, size, method;
    int ssaa = 0;
    int threads = 0;
    std::string output = "preview.png";
    std::string export_gltf;  // --export-gltf: the scene as one glTF file too
    AdaptiveArgs adaptive;    // --adaptive: no model; a sphere made for this scene's camera
    GltfInputArgs input;
};

void run_render(RenderArgs& args) {
    if (!args.shading.empty()) args.overrides.shading = args.shading;
    if (!args.size.empty()) args.overrides.size = args.size;
    if (args.ssaa != 0) args.overrides.ssaa = args.ssaa;
    if (args.threads < 0)
        core::fail<core::InvalidInput>("--threads ", args.threads, " is negative");
    if (args.adaptive.enabled && !args.model.empty())
        core::fail<core::InvalidInput>("--adaptive makes its own sphere: give no model file");
    if (args.model.empty() && args.scene.empty() && !args.adaptive.enabled)
        core::fail<core::InvalidInput>("render: give a MODEL, a --scene with \"objects\", or both");
    // The glTF file's lights, camera and material first; the scene file overrides them. A
    // scene glTF (`subdivkit scene`) brings its objects instead of one merged mesh.
    const io::GltfReadOptions read_options = args.input.options();
    const auto from_gltf = args.model.empty() ? scene::Scene{}
                                              : io::read_gltf_scene(args.model, {}, read_options);
    bool model_is_scene = !from_gltf.objects.empty();
    auto s = load_scene(args.scene, args.overrides, from_gltf);
    if (!args.model.empty())
        if (const auto note = io::fit_gltf_camera_aspect(s, from_gltf.camera.aspect))
            fmt::print(stderr, "subdivkit: warning: {}: {}\n", args.model, *note);
    if (!args.method.empty()) {
        try {
            s.method = scene::parse_method(args.method);
            scene::validate(s);
        } catch (const core::InvalidInput& e) {
            core::fail<core::InvalidInput>("--method ", args.method, ": ", e.what());
        }
    }
    core::MeshBuffers mesh;
    if (!args.model.empty() && !model_is_scene) {
        auto read = io::read_gltf_mesh(args.model, read_options);
        print_gltf_warnings(args.model, read.warnings);
        // Several materials: one object (one draw) per material, the model as those objects,
        // each with its own sidedness. What the scene file sets wins over the glTF file, as it
        // does for a model of one material: its `material` (and `back_material`) for every
        // part, its `cull` or `two_sided` for every draw.
        auto parts = io::gltf_material_objects(args.model, read, s);
        const bool own_material = scene_file_sets(args.scene, {"material"});
        const bool own_back = scene_file_sets(args.scene, {"back_material"});
        const bool own_sides = scene_file_sets(args.scene, {"cull", "two_sided"});
        for (auto& o : parts) {
            if (own_material) o.material = s.material;
            if (own_back) o.back_material = s.back_material;
            if (own_sides) o.two_sided.reset();
        }
        if (parts.empty()) {
            mesh = std::move(read.buffers);
        } else {
            for (auto& o : parts) s.objects.push_back(std::move(o));
            model_is_scene = true;
        }
    }
    if (args.adaptive.enabled) mesh = adaptive_sphere_buffers(args.adaptive, s, 1.0);
    const bool have_mesh = (!args.model.empty() && !model_is_scene) || args.adaptive.enabled;
    render::SceneRenderStats st;
    render::SceneRenderOptions render_opts{.threads = args.threads, .stats = &st};
    stage_reached("rendering");
    Progress progress("render");
    render_opts.progress = progress.sink();
    render_opts.radiosity.progress = progress.sink();
    const auto image = render::render_scene(s, have_mesh ? &mesh : nullptr, render_opts);
    progress.finish();
    // After the render (which checks everything) and before the PNG: a failure leaves neither.
    if (!args.export_gltf.empty())
        export_scene_gltf(args.export_gltf, s, have_mesh ? &mesh : nullptr, false);
    {
        const PendingOutput pending(args.output);
        raster::write_png(args.output, image);
    }
    fmt::print("wrote {}: {}x{}, method {}, {} shading, ssaa {}, {} object(s)\n", args.output,
               s.image.width, s.image.height, scene::to_string(s.method),
               scene::to_string(s.shading), s.ssaa, st.objects);
    if (s.method == scene::Method::raster) {
        const auto& r = st.raster;
        fmt::print("  raster: {} triangles ({} culled, {} clipped, {} drawn)\n", r.triangles,
                   r.culled, r.clipped, r.rasterized);
        fmt::print(
            "  time:   assembly {:.3f} ms, vertex {:.3f} ms, setup {:.3f} ms, raster {:.3f} ms, "
            "overlay {:.3f} ms, resolve {:.3f} ms ({} fragments)\n",
            st.assembly_ms, r.vertex_ms, r.setup_ms, r.raster_ms, r.overlay_ms, r.resolve_ms,
            r.fragments);
    } else if (s.method == scene::Method::radiosity) {
        print_radiosity_stats(st.radiosity);
        fmt::print("  image: {:.3f} ms through the rasterizer\n", st.draw_ms);
    } else {
        const auto& t = st.trace;
        fmt::print(
            "  rays:   {} primary, {} shadow, {} reflection ({} hits); shadow rays skipped: {} zero "
            "contribution, {} lone convex object\n",
            t.primary, t.shadow, t.reflection, t.hits, t.shadow_skipped_zero,
            t.shadow_skipped_convex);
        fmt::print(
            "  time:   assembly {:.3f} ms, build {:.3f} ms ({} triangles), trace {:.3f} ms, "
            "resolve {:.3f} ms\n",
            st.assembly_ms, t.build_ms, t.triangles, t.trace_ms, t.resolve_ms);
    }
}

}  // namespace

void add_render_command(CLI::App& app) {
    auto args = std::make_shared<RenderArgs>();
    auto* cmd = app.add_subcommand("render",
                                   "Render a glTF/GLB mesh or a scene of objects to PNG "
                                   "(software rasterizer, Whitted ray tracer or radiosity)");
    cmd->add_option(
        "model", args->model,
        "Input mesh, .glb or .gltf (optional when the scene has objects; none with --adaptive)");
    add_adaptive_options(cmd, args->adaptive);
    add_gltf_input_options(cmd, args->input);
    cmd->add_option(
        "--scene", args->scene,
        "Scene JSON (docs/SCENE_FORMAT.md), on top of the glTF file's own lights, camera and material");
    cmd->add_option("--method", args->method,
                    "Override the scene's method: raster, raytrace or radiosity");
    cmd->add_option("--shading", args->shading, "Override: flat, gouraud, phong or blinn-phong");
    cmd->add_option("--size", args->size, "Override the image size, WIDTHxHEIGHT");
    cmd->add_option("--ssaa", args->ssaa, "Override: supersampling, N x N samples per pixel (1-8)");
    cmd->add_flag("--wireframe", args->overrides.wireframe,
                  "Draw the triangle edges over the image");
    cmd->add_option("--threads", args->threads, "Render threads (0: one per core)")
        ->capture_default_str();
    cmd->add_option("-o,--output", args->output, "Output PNG")->capture_default_str();
    cmd->add_option("--export-gltf", args->export_gltf,
                    "Also write the scene as one .glb/.gltf, as `subdivkit scene` does");
    cmd->callback([args] { run_render(*args); });
}

}  // namespace subdivkit::cli
