#pragma once
// The options every command that reads a glTF model shares (--strict, --scene-index), and the
// one way their warnings are printed.

#include "subdivkit/io/gltf.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace subdivkit::cli {

struct GltfInputArgs {
    bool strict = false;
    int scene_index = -1;  // -1: the file's default scene

    io::GltfReadOptions options() const;
};

/// Adds --strict and --scene-index to `cmd`.
void add_gltf_input_options(CLI::App* cmd, GltfInputArgs& args);

/// One line per warning on stderr: "subdivkit: warning: FILE: message".
void print_gltf_warnings(const std::string& file, const std::vector<io::GltfWarning>& warnings);

}  // namespace subdivkit::cli
