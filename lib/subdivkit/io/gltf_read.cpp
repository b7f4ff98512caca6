// read_gltf_mesh and summarize_gltf: the triangles a glTF file's default scene shows, node
// transforms applied, from a model load_model has checked.
//
// Based on: the glTF 2.0 specification (Khronos, 2021), §3.5 (nodes: matrix or T·R·S, the
// normal matrix is the inverse transpose), §3.6.2 (accessors, strides) and §3.7.2 (meshes:
// primitive modes, indices).

#include "subdivkit/io/gltf.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf_model.h"

namespace subdivkit::io {

namespace fs = std::filesystem;

namespace detail {

namespace {

const char* component_name(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "int8";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "uint8";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "int16";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "uint16";
        case TINYGLTF_COMPONENT_TYPE_INT: return "int32";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "uint32";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "float32";
        default: return "unknown";
    }
}

// Each check below throws IOError naming the file, the object and the reason.

const tinygltf::Accessor& checked_accessor(const tinygltf::Model& model, int index,
                                           const fs::path& path, const std::string& what) {
    if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
        core::fail<core::IOError>("read_gltf: ", path, ": ", what, " refers to accessor ", index,
                                  " of ", model.accessors.size());
    const auto& acc = model.accessors[static_cast<std::size_t>(index)];
    if (acc.sparse.isSparse)
        core::fail<core::IOError>("read_gltf: ", path, ": ", what, " uses a sparse accessor, "
                                  "which is not supported");
    if (acc.bufferView < 0 || static_cast<std::size_t>(acc.bufferView) >= model.bufferViews.size())
        core::fail<core::IOError>("read_gltf: ", path, ": ", what, " has no valid buffer view");
    const auto& view = model.bufferViews[static_cast<std::size_t>(acc.bufferView)];
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size())
        core::fail<core::IOError>("read_gltf: ", path, ": ", what, ": buffer view ",
                                  acc.bufferView, " refers to buffer ", view.buffer, " of ",
                                  model.buffers.size());
    return acc;
}

// Bounds of one accessor's bytes inside its buffer: start, stride, element size.
struct Span {
    const unsigned char* base;
    std::size_t stride;
};

Span checked_span(const tinygltf::Model& model, const tinygltf::Accessor& acc,
                  std::size_t element_bytes, const fs::path& path, const std::string& what) {
    const auto& view = model.bufferViews[static_cast<std::size_t>(acc.bufferView)];
    const auto& buffer = model.buffers[static_cast<std::size_t>(view.buffer)];
    const std::size_t stride = view.byteStride ? view.byteStride : element_bytes;
    if (stride < element_bytes)
        core::fail<core::IOError>("read_gltf: ", path, ": ", what, ": byte stride ", stride,
                                  " is smaller than an element (", element_bytes, " bytes)");
    if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset)
        core::fail<core::IOError>("read_gltf: ", path, ": ", what, ": buffer view ",
                                  acc.bufferView, " (offset ", view.byteOffset, ", length ",
                                  view.byteLength, ") runs past its buffer of ",
                                  buffer.data.size(), " bytes");
    if (acc.count > 0) {
        // Written so that no product can overflow: (count − 1)·stride + element ≤ room.
        const std::size_t room = acc.byteOffset > view.byteLength ? 0 : view.byteLength - acc.byteOffset;
        if (acc.byteOffset > view.byteLength || room < element_bytes ||
            (acc.count - 1) > (room - element_bytes) / stride)
            core::fail<core::IOError>("read_gltf: ", path, ": ", what, ": ", acc.count,
                                      " elements from offset ", acc.byteOffset,
                                      " run past buffer view ", acc.bufferView, " of ",
                                      view.byteLength, " bytes");
    }
    return {buffer.data.data() + view.byteOffset + acc.byteOffset, stride};
}

std::vector<float> read_vec3(const tinygltf::Model& model, int index, const fs::path& path,
                             const std::string& what) {
    const auto& acc = checked_accessor(model, index, path, what);
    if (acc.type != TINYGLTF_TYPE_VEC3 || acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
        core::fail<core::IOError>("read_gltf: ", path, ": ", what, " is ",
                                  component_name(acc.componentType), " with ",
                                  tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type)),
                                  " components; only float32 vec3 is supported");
    if (acc.normalized)
        core::fail<core::IOError>("read_gltf: ", path, ": ", what, " is marked normalized");
    const auto span = checked_span(model, acc, 12, path, what);
    std::vector<float> out(3 * acc.count);
    for (std::size_t i = 0; i < acc.count; ++i)
        std::memcpy(&out[3 * i], span.base + i * span.stride, 12);
    return out;
}

