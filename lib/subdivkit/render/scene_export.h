#pragma once
// A Part 2 scene written as one glTF file (SCENE_FORMAT.md objects, lights, camera), shared by
// the CLI (`subdivkit scene S.json -o S.glb`, `render --export-gltf`) and the Python module.
// `render S.glb` (io::read_gltf_scene) reads it back to the same image.

#include "subdivkit/core/buffers.h"
#include "subdivkit/scene/scene.h"

#include <filesystem>
#include <string>
#include <vector>

namespace subdivkit::render {

/// Assembles every object of `scene` as render_scene does (then `model`, the command-line mesh,
/// as one more object with the top-level material and model_matrix), each in the space of its
/// own placement, and writes them with io::write_gltf_scene: a node per object whose matrix is
/// the scene's model_matrix times the object's. Returns the notes of what glTF only
/// approximates (io::write_gltf_scene).
/// \throw core::InvalidInput for an invalid scene, nothing to export, an object that cannot
///        be assembled (its key path named) or written; core::IOError when writing fails
///        (nothing is then left behind).
std::vector<std::string> export_gltf(const std::filesystem::path& path, const scene::Scene& scene,
                                     const core::MeshBuffers* model = nullptr,
                                     bool embed_buffers = false);

}  // namespace subdivkit::render
