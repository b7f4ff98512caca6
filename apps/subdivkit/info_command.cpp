// subdivkit info: what a glTF/GLB file holds, as read back by the io module.

#include "commands.h"

#include "subdivkit/io/gltf.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <memory>
#include <string>

namespace subdivkit::cli {

namespace {

void run_info(const std::string& file) {
    const auto s = io::summarize_gltf(file);
    fmt::print("{}\n", file);
    fmt::print("  generator:  {}\n", s.generator.empty() ? "(none)" : s.generator);
    fmt::print("  version:    {}\n", s.version);
    if (s.external_bytes > 0)
        fmt::print("  file size:  {} bytes (+ {} bytes of external buffers)\n", s.file_bytes,
                   s.external_bytes);
    else
        fmt::print("  file size:  {} bytes\n", s.file_bytes);
    fmt::print("  contents:   {} meshes, {} primitives, {} nodes, {} materials, {} cameras, "
               "{} lights\n",
               s.meshes, s.primitives, s.nodes, s.materials, s.cameras, s.lights);
    fmt::print("  vertices:   {}\n", s.vertices);
    fmt::print("  triangles:  {}\n", s.triangles);
    fmt::print("  indices:    {}\n", s.index_type);
    fmt::print("  normals:    {}\n", s.has_normals ? "yes" : "no");
    fmt::print("  phong:      {}\n", s.has_phong_material ? "yes (subdivkit extras)" : "no");
    fmt::print("  bounds:     min ({:.6g}, {:.6g}, {:.6g}), max ({:.6g}, {:.6g}, {:.6g})\n",
               s.min[0], s.min[1], s.min[2], s.max[0], s.max[1], s.max[2]);
}

}  // namespace

void add_info_command(CLI::App& app) {
    auto file = std::make_shared<std::string>();
    auto* cmd = app.add_subcommand("info", "Describe a glTF (.gltf) or GLB (.glb) file");
    cmd->add_option("file", *file, "The file to describe")->required();
    cmd->callback([file] { run_info(*file); });
}

}  // namespace subdivkit::cli