std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index,
                                        std::size_t vertices, const fs::path& path,
                                        const std::string& what) {
    const auto& acc = checked_accessor(model, index, path, what);
    if (acc.type != TINYGLTF_TYPE_SCALAR)
        core::fail<core::IOError>("read_gltf: ", path, ": ", what, " are not scalars");
    std::size_t bytes = 0;
    switch (acc.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: bytes = 1; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: bytes = 2; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: bytes = 4; break;
        default:
            core::fail<core::IOError>("read_gltf: ", path, ": ", what, " are ",
                                      component_name(acc.componentType),
                                      "; indices must be uint8, uint16 or uint32");
    }
    const auto span = checked_span(model, acc, bytes, path, what);
    std::vector<std::uint32_t> out(acc.count);
    for (std::size_t i = 0; i < acc.count; ++i) {
        const unsigned char* p = span.base + i * span.stride;
        std::uint32_t v = 0;
        if (bytes == 1) {
            v = *p;
        } else if (bytes == 2) {
            std::uint16_t s;
            std::memcpy(&s, p, 2);
            v = s;
        } else {
            std::memcpy(&v, p, 4);
        }
        if (v >= vertices)
            core::fail<core::IOError>("read_gltf: ", path, ": ", what, ": index ", i, " is ", v,
                                      " but the primitive has ", vertices, " vertices");
        out[i] = v;
    }
    return out;
}

// Inverse transpose of the upper 3x3 (row-major result), for normals.
std::array<double, 9> normal_matrix(const Mat4& m, const fs::path& path) {
    const double a = m[0], b = m[4], c = m[8];   // row 0
    const double d = m[1], e = m[5], f = m[9];   // row 1
    const double g = m[2], h = m[6], i = m[10];  // row 2
    const double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    if (!(std::abs(det) > 0) || !std::isfinite(det))
        core::fail<core::IOError>("read_gltf: ", path, ": a node transform is singular");
    // inverse = adj / det; its transpose is the cofactor matrix / det.
    return {(e * i - f * h) / det, -(d * i - f * g) / det, (d * h - e * g) / det,
            -(b * i - c * h) / det, (a * i - c * g) / det, -(a * h - b * g) / det,
            (b * f - c * e) / det, -(a * f - c * d) / det, (a * e - b * d) / det};
}

// Appends triangle primitives to `out`, transformed to world space.
struct Triangles {
    const tinygltf::Model& model;
    const fs::path& path;
    GltfMesh& out;
    bool normals_seen = false, normals_missing = false;

    void require_finite(const std::vector<float>& xyz, const std::string& what) const {
        for (std::size_t i = 0; i < xyz.size(); ++i)
            if (!std::isfinite(xyz[i]))
                core::fail<core::IOError>("read_gltf: ", path, ": ", what, ": element ", i / 3,
                                          " has a non-finite coordinate (", xyz[i], ")");
    }

    void primitive(const tinygltf::Primitive& prim, const Mat4& world, const std::string& what) {
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP || mode == TINYGLTF_MODE_TRIANGLE_FAN)
            core::fail<core::IOError>("read_gltf: ", path, ": ", what, " is a triangle ",
                                      mode == TINYGLTF_MODE_TRIANGLE_STRIP ? "strip" : "fan",
                                      " (mode ", mode, "), which this reader does not support");
        if (mode != TINYGLTF_MODE_TRIANGLES) return;  // points and lines hold no triangles
        const auto pos_it = prim.attributes.find("POSITION");
        if (pos_it == prim.attributes.end())
            core::fail<core::IOError>("read_gltf: ", path, ": ", what, " has no POSITION");
        auto positions = read_vec3(model, pos_it->second, path, what + " POSITION");
        const std::size_t nv = positions.size() / 3;
        require_finite(positions, what + " POSITION");
        std::vector<float> normals;
        if (const auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
            normals = read_vec3(model, it->second, path, what + " NORMAL");
            require_finite(normals, what + " NORMAL");
            if (normals.size() != positions.size())
                core::fail<core::IOError>("read_gltf: ", path, ": ", what, " has ",
                                          normals.size() / 3, " normals for ", nv, " positions");
        }
        std::vector<std::uint32_t> indices;
        if (prim.indices >= 0) {
            indices = read_indices(model, prim.indices, nv, path, what + " indices");
        } else {
            indices.resize(nv);
            for (std::size_t i = 0; i < nv; ++i) indices[i] = static_cast<std::uint32_t>(i);
        }
        if (indices.size() % 3 != 0)
            core::fail<core::IOError>("read_gltf: ", path, ": ", what, " has ", indices.size(),
                                      " indices, not a multiple of 3");
        const std::size_t base = out.buffers.vertex_count();
        if (base + nv > std::numeric_limits<std::uint32_t>::max())
            core::fail<core::IOError>("read_gltf: ", path, ": more than 2^32 - 1 vertices");

