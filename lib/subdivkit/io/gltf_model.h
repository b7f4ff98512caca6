#pragma once
// Private to the io module: the tinygltf side of glTF reading and writing. This is the only
// file of the toolkit that includes tiny_gltf.h; the io sources include it, nothing else does
// (the public headers gltf.h and gltf_scene.h speak in core and scene types only).
//
//   gltf_write.cpp     write_gltf: buffers laid out, serialized, renamed into place
//   gltf_validate.cpp  load_model: the file checked against glTF 2.0, then parsed by tinygltf
//   gltf_read.cpp      read_model and walk_default_scene: triangles, node transforms, summary
//   gltf_material.cpp  the Phong <-> PBR material mapping, both directions
//   gltf_scene.cpp     lights, camera and material as a render scene

#include "subdivkit/io/gltf.h"
#include "subdivkit/scene/scene.h"

#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>

#include <tiny_gltf.h>

namespace subdivkit::io::detail {

/// A parsed file and the size of the .gltf or .glb itself.
struct LoadedModel {
    tinygltf::Model model;
    std::size_t file_bytes = 0;
};

/// Reads `path` (GLB or JSON glTF, told apart by content), checks its container, JSON and every
/// reference and stated size against the glTF 2.0 specification, and only then lets tinygltf
/// parse it (images are not decoded). Files requiring a geometry-compression extension are
/// refused. Errors start with `who` and name the file.
/// \throw core::IOError naming the file and the problem.
LoadedModel load_model(const std::filesystem::path& path, const char* who);

/// Column-major 4x4, as glTF stores it.
using Mat4 = std::array<double, 16>;

constexpr Mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 multiply(const Mat4& a, const Mat4& b);

/// A node's matrix, or T·R·S from its translation, rotation (normalized) and scale.
/// \throw core::IOError for a matrix that is not 16 numbers, a TRS part of the wrong size or
///        a zero quaternion.
Mat4 local_matrix(const tinygltf::Node& node, const std::filesystem::path& path,
                  std::size_t index, const char* who);

/// Calls `visit(index, node, world)` for every node reachable from the default scene (scene 0
/// when none is named), parents before children, `world` the product of the local matrices
/// from the root. Returns false, visiting nothing, when the file has no scene.
/// \throw core::IOError for a missing default scene, a missing node or a node cycle.
/// `scene` picks another scene than the default.
/// \throw core::InvalidInput for a `scene` the file does not have.
bool walk_default_scene(
    const tinygltf::Model& model, const std::filesystem::path& path, const char* who,
    const std::function<void(std::size_t, const tinygltf::Node&, const Mat4&)>& visit,
    std::optional<std::size_t> scene = std::nullopt);

/// The triangles of the default scene (every mesh untransformed when there is no scene), as
/// read_gltf_mesh documents; `require_triangles`: a file without any is an error (read_gltf)
/// or just empty (summaries).
GltfMesh read_model(const tinygltf::Model& model, const std::filesystem::path& path,
                    bool require_triangles, const GltfReadOptions& opts = {});

/// The glTF material write_gltf stores for `m`: PBR fields for every viewer, the Phong values
/// themselves in extras.phong (mapping in gltf_material.cpp).
tinygltf::Material to_gltf_material(const scene::Material& m);

/// Our Phong values from extras.phong; empty unless all five are there and well-formed.
std::optional<scene::Material> phong_from_extras(const tinygltf::Material& mat);

/// The inverse of to_gltf_material's PBR fields, for files that have no Phong extras: what
/// the PBR material sets replaces `base`'s values (see read_gltf_scene).
scene::Material phong_from_pbr(const tinygltf::Material& mat, const scene::Material& base);

}  // namespace subdivkit::io::detail
