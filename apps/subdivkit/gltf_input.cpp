// --strict and --scene-index, and the glTF reader's warnings on stderr.

#include "gltf_input.h"

#include "subdivkit/core/error.h"

#include <fmt/core.h>

#include <cstdio>

namespace subdivkit::cli {

io::GltfReadOptions GltfInputArgs::options() const {
    io::GltfReadOptions o;
    o.strict = strict;
    if (scene_index < -1)
        core::fail<core::InvalidInput>("--scene-index ", scene_index, " is negative");
    if (scene_index >= 0) o.scene = static_cast<std::size_t>(scene_index);
    return o;
}

void add_gltf_input_options(CLI::App* cmd, GltfInputArgs& args) {
    cmd->add_flag("--strict", args.strict,
                  "Treat the glTF reader's warnings (non-unit normals, missing or wrong min/max, "
                  "skipped primitives, ...) as errors");
    cmd->add_option("--scene-index", args.scene_index,
                    "Read this scene of the glTF file instead of its default scene");
}

void print_gltf_warnings(const std::string& file, const std::vector<io::GltfWarning>& warnings) {
    for (const auto& w : warnings)
        fmt::print(stderr, "subdivkit: warning: {}: {}\n", file, w.message);
}

}  // namespace subdivkit::cli
