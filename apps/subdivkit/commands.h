#pragma once
// Each subcommand registers itself on the top-level CLI11 app; main.cpp calls these in order.
// A command's callback throws on failure; main turns any exception into one line on stderr
// and a non-zero exit.

#include <CLI/CLI.hpp>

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

}  // namespace subdivkit::cli