        (normals.empty() ? normals_missing : normals_seen) = true;
        if (world != identity()) {
            for (std::size_t v = 0; v < nv; ++v) {
                float* p = &positions[3 * v];
                const double x = p[0], y = p[1], z = p[2];
                for (std::size_t r = 0; r < 3; ++r)
                    p[r] = static_cast<float>(world[r] * x + world[4 + r] * y + world[8 + r] * z +
                                              world[12 + r]);
            }
            if (!normals.empty()) {
                const auto nm = normal_matrix(world, path);
                for (std::size_t v = 0; v < nv; ++v) {
                    float* n = &normals[3 * v];
                    const double x = n[0], y = n[1], z = n[2];
                    double t[3];
                    for (std::size_t r = 0; r < 3; ++r)
                        t[r] = nm[3 * r] * x + nm[3 * r + 1] * y + nm[3 * r + 2] * z;
                    const double len = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
                    for (std::size_t r = 0; r < 3; ++r)
                        n[r] = static_cast<float>(len > 0 ? t[r] / len : t[r]);
                }
            }
        }
        if (world != identity()) require_finite(positions, what + " POSITION after the node transforms");
        out.buffers.positions.insert(out.buffers.positions.end(), positions.begin(), positions.end());
        out.buffers.normals.insert(out.buffers.normals.end(), normals.begin(), normals.end());
        for (auto i : indices) out.buffers.indices.push_back(static_cast<std::uint32_t>(base + i));

        if (!out.material && prim.material >= 0) {
            if (static_cast<std::size_t>(prim.material) >= model.materials.size())
                core::fail<core::IOError>("read_gltf: ", path, ": ", what, " refers to material ",
                                          prim.material, " of ", model.materials.size());
            out.material = phong_from_extras(model.materials[static_cast<std::size_t>(prim.material)]);
        }
    }
};

}  // namespace

Mat4 multiply(const Mat4& a, const Mat4& b) {
    Mat4 c{};
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a[static_cast<std::size_t>(k * 4 + row)] *
                                             b[static_cast<std::size_t>(col * 4 + k)];
            c[static_cast<std::size_t>(col * 4 + row)] = s;
        }
    return c;
}

Mat4 local_matrix(const tinygltf::Node& node, const fs::path& path, std::size_t index,
                  const char* who) {
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16)
            core::fail<core::IOError>(who, ": ", path, ": node ", index, " has a matrix of ",
                                      node.matrix.size(), " numbers");
        Mat4 m;
        std::copy(node.matrix.begin(), node.matrix.end(), m.begin());
        return m;
    }
    Mat4 t = identity(), r = identity(), s = identity();
    if (!node.translation.empty()) {
        if (node.translation.size() != 3)
            core::fail<core::IOError>(who, ": ", path, ": node ", index, " translation has ",
                                      node.translation.size(), " numbers");
        t[12] = node.translation[0];
        t[13] = node.translation[1];
        t[14] = node.translation[2];
    }
    if (!node.rotation.empty()) {
        if (node.rotation.size() != 4)
            core::fail<core::IOError>(who, ": ", path, ": node ", index, " rotation has ",
                                      node.rotation.size(), " numbers");
        double x = node.rotation[0], y = node.rotation[1], z = node.rotation[2],
               w = node.rotation[3];
        const double len = std::sqrt(x * x + y * y + z * z + w * w);
        if (!(len > 0))
            core::fail<core::IOError>(who, ": ", path, ": node ", index,
                                      " rotation is not a unit quaternion");
        x /= len, y /= len, z /= len, w /= len;
        r = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),     0,
             2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),     0,
             2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y), 0,
             0,                       0,                       0,                       1};
    }
    if (!node.scale.empty()) {
        if (node.scale.size() != 3)
            core::fail<core::IOError>(who, ": ", path, ": node ", index, " scale has ",
                                      node.scale.size(), " numbers");
        s[0] = node.scale[0];
        s[5] = node.scale[1];
        s[10] = node.scale[2];
    }
    return multiply(t, multiply(r, s));
}

