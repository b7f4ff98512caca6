#pragma once

#include "subdivkit/core/buffers.h"
#include "subdivkit/scene/scene.h"

#include <OpenMesh/Core/Geometry/VectorT.hh>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace subdivkit::io {

struct GltfWriteOptions {
    /// The lecture's Phong material, written as a glTF material (mapping documented in
    /// gltf_material.cpp and the README) with the Phong values kept in `extras`. No material
    /// when empty.
    std::optional<scene::Material> material = scene::Material{};
    /// For `.gltf` only: embed the buffer as a data URI instead of a sidecar `<stem>.bin`.
    bool embed_buffers = false;
};

/// The glTF roughness written for a Phong/Blinn-Phong `shininess` n: (2 / (n + 2))^(1/4),
/// i.e. the square root of Walter et al.'s Beckmann width sqrt(2 / (n + 2)), since glTF's
/// BRDF uses alpha = roughness^2. See gltf_material.cpp for the whole material mapping.
double phong_roughness(double shininess);

/// Writes `mesh` as glTF 2.0: `.glb` (binary) or `.gltf` (JSON), chosen by the extension
/// (case-insensitive). A `.gltf` gets a sidecar `<stem>.bin` unless `opts.embed_buffers`.
///
/// POSITION and NORMAL (if present) are float32 with min/max; indices are uint16 when every
/// index fits, else uint32. `asset.generator` names subdivkit and its version. The file (and
/// any sidecar) is written to a temporary name in the same folder and renamed into place, so
/// an existing file is replaced whole or not at all.
/// \throw core::InvalidInput for an empty mesh, an unknown extension, an index out of range, a
///        non-finite position, a normal that is not unit length (glTF requires unit normals;
///        tolerance 1e-4), or a material colour outside [0, 1] or negative shininess;
///        core::IOError naming the path when writing fails (nothing is then left behind).
void write_gltf(const std::filesystem::path& path, const core::MeshBuffers& mesh,
                const GltfWriteOptions& opts = {});

/// A glTF file's triangles merged into one mesh, and the Phong material we wrote, if any.
struct GltfMesh {
    core::MeshBuffers buffers;
    /// From `extras.phong` of the first triangle primitive's material that has a material;
    /// empty when that material has no (complete) Phong extras.
    std::optional<scene::Material> material;
};

/// Reads every triangle primitive (mode 4 or absent) of the meshes reachable from the default
/// scene (scene 0 when none is named; all meshes untransformed when there is no scene), with
/// node transforms applied to positions and the normal matrix to normals (renormalized).
/// Accepts `.glb` and `.gltf` (told apart by content), indexed or not, uint8/16/32 indices,
/// float32 POSITION and NORMAL; points and lines are skipped. The file is checked against the
/// glTF 2.0 structure before tinygltf parses it (see gltf_validate.cpp).
/// \throw core::IOError naming the file and the problem: missing or unparsable file, no
///        triangles, triangle strips or fans, an attribute of another type, a non-finite
///        coordinate, an index out of range, a reference to a missing object, a node cycle, a
///        singular transform, normals on some primitives only.
GltfMesh read_gltf_mesh(const std::filesystem::path& path);

/// `read_gltf_mesh(path).buffers`.
core::MeshBuffers read_gltf(const std::filesystem::path& path);

/// What a glTF file holds, for `subdivkit info`.
struct GltfSummary {
    std::string generator, version;
    std::size_t meshes = 0, primitives = 0, nodes = 0, materials = 0, lights = 0, cameras = 0;
    std::size_t vertices = 0, triangles = 0;
    bool has_normals = false;
    bool has_phong_material = false;  // read_gltf_mesh finds our Phong extras
    std::string index_type;  // "uint16", "uint32", … or "none"
    OpenMesh::Vec3d min{0.0}, max{0.0};
    std::size_t file_bytes = 0;      // the .gltf or .glb itself
    std::size_t external_bytes = 0;  // buffers in other files (a .gltf's sidecar .bin)
};
/// Counts come from the file; vertices, triangles, normals and the bounding box are those of
/// `read_gltf_mesh` (default scene, transforms applied). A valid file without triangles (only
/// points or lines, or no meshes) gives zero vertices and triangles and a zero box.
/// \throw core::IOError as read_gltf_mesh does, except for having no triangles.
GltfSummary summarize_gltf(const std::filesystem::path& path);

}  // namespace subdivkit::io
