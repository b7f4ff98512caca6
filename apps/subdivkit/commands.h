#pragma once
// Each subcommand registers itself on the top-level CLI11 app; main.cpp calls these in order.
// A command's callback throws on failure; main turns any exception into one line on stderr
// and a non-zero exit.

#include "subdivkit/core/buffers.h"
#include "subdivkit/scene/scene.h"

#include <CLI/CLI.hpp>

#include <string>

namespace subdivkit::cli {

void add_sphere_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_sheet_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_subdivide_command(CLI::App& app);
void add_stress_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_radiosity_command(CLI::App& app);
void add_scene_command(CLI::App& app);

/// Writes `s` (and `model` as one more object) as one glTF file (render::export_gltf) and
/// prints what was written and what glTF only approximates; shared by `scene` and
/// `render --export-gltf`.
void export_scene_gltf(const std::string& out, const scene::Scene& s,
                       const core::MeshBuffers* model, bool embed);

}  // namespace subdivkit::cli