bool walk_default_scene(
    const tinygltf::Model& model, const fs::path& path, const char* who,
    const std::function<void(std::size_t, const tinygltf::Node&, const Mat4&)>& visit) {
    if (model.scenes.empty()) return false;
    const int s = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (static_cast<std::size_t>(s) >= model.scenes.size())
        core::fail<core::IOError>(who, ": ", path, ": default scene ", s, " does not exist (",
                                  model.scenes.size(), " scenes)");
    std::vector<char> visiting(model.nodes.size(), 0);
    const auto node = [&](const auto& self, int index, const Mat4& parent) -> void {
        if (index < 0 || static_cast<std::size_t>(index) >= model.nodes.size())
            core::fail<core::IOError>(who, ": ", path, ": node ", index, " does not exist (",
                                      model.nodes.size(), " nodes)");
        const auto i = static_cast<std::size_t>(index);
        if (visiting[i])
            core::fail<core::IOError>(who, ": ", path, ": node ", index,
                                      " is its own ancestor (the node graph has a cycle)");
        visiting[i] = 1;
        const auto& n = model.nodes[i];
        const Mat4 world = multiply(parent, local_matrix(n, path, i, who));
        visit(i, n, world);
        for (int child : n.children) self(self, child, world);
        visiting[i] = 0;
    };
    for (int n : model.scenes[static_cast<std::size_t>(s)].nodes) node(node, n, identity());
    return true;
}

GltfMesh read_model(const tinygltf::Model& model, const fs::path& path, bool require_triangles) {
    GltfMesh out;
    Triangles walk{model, path, out};
    const bool has_scene = walk_default_scene(
        model, path, "read_gltf", [&](std::size_t index, const tinygltf::Node& n, const Mat4& world) {
            if (n.mesh < 0) return;
            if (static_cast<std::size_t>(n.mesh) >= model.meshes.size())
                core::fail<core::IOError>("read_gltf: ", path, ": node ", index, " refers to mesh ",
                                          n.mesh, " of ", model.meshes.size());
            const auto& mesh = model.meshes[static_cast<std::size_t>(n.mesh)];
            for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
                walk.primitive(mesh.primitives[p], world,
                               "mesh " + std::to_string(n.mesh) + " primitive " + std::to_string(p));
        });
    if (!has_scene) {
        // No scene: every mesh as it is, untransformed.
        for (std::size_t m = 0; m < model.meshes.size(); ++m)
            for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p)
                walk.primitive(model.meshes[m].primitives[p], identity(),
                               "mesh " + std::to_string(m) + " primitive " + std::to_string(p));
    }
    if (require_triangles && out.buffers.triangle_count() == 0)
        core::fail<core::IOError>("read_gltf: ", path, ": the file holds no triangles");
    if (walk.normals_seen && walk.normals_missing)
        core::fail<core::IOError>("read_gltf: ", path,
                                  ": some triangle primitives have normals and some do not");
    return out;
}

}  // namespace detail

GltfMesh read_gltf_mesh(const fs::path& path) {
    return detail::read_model(detail::load_model(path, "read_gltf").model, path, true);
}

core::MeshBuffers read_gltf(const fs::path& path) { return read_gltf_mesh(path).buffers; }

GltfSummary summarize_gltf(const fs::path& path) {
    const detail::LoadedModel loaded = detail::load_model(path, "summarize_gltf");
    const auto& model = loaded.model;
    GltfSummary s;
    s.generator = model.asset.generator;
    s.version = model.asset.version;
    s.meshes = model.meshes.size();
    s.nodes = model.nodes.size();
    s.materials = model.materials.size();
    s.cameras = model.cameras.size();
    s.lights = model.lights.size();
    s.file_bytes = loaded.file_bytes;
    for (const auto& m : model.meshes) s.primitives += m.primitives.size();
    for (const auto& b : model.buffers)
        if (!b.uri.empty() && b.uri.rfind("data:", 0) != 0) s.external_bytes += b.data.size();

    // Counts and bounds of what read_gltf would return (default scene, transforms applied).
    const GltfMesh mesh = detail::read_model(model, path, false);
    s.vertices = mesh.buffers.vertex_count();
    s.triangles = mesh.buffers.triangle_count();
    s.has_normals = mesh.buffers.has_normals();
    s.has_phong_material = mesh.material.has_value();
    for (std::size_t i = 0; i < mesh.buffers.positions.size(); ++i) {
        const double x = mesh.buffers.positions[i];
        const int k = static_cast<int>(i % 3);
        if (i < 3 || x < s.min[k]) s.min[k] = x;
        if (i < 3 || x > s.max[k]) s.max[k] = x;
    }
    std::vector<std::string> types;
    for (const auto& m : model.meshes)
        for (const auto& p : m.primitives) {
            std::string t = "none";
            if (p.indices >= 0 && static_cast<std::size_t>(p.indices) < model.accessors.size())
                t = detail::component_name(model.accessors[static_cast<std::size_t>(p.indices)].componentType);
            if (std::find(types.begin(), types.end(), t) == types.end()) types.push_back(t);
        }
    for (const auto& t : types) s.index_type += (s.index_type.empty() ? "" : ", ") + t;
    if (s.index_type.empty()) s.index_type = "none";
    return s;
}

}  // namespace subdivkit::io
