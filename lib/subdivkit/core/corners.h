#pragma once
// Attributes per corner: UVs, colours and normals as each face sees its vertices. A model's
// vertex is split wherever such an attribute changes (a seam); the operators must see the
// welded surface (one vertex per position, so a closed model stays closed) while the
// attributes keep their seams. The home of such values is the halfedge: halfedge h holds the
// value at its target vertex inside its face (OpenMesh's convention for halfedge texcoords
// and normals), so a vertex has as many values as faces around it and a seam is just two
// neighbouring halfedges that disagree.
//
// The split kernels (subdiv/split.h, subdiv/sqrt3.h) carry these properties by each scheme's
// own vertex rule; this file moves them in from and out to flat buffers.

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/core/mesh.h"

#include <OpenMesh/Core/Utils/Property.hh>

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace subdivkit::core {

/// One attribute per corner: `channels.size()` float halfedge properties (2 for a UV, 3 or 4
/// for a colour, 3 for a normal). Halfedges without a face hold unspecified values.
struct CornerAttribute {
    std::string name;  // as glTF names it: "TEXCOORD_0", "COLOR_0", "NORMAL"
    std::vector<OpenMesh::HPropHandleT<float>> channels;
};
using CornerAttributes = std::vector<CornerAttribute>;

/// The halfedge of face `f` that ends at its corner `v` (the one holding v's values in f).
/// \throw InvalidInput when `v` is not a corner of `f`.
template <OpenMeshMesh Mesh>
typename Mesh::HalfedgeHandle corner_halfedge(const Mesh& mesh, typename Mesh::FaceHandle f,
                                              typename Mesh::VertexHandle v) {
    for (auto h : mesh.fh_range(f))
        if (mesh.to_vertex_handle(h) == v) return h;
    fail<InvalidInput>("corner_halfedge: vertex ", v.idx(), " is not a corner of face ", f.idx());
}

/// Adds halfedge properties for `source`'s attributes (and its normals, as "NORMAL", when
/// `normals` and it has them) and fills them from `source`: `mesh` must be `source`'s
/// triangles over welded vertices, triangle t being face t and `welded[3t + k]` the mesh
/// vertex of `source.indices[3t + k]`.
/// \throw InvalidInput when the mesh's faces do not match `welded` or an attribute's length
///        does not match the vertex count.
template <OpenMeshMesh Mesh>
CornerAttributes add_corner_attributes(Mesh& mesh, const MeshBuffers& source,
                                       std::span<const std::uint32_t> welded, bool normals) {
    if (welded.size() != source.indices.size() || mesh.n_faces() != source.triangle_count())
        fail<InvalidInput>("add_corner_attributes: ", mesh.n_faces(), " faces for ",
                           source.triangle_count(), " triangles");
    struct Source {
        const float* values;
        std::size_t width;
    };
    std::vector<Source> sources;
    CornerAttributes out;
    const auto add = [&](const std::string& name, const std::vector<float>& values,
                         std::size_t width) {
        if (width == 0 || values.size() != width * source.vertex_count())
            fail<InvalidInput>("add_corner_attributes: ", name, " has ", values.size(),
                               " values for ", source.vertex_count(), " vertices of width ", width);
        CornerAttribute a{name, std::vector<OpenMesh::HPropHandleT<float>>(width)};
        for (auto& ph : a.channels) mesh.add_property(ph);
        out.push_back(std::move(a));
        sources.push_back({values.data(), width});
    };
    if (normals && source.has_normals()) add("NORMAL", source.normals, 3);
    for (const auto& a : source.attributes) add(a.name, a.values, a.width);
    for (auto f : mesh.faces()) {
        const std::size_t t = static_cast<std::size_t>(f.idx());
        for (auto h : mesh.fh_range(f)) {
            const auto v = static_cast<std::uint32_t>(mesh.to_vertex_handle(h).idx());
            std::size_t k = 0;
            while (k < 3 && welded[3 * t + k] != v) ++k;
            if (k == 3)
                fail<InvalidInput>("add_corner_attributes: face ", t,
                                   " does not match its triangle");
            const std::size_t sv = source.indices[3 * t + k];
            for (std::size_t a = 0; a < out.size(); ++a)
                for (std::size_t c = 0; c < sources[a].width; ++c)
                    mesh.property(out[a].channels[c],
                                  h) = sources[a].values[sv * sources[a].width + c];
        }
    }
    return out;
}

/// Flat buffers with one buffer vertex per distinct (mesh vertex, corner values) pair, in the
/// order faces first use them, and the faces in mesh order: the seams come back as split
/// vertices, and nowhere else. A corner attribute "NORMAL" becomes the normals (renormalised,
/// as interpolated unit vectors are shorter); otherwise `vertex_normals` (indexed by mesh
/// vertex; optional) are copied. Values are compared bit for bit.
/// \throw TopologyError for a face that is not a triangle; InvalidInput for a normal of
///        length zero or `vertex_normals` of the wrong length.
template <OpenMeshMesh Mesh>
MeshBuffers to_corner_buffers(const Mesh& mesh, const CornerAttributes& corners,
                              std::span<const OpenMesh::Vec3d> vertex_normals = {}) {
    if (!vertex_normals.empty() && vertex_normals.size() != mesh.n_vertices())
        fail<InvalidInput>("to_corner_buffers: ", vertex_normals.size(), " normals for ",
                           mesh.n_vertices(), " vertices");
    MeshBuffers out;
    int normal_attribute = -1;
    for (std::size_t a = 0; a < corners.size(); ++a) {
        if (corners[a].name == "NORMAL") {
            normal_attribute = static_cast<int>(a);
            continue;
        }
        out.attributes.push_back({corners[a].name, corners[a].channels.size(), {}});
    }
    std::size_t width = 0;
    for (const auto& a : corners) width += a.channels.size();
    std::vector<float> key(width), values;  // values: `width` per buffer vertex
    std::vector<std::vector<std::uint32_t>> at_vertex(mesh.n_vertices());
    out.indices.reserve(3 * mesh.n_faces());
    for_each_triangle(mesh, "to_corner_buffers", [&](auto f, const auto& vs) {
        for (int k = 0; k < 3; ++k) {
            const auto h = corner_halfedge(mesh, f, vs[k]);
            std::size_t i = 0;
            for (const auto& a : corners)
                for (auto ph : a.channels) key[i++] = mesh.property(ph, h);
            auto& seen = at_vertex[static_cast<std::size_t>(vs[k].idx())];
            std::uint32_t id = 0;
            bool found = false;
            for (auto s : seen) {
                bool same = true;
                for (std::size_t c = 0; c < width && same; ++c)
                    same = std::bit_cast<std::uint32_t>(values[s * width + c]) ==
                           std::bit_cast<std::uint32_t>(key[c]);
                if (same) {
                    id = s;
                    found = true;
                    break;
                }
            }
            if (!found) {
                id = static_cast<std::uint32_t>(out.vertex_count());
                seen.push_back(id);
                values.insert(values.end(), key.begin(), key.end());
                const auto& p = mesh.point(vs[k]);
                for (int c = 0; c < 3; ++c) out.positions.push_back(static_cast<float>(p[c]));
                if (normal_attribute < 0 && !vertex_normals.empty())
                    for (int c = 0; c < 3; ++c)
                        out.normals.push_back(static_cast<float>(vertex_normals[vs[k].idx()][c]));
            }
            out.indices.push_back(id);
        }
    });
    // Scatter the per-vertex values into the attributes (and normals).
    const std::size_t nv = out.vertex_count();
    std::size_t offset = 0, next = 0;
    for (std::size_t a = 0; a < corners.size(); ++a) {
        const std::size_t w = corners[a].channels.size();
        std::vector<float>& dst = static_cast<int>(a) == normal_attribute
                                      ? out.normals
                                      : out.attributes[next].values;
        dst.resize(nv * w);
        for (std::size_t v = 0; v < nv; ++v)
            for (std::size_t c = 0; c < w; ++c) dst[v * w + c] = values[v * width + offset + c];
        if (static_cast<int>(a) == normal_attribute) {
            for (std::size_t v = 0; v < nv; ++v) {
                float* n = &dst[3 * v];
                const double len = std::sqrt(double{n[0]} * n[0] + double{n[1]} * n[1] +
                                             double{n[2]} * n[2]);
                if (!(len > 0))
                    fail<InvalidInput>("to_corner_buffers: the normal of vertex ", v,
                                       " has length 0");
                for (int c = 0; c < 3; ++c) n[c] = static_cast<float>(n[c] / len);
            }
        } else {
            ++next;
        }
        offset += w;
    }
    return out;
}

}  // namespace subdivkit::core
