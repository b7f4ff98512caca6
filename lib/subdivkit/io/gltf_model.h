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
#include "subdivkit/io/gltf_material.h"
#include "subdivkit/scene/scene.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <list>
#include <optional>
#include <ostream>
#include <vector>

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

// The binary buffer as pieces laid end to end, each starting on a 4-byte boundary. The pieces
// point into the caller's arrays, so the data is written to the file without being copied
// (only narrowed indices get an array of their own).
struct BinaryLayout {
    struct Piece {
        const void* data;
        std::size_t bytes;
    };
    std::vector<Piece> pieces;
    std::list<std::vector<std::uint16_t>> narrow_indices;  // one per mesh; a list never moves them
    std::size_t size = 0;                                  // a multiple of 4

    std::size_t add(const void* data, std::size_t bytes) {
        const std::size_t offset = size;
        pieces.push_back({data, bytes});
        size = (size + bytes + 3) / 4 * 4;
        return offset;
    }

    void write(std::ostream& out) const {
        static constexpr char zeros[4] = {};
        for (const auto& p : pieces) {
            out.write(static_cast<const char*>(p.data), static_cast<std::streamsize>(p.bytes));
            out.write(zeros, static_cast<std::streamsize>((4 - p.bytes % 4) % 4));
        }
    }

    std::vector<unsigned char> joined() const {
        std::vector<unsigned char> out(size, 0);
        std::size_t at = 0;
        for (const auto& p : pieces) {
            std::memcpy(out.data() + at, p.data, p.bytes);
            at = (at + p.bytes + 3) / 4 * 4;
        }
        return out;
    }
};

/// The writer's checks of a mesh (see write_gltf). Returns the largest index, which
/// add_primitive needs to choose the index type (so the indices are read once, not twice).
/// \throw core::InvalidInput naming `path`.
std::uint32_t check_writable(const core::MeshBuffers& mesh, const std::filesystem::path& path);
/// \throw core::InvalidInput for an extension other than .glb/.gltf or no file name.
void check_path(const std::filesystem::path& path);

/// asset (version, generator) and one empty buffer, which `add_primitive`'s views use.
tinygltf::Model empty_model();

/// POSITION, NORMAL (if any) and indices of `mesh` as accessors over `layout`, in a triangle
/// primitive (no material). `largest_index`: what check_writable(mesh) returned.
tinygltf::Primitive add_primitive(tinygltf::Model& model, BinaryLayout& layout,
                                  const core::MeshBuffers& mesh, std::uint32_t largest_index);

/// Writes `model` with buffer 0 holding `layout`: GLB or JSON by the extension, a sidecar or
/// embedded buffer for .gltf, through temporary files renamed into place.
/// \throw core::IOError naming `path`; nothing is left behind.
void write_model(const std::filesystem::path& path, tinygltf::Model& model,
                 const BinaryLayout& layout, bool embed_buffers);

/// Column-major 4x4, as glTF stores it.
using Mat4 = std::array<double, 16>;

constexpr Mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 multiply(const Mat4& a, const Mat4& b);

/// A node's matrix, or T·R·S from its translation, rotation (normalized) and scale.
/// \throw core::IOError for a matrix that is not 16 numbers, a TRS part of the wrong size or
///        a zero quaternion.
Mat4 local_matrix(const tinygltf::Node& node, const std::filesystem::path& path, std::size_t index,
                  const char* who);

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

/// The triangles of mesh `mesh_index` as they are (no node transform), read as read_model reads
/// every primitive, and the material of its first primitive that has one (-1: none).
/// \throw core::IOError as read_model does.
GltfMesh read_mesh_untransformed(const tinygltf::Model& model, const std::filesystem::path& path,
                                 std::size_t mesh_index, int& material);

/// The glTF material for `m` (mapping in gltf_material.cpp: io::phong_to_pbr under `model`),
/// KHR_materials_specular and KHR_materials_ior set, the Phong values themselves in
/// extras.phong, and `back` (doubleSided set) in extras.phong_back.
tinygltf::Material to_gltf_material(const scene::Material& m, scene::SpecularModel model,
                                    const std::optional<scene::Material>& back = std::nullopt);

/// Our Phong values from extras.phong; empty unless ka, kd, ks, shininess and ke are there and
/// well-formed (kr is optional: files written before scene export lack it).
std::optional<scene::Material> phong_from_extras(const tinygltf::Material& mat);
/// The back material from extras.phong_back, the same way.
std::optional<scene::Material> phong_back_from_extras(const tinygltf::Material& mat);

/// The fields io::pbr_to_phong needs, glTF's defaults where the file leaves them out.
PbrMaterial pbr_from_gltf(const tinygltf::Material& mat);

/// io::pbr_to_phong(pbr_from_gltf(mat), model, base): for files that have no Phong extras.
scene::Material phong_from_pbr(const tinygltf::Material& mat, scene::SpecularModel model,
                               const scene::Material& base);

}  // namespace subdivkit::io::detail
