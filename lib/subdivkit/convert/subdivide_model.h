#pragma once
// A glTF model refined by one of the generic operators: the one implementation behind the CLI's
// `subdivide` and Python's subdivkit.subdivide_model, so that the same request gives the same
// bytes from both.

#include "subdivkit/core/buffers.h"
#include "subdivkit/io/gltf.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace subdivkit::convert {

/// What to do, as the CLI's options spell it.
struct SubdivideRequest {
    std::filesystem::path input, output;
    std::string scheme = "midpoint";  // midpoint, centroid, incenter or sqrt3
    int levels = 1;
    std::string project = "none";  // none, sphere or sphere:CX,CY,CZ,R
    /// uniform, area, angle, max (fresh vertex normals on the welded surface), keep (the
    /// file's normals per corner, interpolated like the UVs: hard edges stay hard) or none.
    std::string normals = "angle";
    io::GltfReadOptions read;
};

/// What was done, for the one-line summary.
struct SubdivideReport {
    std::vector<io::GltfWarning> warnings;  // the reader's
    std::size_t file_vertices = 0, file_triangles = 0;
    std::size_t welded_vertices = 0, merged = 0;  // vertices of equal position merged
    std::size_t out_vertices = 0, out_triangles = 0;
    std::size_t boundary_edges = 0;       // of the welded, refined surface
    std::vector<std::string> attributes;  // the corner attributes carried
    double read_ms = 0, subdivide_ms = 0, normals_ms = 0, write_ms = 0;
};

/// Output triangles above this are refused before anything is allocated.
inline constexpr std::uint64_t kMaxTriangles = std::uint64_t{1} << 26;

/// Checks the request (scheme, levels ≥ 0, projection, normals, output path) before reading,
/// reads `input` (its warnings in the report), welds vertices of equal position (the
/// operators must see one connected surface, so a closed model stays closed), carries UVs,
/// colours and (with normals "keep") normals per corner through `levels` steps of `scheme`,
/// optionally projects new vertices on a sphere, and writes `output` (through a temporary
/// file: whole or not at all) with the first drawn primitive's material as `render` maps it
/// (Phong extras, else from PBR).
/// \throw core::InvalidInput for a bad request or a result above kMaxTriangles;
///        core::IOError (InvalidInput, TopologyError) as read_gltf_mesh, the kernels and
///        write_gltf throw them. Nothing is written then.
SubdivideReport subdivide_model(const SubdivideRequest& request);

/// The triangles with vertices of equal position merged (glTF splits a vertex wherever its
/// normal or UV changes), vertices no triangle uses left out: the result's `indices[i]` is the
/// merged vertex of `in.indices[i]`. Normals and attributes are not kept; `merged` counts the
/// vertices merged away.
core::MeshBuffers weld_positions(const core::MeshBuffers& in, std::size_t& merged);

}  // namespace subdivkit::convert
