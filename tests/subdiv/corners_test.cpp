// Corner attributes (core/corners.h) through the split kernels and √3: a textured box whose
// six faces each have their own patch of the texture (every edge of the welded cube is a UV
// seam, as in Khronos' BoxTextured). Checked against properties the interpolation must have,
// not against its own output: every new corner's UV lies in the convex hull of its source
// face's UVs (no texel stretched across a seam), the signed UV area of each source face is
// kept (linear interpolation inside a face; √3's flips only re-triangulate quads), the welded
// surface stays closed, and the 1→4 face count is 4^N × the input's. The negative control
// interpolates one UV per welded vertex, which a box cannot have, and must break the hull.

#include "subdivkit/core/corners.h"
#include "subdivkit/core/buffers.h"
#include "subdivkit/core/topology.h"
#include "subdivkit/subdiv/sqrt3.h"
#include "subdivkit/subdiv/subdivide.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <vector>

using namespace subdivkit;

namespace {

/// A unit cube as glTF stores it: 24 vertices (4 per side), 12 triangles, counter-clockwise
/// from outside; side s maps its square to [s/6, (s+1)/6] × [0, 1] of the texture.
core::MeshBuffers textured_box() {
    core::MeshBuffers b;
    core::VertexAttribute uv{"TEXCOORD_0", 2, {}};
    // Each side: origin corner, two edge vectors (u × v points outwards).
    const int sides[6][9] = {{1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0, 0, 0, 1, 0, 1, 0},
                             {0, 1, 0, 0, 0, 1, 1, 0, 0}, {0, 0, 0, 1, 0, 0, 0, 0, 1},
                             {0, 0, 1, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 1, 0, 1, 0, 0}};
    for (int s = 0; s < 6; ++s) {
        const int* o = sides[s];
        const auto base = static_cast<std::uint32_t>(b.vertex_count());
        for (int c = 0; c < 4; ++c) {
            const int i = c & 1, j = c >> 1;
            for (int k = 0; k < 3; ++k)
                b.positions.push_back(static_cast<float>(o[k] + i * o[3 + k] + j * o[6 + k]));
            uv.values.push_back(static_cast<float>((s + 0.1 + 0.8 * i) / 6.0));
            uv.values.push_back(static_cast<float>(0.1 + 0.8 * j));
        }
        b.indices.insert(b.indices.end(), {base, base + 1, base + 3, base, base + 3, base + 2});
    }
    b.attributes.push_back(std::move(uv));
    return b;
}

/// The welded surface (one vertex per position) and its mesh vertex per buffer corner.
struct Welded {
    core::TriMesh mesh;
    std::vector<std::uint32_t> corner_vertex;
};

Welded weld(const core::MeshBuffers& b) {
    std::map<std::array<float, 3>, std::uint32_t> ids;
    std::vector<float> xyz;
    Welded w;
    for (auto v : b.indices) {
        const std::array<float, 3> p{b.positions[3 * v], b.positions[3 * v + 1],
                                     b.positions[3 * v + 2]};
        const auto [it, added] = ids.emplace(p, static_cast<std::uint32_t>(ids.size()));
        if (added) xyz.insert(xyz.end(), p.begin(), p.end());
        w.corner_vertex.push_back(it->second);
    }
    w.mesh = core::from_arrays<core::TriMesh>(std::span<const float>(xyz),
                                              std::span<const std::uint32_t>(w.corner_vertex));
    return w;
}

using UV = std::array<double, 2>;

std::array<UV, 3> face_uvs(const core::MeshBuffers& b, std::size_t t) {
    const auto& uv = b.attributes.at(0).values;
    std::array<UV, 3> out;
    for (int k = 0; k < 3; ++k) {
        const auto v = b.indices[3 * t + k];
        out[k] = {uv[2 * v], uv[2 * v + 1]};
    }
    return out;
}

double cross(const UV& a, const UV& b, const UV& c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/// Whether p lies in triangle t (either orientation), with a tolerance of float rounding.
bool in_hull(const UV& p, const std::array<UV, 3>& t) {
    constexpr double eps = 1e-6;
    const double area = cross(t[0], t[1], t[2]);
    const double s = area >= 0 ? 1.0 : -1.0;
    for (int k = 0; k < 3; ++k)
        if (s * cross(t[k], t[(k + 1) % 3], p) < -eps) return false;
    return true;
}

/// Output corners outside their source face's UV triangle (source of face i: i / `fan`).
std::size_t corners_outside(const core::MeshBuffers& in, const core::MeshBuffers& out,
                            std::size_t fan) {
    std::size_t bad = 0;
    for (std::size_t t = 0; t < out.triangle_count(); ++t) {
        const auto hull = face_uvs(in, t / fan);
        for (const auto& p : face_uvs(out, t)) bad += !in_hull(p, hull);
    }
    return bad;
}

double signed_uv_area(const core::MeshBuffers& b) {
    double sum = 0;
    for (std::size_t t = 0; t < b.triangle_count(); ++t) {
        const auto uv = face_uvs(b, t);
        sum += 0.5 * cross(uv[0], uv[1], uv[2]);
    }
    return sum;
}

std::size_t boundary_edges(const core::TriMesh& m) {
    std::size_t n = 0;
    for (auto e : m.edges()) n += m.is_boundary(e);
    return n;
}

/// Distinct UVs at each position of `b` (the seams).
std::map<std::array<float, 3>, std::set<std::array<float, 2>>> uvs_by_position(
    const core::MeshBuffers& b) {
    std::map<std::array<float, 3>, std::set<std::array<float, 2>>> out;
    const auto& uv = b.attributes.at(0).values;
    for (std::size_t v = 0; v < b.vertex_count(); ++v)
        out[{b.positions[3 * v], b.positions[3 * v + 1], b.positions[3 * v + 2]}].insert(
            {uv[2 * v], uv[2 * v + 1]});
    return out;
}

std::size_t power(std::size_t base, int n) {
    std::size_t p = 1;
    for (int i = 0; i < n; ++i) p *= base;
    return p;
}

}  // namespace

TEST(CornerAttributes, RoundTripThroughTheMeshKeepsTheSeams) {
    const auto box = textured_box();
    auto w = weld(box);
    ASSERT_EQ(w.mesh.n_vertices(), 8u);
    const auto corners = core::add_corner_attributes(w.mesh, box, w.corner_vertex, false);
    const auto back = core::to_corner_buffers(w.mesh, corners);
    EXPECT_EQ(back.vertex_count(), 24u);  // 8 positions × 3 UVs each: the seams came back
    EXPECT_EQ(back.triangle_count(), 12u);
    EXPECT_EQ(corners_outside(box, back, 1), 0u);
    EXPECT_DOUBLE_EQ(signed_uv_area(back), signed_uv_area(box));
}

TEST(CornerAttributes, SplitKernelsKeepUvSeams) {
    const auto box = textured_box();
    const double area = signed_uv_area(box);
    for (auto scheme :
         {subdiv::Scheme::midpoint, subdiv::Scheme::centroid, subdiv::Scheme::incenter}) {
        for (int levels : {1, 3}) {
            SCOPED_TRACE(std::string(subdiv::to_string(scheme)) + " x" + std::to_string(levels));
            auto w = weld(box);
            const auto corners = core::add_corner_attributes(w.mesh, box, w.corner_vertex, false);
            subdiv::subdivide(w.mesh, scheme, levels, subdiv::NoProjection{}, {}, &corners);
            const std::size_t fan = power(scheme == subdiv::Scheme::midpoint ? 4 : 3, levels);
            EXPECT_EQ(w.mesh.n_faces(), 12 * fan);
            EXPECT_EQ(boundary_edges(w.mesh), 0u);  // closed in, closed out
            const auto out = core::to_corner_buffers(w.mesh, corners);
            EXPECT_EQ(corners_outside(box, out, fan), 0u);
            EXPECT_NEAR(signed_uv_area(out), area, 1e-6);
            // The 8 cube corners keep their 3 UVs each; points inside a side have 1, on a cube
            // edge 2 (1→4 puts vertices on the edges; 1→3 never does).
            for (const auto& [p, uvs] : uvs_by_position(out)) {
                int on_faces = 0;
                for (float c : p) on_faces += c == 0.0f || c == 1.0f;
                EXPECT_EQ(uvs.size(), static_cast<std::size_t>(std::max(on_faces, 1)))
                    << p[0] << " " << p[1] << " " << p[2];
            }
        }
    }
}

TEST(CornerAttributes, IncenterCornerIsTheIncenterOfTheUvs) {
    // One triangle: positions with sides 3-4-5, so the weights are (5, 3, 4) / 12.
    core::MeshBuffers b;
    b.positions = {0, 0, 0, 4, 0, 0, 0, 3, 0};
    b.indices = {0, 1, 2};
    b.attributes.push_back({"TEXCOORD_0", 2, {0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 1.0f}});
    auto w = weld(b);
    const auto corners = core::add_corner_attributes(w.mesh, b, w.corner_vertex, false);
    subdiv::split_1to3(w.mesh, subdiv::Incenter{}, subdiv::NoProjection{}, {.corners = &corners});
    const auto out = core::to_corner_buffers(w.mesh, corners);
    ASSERT_EQ(out.vertex_count(), 4u);
    // The centre is the one vertex at (1, 1, 0); its UV is (5·A + 3·B + 4·C) / 12.
    for (std::size_t v = 0; v < 4; ++v)
        if (out.positions[3 * v] == 1.0f) {
            EXPECT_NEAR(out.attributes[0].values[2 * v], 3.0 / 12.0, 1e-7);
            EXPECT_NEAR(out.attributes[0].values[2 * v + 1], 4.0 / 12.0, 1e-7);
        }
}

TEST(CornerAttributes, OpenMeshTakesTheBoundaryPath) {
    // The box without its last side: 1→4 on a mesh with boundary rebuilds field by field.
    auto box = textured_box();
    box.indices.resize(30);
    box.attributes[0].values.resize(2 * 24);
    auto w = weld(box);
    const auto corners = core::add_corner_attributes(w.mesh, box, w.corner_vertex, false);
    subdiv::subdivide(w.mesh, subdiv::Scheme::midpoint, 2, subdiv::NoProjection{}, {}, &corners);
    EXPECT_EQ(w.mesh.n_faces(), 10u * 16);
    EXPECT_EQ(boundary_edges(w.mesh), 4u * 4);
    const auto out = core::to_corner_buffers(w.mesh, corners);
    EXPECT_EQ(corners_outside(box, out, 16), 0u);
    EXPECT_NEAR(signed_uv_area(out), signed_uv_area(box), 1e-6);
}

TEST(CornerAttributes, Sqrt3KeepsSeamsByNotFlippingThem) {
    const auto box = textured_box();
    auto w = weld(box);
    const auto corners = core::add_corner_attributes(w.mesh, box, w.corner_vertex, false);
    subdiv::sqrt3_subdivide(w.mesh, 2, subdiv::NoProjection{}, &corners);
    EXPECT_EQ(w.mesh.n_faces(), 12u * 9);
    EXPECT_EQ(boundary_edges(w.mesh), 0u);
    const auto out = core::to_corner_buffers(w.mesh, corners);
    EXPECT_NEAR(signed_uv_area(out), signed_uv_area(box), 1e-6);
    // Every output triangle lies on one side of the cube, and its UVs in that side's patch.
    for (std::size_t t = 0; t < out.triangle_count(); ++t) {
        const auto uv = face_uvs(out, t);
        const int side = static_cast<int>(std::floor(uv[0][0] * 6.0));
        for (const auto& p : uv) {
            EXPECT_GE(p[0], (side + 0.1) / 6.0 - 1e-6) << t;
            EXPECT_LE(p[0], (side + 0.9) / 6.0 + 1e-6) << t;
        }
    }
    // One step: each side's diagonal is no seam and is flipped, the cube's edges are seams
    // and are not, so each of the 12 centres has its 3 spokes and the flipped diagonal.
    auto one = weld(box);
    const auto c1 = core::add_corner_attributes(one.mesh, box, one.corner_vertex, false);
    subdiv::sqrt3_subdivide(one.mesh, 1, subdiv::NoProjection{}, &c1);
    for (auto v : one.mesh.vertices()) {
        if (v.idx() >= 8) {
            EXPECT_EQ(one.mesh.valence(v), 4u) << v.idx();
        }
    }
}

TEST(CornerAttributes, NegativeControlWeldedUvsStretchAcrossSeams) {
    // One UV per welded vertex (the first corner's), as an interpolation that ignores seams
    // would keep them: the box's other sides then see UVs of the wrong patch.
    const auto box = textured_box();
    auto w = weld(box);
    std::vector<float> per_vertex(2 * w.mesh.n_vertices(), -1.0f);
    for (std::size_t i = 0; i < box.indices.size(); ++i) {
        const auto v = w.corner_vertex[i];
        if (per_vertex[2 * v] < 0) {
            per_vertex[2 * v] = box.attributes[0].values[2 * box.indices[i]];
            per_vertex[2 * v + 1] = box.attributes[0].values[2 * box.indices[i] + 1];
        }
    }
    core::MeshBuffers welded_box = box;
    for (std::size_t i = 0; i < box.indices.size(); ++i) {
        const auto sv = box.indices[i], v = w.corner_vertex[i];
        welded_box.attributes[0].values[2 * sv] = per_vertex[2 * v];
        welded_box.attributes[0].values[2 * sv + 1] = per_vertex[2 * v + 1];
    }
    const auto corners = core::add_corner_attributes(w.mesh, welded_box, w.corner_vertex, false);
    subdiv::subdivide(w.mesh, subdiv::Scheme::midpoint, 1, subdiv::NoProjection{}, {}, &corners);
    const auto out = core::to_corner_buffers(w.mesh, corners);
    EXPECT_GT(corners_outside(box, out, 4), 12u);
}

TEST(CornerAttributes, RuleWithoutWeightsIsRefused) {
    struct Lopsided {
        OpenMesh::Vec3d operator()(const OpenMesh::Vec3d& a, const OpenMesh::Vec3d&,
                                   const OpenMesh::Vec3d&) const {
            return a * 0.5;
        }
    };
    const auto box = textured_box();
    auto w = weld(box);
    const auto corners = core::add_corner_attributes(w.mesh, box, w.corner_vertex, false);
    const auto faces = w.mesh.n_faces();
    EXPECT_THROW(subdiv::split_1to3(w.mesh, Lopsided{}, subdiv::NoProjection{},
                                    {.corners = &corners}),
                 core::InvalidInput);
    EXPECT_EQ(w.mesh.n_faces(), faces);
}
