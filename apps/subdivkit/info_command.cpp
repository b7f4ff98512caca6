// subdivkit info: what a glTF/GLB file holds, as read back by the io module, with what the
// reader warned about, skipped or ignored; as text or (--json) as one JSON document.

#include "commands.h"
#include "gltf_input.h"

#include "subdivkit/io/gltf.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <string>

namespace subdivkit::cli {

namespace {

struct InfoArgs {
    std::string file;
    bool json = false;
    GltfInputArgs input;
};

std::string join(const std::vector<std::string>& parts) {
    std::string out;
    for (const auto& p : parts) out += (out.empty() ? "" : ", ") + p;
    return out.empty() ? "none" : out;
}

std::string where(const io::GltfPrimitiveReport& r) {
    std::string s = fmt::format("meshes[{}].primitives[{}]", r.mesh, r.primitive);
    if (r.node) s += fmt::format(" (nodes[{}])", *r.node);
    return s;
}

void print_json(const std::string& file, const io::GltfSummary& s) {
    nlohmann::ordered_json j;
    j["file"] = file;
    j["generator"] = s.generator;
    j["version"] = s.version;
    j["file_bytes"] = s.file_bytes;
    j["external_bytes"] = s.external_bytes;
    j["counts"] = {{"meshes", s.meshes}, {"primitives", s.primitives}, {"nodes", s.nodes},
                   {"scenes", s.scenes}, {"materials", s.materials},   {"cameras", s.cameras},
                   {"lights", s.lights}};
    j["vertices"] = s.vertices;
    j["triangles"] = s.triangles;
    j["index_type"] = s.index_type;
    j["has_normals"] = s.has_normals;
    j["has_phong_material"] = s.has_phong_material;
    j["bounds"] = {{"min", {s.min[0], s.min[1], s.min[2]}},
                   {"max", {s.max[0], s.max[1], s.max[2]}}};
    j["extensions_used"] = s.extensions_used;
    j["extensions_required"] = s.extensions_required;
    auto& prims = j["primitives"] = nlohmann::ordered_json::array();
    for (const auto& r : s.drawn) {
        nlohmann::ordered_json p;
        p["node"] = r.node ? nlohmann::ordered_json(*r.node) : nlohmann::ordered_json(nullptr);
        p["mesh"] = r.mesh;
        p["primitive"] = r.primitive;
        p["mode"] = r.mode;
        p["read"] = r.read;
        p["triangles"] = r.triangles;
        p["attributes"] = r.attributes;
        p["ignored"] = r.ignored;
        prims.push_back(std::move(p));
    }
    auto& warnings = j["warnings"] = nlohmann::ordered_json::array();
    for (const auto& w : s.warnings) warnings.push_back({{"code", w.code}, {"message", w.message}});
    fmt::print("{}\n", j.dump(2));
}

void run_info(const InfoArgs& args) {
    const auto s = io::summarize_gltf(args.file, args.input.options());
    if (args.json) {
        print_json(args.file, s);
        return;
    }
    const auto& file = args.file;
    fmt::print("{}\n", file);
    fmt::print("  generator:  {}\n", s.generator.empty() ? "(none)" : s.generator);
    fmt::print("  version:    {}\n", s.version);
    if (s.external_bytes > 0)
        fmt::print("  file size:  {} bytes (+ {} bytes of external buffers)\n", s.file_bytes,
                   s.external_bytes);
    else fmt::print("  file size:  {} bytes\n", s.file_bytes);
    fmt::print(
        "  contents:   {} meshes, {} primitives, {} nodes, {} scenes, {} materials, {} cameras, "
        "{} lights\n",
        s.meshes, s.primitives, s.nodes, s.scenes, s.materials, s.cameras, s.lights);
    fmt::print("  vertices:   {}\n", s.vertices);
    fmt::print("  triangles:  {}\n", s.triangles);
    fmt::print("  indices:    {}\n", s.index_type);
    fmt::print("  normals:    {}\n", s.has_normals ? "yes" : "no");
    fmt::print("  phong:      {}\n", s.has_phong_material ? "yes (subdivkit extras)" : "no");
    fmt::print("  bounds:     min ({:.6g}, {:.6g}, {:.6g}), max ({:.6g}, {:.6g}, {:.6g})\n",
               s.min[0], s.min[1], s.min[2], s.max[0], s.max[1], s.max[2]);
    fmt::print("  extensions: used {}; required {}\n", join(s.extensions_used),
               join(s.extensions_required));
    fmt::print("  drawn:      {} primitive(s)\n", s.drawn.size());
    for (const auto& r : s.drawn) {
        if (r.read)
            fmt::print("    {}: {}, {} triangles; read {}; ignored {}\n", where(r), r.mode,
                       r.triangles, join(r.attributes), join(r.ignored));
        else fmt::print("    {}: {}, skipped (no triangles)\n", where(r), r.mode);
    }
    fmt::print("  warnings:   {}\n", s.warnings.size());
    for (const auto& w : s.warnings) fmt::print("    {}: {}\n", w.code, w.message);
}

}  // namespace

void add_info_command(CLI::App& app) {
    auto args = std::make_shared<InfoArgs>();
    auto* cmd = app.add_subcommand("info", "Describe a glTF (.gltf) or GLB (.glb) file");
    cmd->add_option("file", args->file, "The file to describe")->required();
    cmd->add_flag("--json", args->json, "Print the summary and the warnings as one JSON document");
    add_gltf_input_options(cmd, args->input);
    cmd->callback([args] { run_info(*args); });
}

}  // namespace subdivkit::cli
