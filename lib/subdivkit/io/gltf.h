#pragma once

#include "subdivkit/core/buffers.h"
#include "subdivkit/scene/scene.h"

#include <OpenMesh/Core/Geometry/VectorT.hh>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace subdivkit::io {

struct GltfWriteOptions {
    /// The lecture's Phong material, written as a glTF material (mapping: gltf_material.h)
    /// with the Phong values kept in `extras`. No material
    /// when empty.
    std::optional<scene::Material> material = scene::Material{};
    /// How `material.shininess` is read (the scene's specular model): sets the glTF roughness
    /// (io::phong_to_pbr). `reflect` is the default scene's (phong shading).
    scene::SpecularModel specular_model = scene::SpecularModel::reflect;
    /// For `.gltf` only: embed the buffer as a data URI instead of a sidecar `<stem>.bin`.
    bool embed_buffers = false;
    /// Instead of `material`: a white KHR_materials_unlit material, so that viewers show the
    /// mesh's COLOR_0 (`mesh.attributes`) as it is (baked lighting).
    bool unlit = false;
};

/// Writes `mesh` as glTF 2.0: `.glb` (binary) or `.gltf` (JSON), chosen by the extension
/// (case-insensitive). A `.gltf` gets a sidecar `<stem>.bin` unless `opts.embed_buffers`.
///
/// POSITION and NORMAL (if present) are float32 with min/max, the mesh's TEXCOORD_n and COLOR_n
/// (`mesh.attributes`, the one place for them) float32 as they are, with min/max; indices are
/// uint16 when every
/// index fits, else uint32. `asset.generator` names subdivkit and its version. The file (and
/// any sidecar) is written to a temporary name in the same folder and renamed into place, so
/// an existing file is replaced whole or not at all.
/// \throw core::InvalidInput for an empty mesh, an unknown extension, an index out of range, a
///        non-finite position, a normal that is not unit length (glTF requires unit normals;
///        tolerance 1e-4), a material colour outside [0, 1] or negative shininess, an
///        attribute that is not TEXCOORD_n (2 values) or COLOR_n (3 or 4), of the wrong
///        length, given twice or not finite;
///        core::IOError naming the path when writing fails (nothing is then left behind).
void write_gltf(const std::filesystem::path& path, const core::MeshBuffers& mesh,
                const GltfWriteOptions& opts = {});

/// A mesh as a producer of ranges instead of arrays, for write_gltf to stream: a writer that
/// never holds the whole mesh (sphere::DirectLastLevel is one).
struct MeshSource {
    std::uint64_t vertices = 0, triangles = 0;
    bool normals = false;
    /// Triangle ranges begin and end on multiples of this (and `triangles` is one).
    std::uint64_t triangle_step = 1;
    /// Positions (and normals, with `normals`) of vertices [begin, end): 3·(end − begin)
    /// floats at each pointer. Called from several threads at once with `threads` > 1.
    std::function<void(std::uint64_t begin, std::uint64_t end, float* positions, float* normals)>
        fill_vertices;
    /// The index triples of triangles [begin, end): 3·(end − begin) uint32, each below
    /// `vertices`, and the last vertex used by some triangle (the index type is chosen from
    /// it before the triangles are made); the writer checks both.
    std::function<void(std::uint64_t begin, std::uint64_t end, std::uint32_t* indices)>
        fill_triangles;
    /// Bytes of each section made and written at a time: small enough to stay in the cache
    /// between being made and being copied into the file.
    std::size_t chunk_bytes = std::size_t(1) << 20;
};

/// The file write_gltf(path, buffers, opts) writes for the mesh `source` makes, byte for byte
/// (POSITION, NORMAL, indices; no other attributes), made and written chunk by chunk into
/// reused buffers, so the mesh is never held whole: the vertices and the triangles are made
/// once each. The data goes to its final offsets first, its bounds and checks gathered on the
/// way; then the JSON, whose length does not depend on the bounds (a GLB's JSON chunk is
/// padded with spaces to the length it would have with the widest numbers). `.glb`, or
/// `.gltf` with its sidecar `.bin`; with `opts.embed_buffers` the mesh is gathered into
/// buffers and written by write_gltf. With `threads` > 1, two threads each make and write
/// their own chunks (at their offsets, so the bytes are the same).
/// \throw what write_gltf throws for the same mesh (and what the fill functions throw), the
///        same message for the same first offender; core::IOError naming the path when
///        writing fails mid-way. Whatever fails, nothing is left behind: the temporary file is
///        removed and an existing file at `path` is untouched.
void write_gltf(const std::filesystem::path& path, const MeshSource& source,
                const GltfWriteOptions& opts = {}, int threads = 1);

/// Throws what write_gltf throws for `path` itself (an extension other than .glb/.gltf, no
/// file name), writing nothing: for commands that check a request before working on it.
void check_gltf_path(const std::filesystem::path& path);

/// How read_gltf_mesh reads a file.
struct GltfReadOptions {
    /// Every warning is an error: the read throws core::IOError naming the first one.
    bool strict = false;
    /// The scene to read; empty: the file's default scene (scene 0 when none is named).
    std::optional<std::size_t> scene;
};

