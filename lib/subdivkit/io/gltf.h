#pragma once

#include "subdivkit/core/buffers.h"

#include <OpenMesh/Core/Geometry/VectorT.hh>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace subdivkit::io {

/// The lecture's material model: ambient, diffuse, specular reflectivity, shininess, emission.
struct PhongMaterial {
    OpenMesh::Vec3d ka{0.1, 0.1, 0.1};
    OpenMesh::Vec3d kd{0.8, 0.8, 0.8};
    OpenMesh::Vec3d ks{0.5, 0.5, 0.5};
    double shininess = 32.0;
    OpenMesh::Vec3d ke{0.0, 0.0, 0.0};
};

struct GltfWriteOptions {
    /// Written as a glTF material (mapping documented in gltf.cpp and the README), with the
    /// Phong values kept in `extras`. No material when empty.
    std::optional<PhongMaterial> material = PhongMaterial{};
    /// For `.gltf` only: embed the buffer as a data URI instead of a sidecar `<stem>.bin`.
    bool embed_buffers = false;
};

/// Writes `mesh` as glTF 2.0: `.glb` (binary) or `.gltf` (JSON), chosen by the extension.
///
/// POSITION and NORMAL (if present) are float32 with min/max; indices are uint16 when every
/// index fits, else uint32. `asset.generator` names subdivkit and its version. The file (and
/// any sidecar) is written to a temporary name in the same folder and renamed into place, so
/// an existing file is replaced whole or not at all.
/// \throw core::InvalidInput for an empty mesh, an unknown extension or an index out of range;
///        core::IOError naming the path when writing fails.
void write_gltf(const std::filesystem::path& path, const core::MeshBuffers& mesh,
                const GltfWriteOptions& opts = {});

/// Reads the triangle primitives of a glTF/GLB file into one mesh (node transforms applied).
/// \throw core::IOError naming the file and the problem.
core::MeshBuffers read_gltf(const std::filesystem::path& path);

/// What a glTF file holds, for `subdivkit info`.
struct GltfSummary {
    std::string generator, version;
    std::size_t meshes = 0, primitives = 0, nodes = 0, materials = 0, lights = 0, cameras = 0;
    std::size_t vertices = 0, triangles = 0;
    bool has_normals = false;
    std::string index_type;  // "uint16", "uint32", … or "none"
    OpenMesh::Vec3d min{0.0}, max{0.0};
    std::size_t file_bytes = 0;
};
GltfSummary summarize_gltf(const std::filesystem::path& path);

}  // namespace subdivkit::io