/// Something a file gets wrong that the reader can still read (or repair), or a part of the
/// file it leaves out. `message` names the object (e.g. "accessors[1] (meshes[0].primitives[0]
/// NORMAL)") and the figures; it does not name the file.
struct GltfWarning {
    /// NORMAL_NOT_UNIT (renormalised on read), POSITION_WITHOUT_BOUNDS, MIN_MISMATCH,
    /// MAX_MISMATCH, PRIMITIVE_SKIPPED (points or lines), SKIN_NOT_APPLIED, NORMALS_DROPPED
    /// (some primitives have none), ATTRIBUTE_DROPPED (a TEXCOORD_n or COLOR_n some have).
    std::string code;
    std::string message;
};

/// What the reader did with one primitive drawn by the scene (one entry per node that draws
/// it; `node` is empty for the meshes of a file without scenes).
struct GltfPrimitiveReport {
    std::optional<std::size_t> node;
    std::size_t mesh = 0, primitive = 0;
    std::string mode;                     // "triangles", "triangle strip", "lines", …
    bool read = false;                    // false: skipped (no triangles in it)
    std::size_t triangles = 0;            // read ones: the next `triangles` of the merged mesh
    int material = -1;                    // the primitive's material index (-1: none)
    std::vector<std::string> attributes;  // the attributes read, e.g. "POSITION", "NORMAL"
    std::vector<std::string> ignored;     // attributes, targets, skins, extensions not used
};

/// A glTF file's triangles merged into one mesh, and the Phong material we wrote, if any.
struct GltfMesh {
    core::MeshBuffers buffers;
    /// From `extras.phong` of the first triangle primitive's material that has a material;
    /// empty when that material has no (complete) Phong extras.
    std::optional<scene::Material> material;
    /// In the order met; each defect once per accessor.
    std::vector<GltfWarning> warnings;
    std::vector<GltfPrimitiveReport> primitives;
};

/// Reads every triangle primitive of the meshes reachable from the chosen scene (see
/// GltfReadOptions; all meshes untransformed when there is no scene), with node transforms
/// applied to positions and the normal matrix to normals (renormalized).
/// Accepts `.glb` and `.gltf` (told apart by content), indexed or not, uint8/16/32 indices,
/// float32 POSITION and NORMAL (or quantized), and keeps TEXCOORD_n (float32, normalized
/// uint8/uint16, quantized integers) and COLOR_n (vec3/vec4 of float32 or normalized
/// uint8/uint16) converted to float32 in `buffers.attributes`, in the file's name order; a
/// TEXCOORD_n or COLOR_n that not every primitive has is dropped with a warning. The file is checked against the glTF 2.0 structure before
/// tinygltf parses it (see gltf_validate.cpp).
/// What the file gets wrong but can be read is a warning (GltfWarning): normals that are not
/// unit length (|n| − 1 beyond the Khronos validator's 0.00674; renormalised), POSITION without
/// min/max, min/max that differ from the data. Points and lines are skipped with a warning.
/// \throw core::IOError naming the file and the problem: missing or unparsable file, no
///        triangles, an attribute of another type, a non-finite coordinate, an index out of
///        range, a reference to a missing object, a node cycle, a singular transform, a zero
///        normal; with `opts.strict`, any warning.
/// \throw core::InvalidInput for an `opts.scene` the file does not have.
GltfMesh read_gltf_mesh(const std::filesystem::path& path, const GltfReadOptions& opts = {});

/// `read_gltf_mesh(path, opts).buffers`.
core::MeshBuffers read_gltf(const std::filesystem::path& path, const GltfReadOptions& opts = {});

/// What a glTF file holds, for `subdivkit info`.
struct GltfSummary {
    std::string generator, version;
    std::size_t meshes = 0, primitives = 0, nodes = 0, materials = 0, lights = 0, cameras = 0;
    std::size_t scenes = 0;
    std::size_t vertices = 0, triangles = 0;
    bool has_normals = false;
    bool has_phong_material = false;  // read_gltf_mesh finds our Phong extras
    std::string index_type;           // "uint16", "uint32", … or "none"
    OpenMesh::Vec3d min{0.0}, max{0.0};
    std::size_t file_bytes = 0;      // the .gltf or .glb itself
    std::size_t external_bytes = 0;  // buffers in other files (a .gltf's sidecar .bin)
    std::vector<std::string> extensions_used, extensions_required;
    std::vector<GltfWarning> warnings;       // as read_gltf_mesh gives them
    std::vector<GltfPrimitiveReport> drawn;  // as read_gltf_mesh gives them
};
/// Counts come from the file; vertices, triangles, normals, the bounding box, the warnings and
/// the primitive reports are those of `read_gltf_mesh(path, opts)`. A valid file without
/// triangles (only points or lines, or no meshes) gives zero vertices and triangles and a
/// zero box.
/// \throw core::IOError (core::InvalidInput) as read_gltf_mesh does, except for having no
///        triangles.
GltfSummary summarize_gltf(const std::filesystem::path& path, const GltfReadOptions& opts = {});

}  // namespace subdivkit::io
