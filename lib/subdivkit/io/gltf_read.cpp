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
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>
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

const char* mode_name(int mode) {
    switch (mode) {
        case TINYGLTF_MODE_POINTS: return "points";
        case TINYGLTF_MODE_LINE: return "lines";
        case TINYGLTF_MODE_LINE_LOOP: return "line loop";
        case TINYGLTF_MODE_LINE_STRIP: return "line strip";
        case TINYGLTF_MODE_TRIANGLES: return "triangles";
        case TINYGLTF_MODE_TRIANGLE_STRIP: return "triangle strip";
        case TINYGLTF_MODE_TRIANGLE_FAN: return "triangle fan";
        default: return "unknown";
    }
}

std::size_t component_bytes(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

// One component as stored (not normalized), converted to T (exact for every type the callers
// allow: 8- and 16-bit integers and float32 to float, unsigned integers to uint32).
template <class T>
T decode(const unsigned char* p, int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            std::int8_t v;
            std::memcpy(&v, p, 1);
            return static_cast<T>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return static_cast<T>(*p);
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            return static_cast<T>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return static_cast<T>(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            return static_cast<T>(v);
        }
        default: {
            float v;
            std::memcpy(&v, p, 4);
            return static_cast<T>(v);
        }
    }
}

// A normalized integer as the glTF specification maps it to [-1, 1] or [0, 1] (§3.11).
float dequantize(float c, int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return std::max(c / 127.0f, -1.0f);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return c / 255.0f;
        case TINYGLTF_COMPONENT_TYPE_SHORT: return std::max(c / 32767.0f, -1.0f);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return c / 65535.0f;
        default: return c;
    }
}

std::string figures(const float* v, std::size_t n) {
    std::ostringstream os;
    os.precision(9);  // enough to tell any two floats apart
    os << '(';
    for (std::size_t k = 0; k < n; ++k) os << (k ? ", " : "") << v[k];
    os << ')';
    return os.str();
}

std::string figures(const std::vector<double>& v) {
    std::ostringstream os;
    os.precision(9);
    os << '(';
    for (std::size_t k = 0; k < v.size(); ++k) os << (k ? ", " : "") << v[k];
    os << ')';
    return os.str();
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
    return {(e * i - f * h) / det,  -(d * i - f * g) / det, (d * h - e * g) / det,
            -(b * i - c * h) / det, (a * i - c * g) / det,  -(a * h - b * g) / det,
            (b * f - c * e) / det,  -(a * f - c * d) / det, (a * e - b * d) / det};
}

// An accessor's elements, `width` components each, as stored (integers not yet normalized).
template <class T>
struct Raw {
    std::vector<T> values;
    std::size_t width = 0;
    int component = 0;
    bool normalized = false;
};

// The triangles of the chosen scene, appended to `out` in world space; every check throws
// IOError naming the file, the object and the reason, and every defect the reader can live
// with is a warning (once per accessor).
struct Reader {
    const tinygltf::Model& model;
    const fs::path& path;
    GltfMesh& out;
    std::set<std::pair<int, std::string>> reported;  // (accessor, warning code) said once
    std::vector<std::string> with_normals, without_normals;
    bool material_seen = false;
    // TEXCOORD_n and COLOR_n of each primitive read, merged by merge_attributes.
    std::vector<std::vector<core::VertexAttribute>> attributes;
    std::vector<std::size_t> attribute_vertices;

    static bool is_kept_attribute(const std::string& name) {
        for (const char* prefix : {"TEXCOORD_", "COLOR_"}) {
            const std::string p = prefix;
            if (name.size() > p.size() && name.compare(0, p.size(), p) == 0 &&
                name.find_first_not_of("0123456789", p.size()) == std::string::npos)
                return true;
        }
        return false;
    }

    // TEXCOORD_n: vec2 of float32, normalized uint8/uint16, or (KHR_mesh_quantization) other
    // 8/16-bit integers; COLOR_n: vec3 or vec4 of float32 or normalized uint8/uint16 (§3.7.2.1).
    core::VertexAttribute read_kept_attribute(const std::string& name, int index,
                                              const std::string& what) {
        const auto& acc = checked_accessor(index, what + " " + name);
        const std::string full = what + " " + name;
        const bool colour = name.rfind("COLOR_", 0) == 0;
        std::size_t width = 2;
        if (colour) {
            width = acc.type == TINYGLTF_TYPE_VEC4 ? 4 : 3;
            const bool ok_type = acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                                 ((acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                   acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) &&
                                  acc.normalized);
            if (!ok_type)
                error(accessor_name(index, full), " is ", component_name(acc.componentType),
                      acc.normalized ? " normalized" : "",
                      "; colours must be float32 or normalized uint8/uint16");
        }
        return {name, width, read_attribute(index, width, full)};
    }

    // The attributes every primitive read has, in the first one's order (a COLOR_n of 3
    // components widened to 4 with alpha 1 where others have 4); the rest dropped with a
    // warning, as normals are.
    void merge_attributes() {
        if (attributes.empty()) return;
        std::vector<std::string> dropped;
        const auto find = [](const std::vector<core::VertexAttribute>& list,
                             const std::string& name) {
            return std::find_if(list.begin(), list.end(),
                                [&](const auto& a) { return a.name == name; });
        };
        for (const auto& list : attributes)
            for (const auto& a : list) {
                bool everywhere = true;
                for (const auto& other : attributes)
                    everywhere = everywhere && find(other, a.name) != other.end();
                if (!everywhere &&
                    std::find(dropped.begin(), dropped.end(), a.name) == dropped.end())
                    dropped.push_back(a.name);
            }
        for (const auto& first : attributes.front()) {
            if (std::find(dropped.begin(), dropped.end(), first.name) != dropped.end()) continue;
            core::VertexAttribute merged{first.name, 0, {}};
            for (const auto& list : attributes)
                merged.width = std::max(merged.width, find(list, first.name)->width);
            for (std::size_t p = 0; p < attributes.size(); ++p) {
                const auto& a = *find(attributes[p], first.name);
                for (std::size_t v = 0; v < attribute_vertices[p]; ++v)
                    for (std::size_t c = 0; c < merged.width; ++c)
                        merged.values.push_back(c < a.width ? a.values[v * a.width + c] : 1.0f);
            }
            out.buffers.attributes.push_back(std::move(merged));
        }
        if (!dropped.empty()) {
            std::string names;
            for (const auto& d : dropped) names += (names.empty() ? "" : ", ") + d;
            warn(-1, "ATTRIBUTE_DROPPED", "some triangle primitives have ", names,
                 " and some do not; the merged mesh keeps none of them");
        }
    }

    template <class... Parts>
    [[noreturn]] void error(Parts&&... parts) const {
        core::fail<core::IOError>("read_gltf: ", path, ": ", std::forward<Parts>(parts)...);
    }

    template <class... Parts>
    void warn(int accessor, const std::string& code, Parts&&... parts) {
        if (accessor >= 0 && !reported.emplace(accessor, code).second) return;
        std::ostringstream os;
        (os << ... << std::forward<Parts>(parts));
        out.warnings.push_back({code, os.str()});
    }

    static std::string accessor_name(int index, const std::string& what) {
        return "accessors[" + std::to_string(index) + "] (" + what + ")";
    }

    const tinygltf::BufferView& checked_view(int index, const std::string& what) const {
        if (index < 0 || static_cast<std::size_t>(index) >= model.bufferViews.size())
            error(what, " refers to buffer view ", index, " of ", model.bufferViews.size());
        const auto& view = model.bufferViews[static_cast<std::size_t>(index)];
        if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size())
            error(what, ": buffer view ", index, " refers to buffer ", view.buffer, " of ",
                  model.buffers.size());
        const auto& buffer = model.buffers[static_cast<std::size_t>(view.buffer)];
        if (view.byteOffset > buffer.data.size() ||
            view.byteLength > buffer.data.size() - view.byteOffset)
            error(what, ": buffer view ", index, " (offset ", view.byteOffset, ", length ",
                  view.byteLength, ") runs past its buffer of ", buffer.data.size(), " bytes");
        return view;
    }

    // Start of `count` elements of `element` bytes, `stride` apart, from `offset` in a view;
    // written so that no product can overflow: (count − 1)·stride + element ≤ room.
    const unsigned char* checked_range(int view_index, std::size_t offset, std::size_t count,
                                       std::size_t element, std::size_t stride,
                                       const std::string& what) const {
        const auto& view = checked_view(view_index, what);
        if (stride < element)
            error(what, ": byte stride ", stride, " is smaller than an element (", element,
                  " bytes)");
        const std::size_t room = offset > view.byteLength ? 0 : view.byteLength - offset;
        if (count > 0 &&
            (offset > view.byteLength || room < element || (count - 1) > (room - element) / stride))
            error(what, ": ", count, " elements from offset ", offset, " run past buffer view ",
                  view_index, " of ", view.byteLength, " bytes");
        return model.buffers[static_cast<std::size_t>(view.buffer)].data.data() + view.byteOffset +
               offset;
    }

    const tinygltf::Accessor& checked_accessor(int index, const std::string& what) const {
        if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
            error(what, " refers to accessor ", index, " of ", model.accessors.size());
        return model.accessors[static_cast<std::size_t>(index)];
    }

    // Dense data (zeros without a buffer view, §3.6.2.1), then the sparse substitution
    // (§3.6.2.3), then the declared min/max compared with the result.
    template <class T>
    Raw<T> read_raw(int index, const std::string& what) {
        const auto& acc = checked_accessor(index, what);
        const std::string name = accessor_name(index, what);
        Raw<T> raw;
        raw.width = static_cast<std::size_t>(
            tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type)));
        raw.component = acc.componentType;
        raw.normalized = acc.normalized;
        const std::size_t bytes = component_bytes(acc.componentType);
        if (bytes == 0 || raw.width == 0 || raw.width > 16)
            error(name, " has component type ", acc.componentType, " and type ", acc.type);
        const std::size_t element = bytes * raw.width;
        raw.values.assign(acc.count * raw.width, T{});
        if (acc.bufferView >= 0) {
            const auto& view = checked_view(acc.bufferView, name);
            const std::size_t stride = view.byteStride ? view.byteStride : element;
            const unsigned char* base = checked_range(acc.bufferView, acc.byteOffset, acc.count,
                                                      element, stride, name);
            for (std::size_t i = 0; i < acc.count; ++i)
                for (std::size_t k = 0; k < raw.width; ++k)
                    raw.values[i * raw.width + k] = decode<T>(base + i * stride + k * bytes,
                                                              acc.componentType);
        } else if (!acc.sparse.isSparse) {
            error(name, " has neither a buffer view nor sparse values");
        }
        if (acc.sparse.isSparse) {
            const auto& sp = acc.sparse;
            const std::string sname = name + " sparse";
            if (sp.count <= 0 || static_cast<std::size_t>(sp.count) > acc.count)
                error(sname, ".count = ", sp.count, " is not in [1, ", acc.count, "]");
            const auto n = static_cast<std::size_t>(sp.count);
            const std::size_t ibytes = component_bytes(sp.indices.componentType);
            if (sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
                sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT ||
                sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || ibytes == 0)
                error(sname, " indices are ", component_name(sp.indices.componentType),
                      "; they must be uint8, uint16 or uint32");
            if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0)
                error(sname, " has a negative byte offset");
            const unsigned char* ip = checked_range(sp.indices.bufferView,
                                                    static_cast<std::size_t>(sp.indices.byteOffset),
                                                    n, ibytes, ibytes, sname + " indices");
            const unsigned char* vp = checked_range(sp.values.bufferView,
                                                    static_cast<std::size_t>(sp.values.byteOffset),
                                                    n, element, element, sname + " values");
            std::uint64_t previous = 0;
            for (std::size_t j = 0; j < n; ++j) {
                const std::uint32_t at = decode<std::uint32_t>(ip + j * ibytes,
                                                               sp.indices.componentType);
                if (at >= acc.count || (j > 0 && at <= previous))
                    error(sname, ": index ", j, " is ", at,
                          "; sparse indices must increase and stay below ", acc.count);
                previous = at;
                for (std::size_t k = 0; k < raw.width; ++k)
                    raw.values[at * raw.width + k] = decode<T>(vp + j * element + k * bytes,
                                                               acc.componentType);
            }
        }
        check_bounds(acc, index, raw.values.data(), raw.width, name);
        return raw;
    }

    // The Khronos validator's ACCESSOR_MIN_MISMATCH / ACCESSOR_MAX_MISMATCH, as warnings.
    template <class T>
    void check_bounds(const tinygltf::Accessor& acc, int index, const T* values, std::size_t width,
                      const std::string& name) {
        if (acc.minValues.empty() && acc.maxValues.empty()) return;
        std::vector<float> lo(width), hi(width);
        for (std::size_t k = 0; k < width; ++k) lo[k] = hi[k] = static_cast<float>(values[k]);
        for (std::size_t i = 1; i < acc.count; ++i)
            for (std::size_t k = 0; k < width; ++k) {
                const auto v = static_cast<float>(values[i * width + k]);
                lo[k] = std::min(lo[k], v);
                hi[k] = std::max(hi[k], v);
            }
        const auto differs = [&](const std::vector<double>& declared,
                                 const std::vector<float>& actual) {
            if (declared.size() != width) return true;
            for (std::size_t k = 0; k < width; ++k)
                if (static_cast<float>(declared[k]) != actual[k]) return true;
            return false;
        };
        if (!acc.minValues.empty() && differs(acc.minValues, lo))
            warn(index, "MIN_MISMATCH", name, ": declared min ", figures(acc.minValues),
                 " but the data's min is ", figures(lo.data(), width));
        if (!acc.maxValues.empty() && differs(acc.maxValues, hi))
            warn(index, "MAX_MISMATCH", name, ": declared max ", figures(acc.maxValues),
                 " but the data's max is ", figures(hi.data(), width));
    }

    // A float attribute of `width` components: float32, or 8/16-bit integers (normalized or
    // not: KHR_mesh_quantization), converted as the specification says.
    std::vector<float> read_attribute(int index, std::size_t width, const std::string& what) {
        const auto& acc = checked_accessor(index, what);
        const std::string name = accessor_name(index, what);
        const std::size_t n = static_cast<std::size_t>(
            tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type)));
        const bool is_float = acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
        if (n != width ||
            (!is_float && (acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT ||
                           component_bytes(acc.componentType) == 0)))
            error(name, " is ", component_name(acc.componentType), " with ", n,
                  " components; only float32 vec", width, " (or int8/int16 vec", width,
                  " with KHR_mesh_quantization) is supported");
        if (is_float && acc.normalized) error(name, " is float32 marked normalized");
        auto raw = read_raw<float>(index, what);
        if (raw.normalized)
            for (auto& v : raw.values) v = dequantize(v, raw.component);
        for (std::size_t i = 0; i < raw.values.size(); ++i)
            if (!std::isfinite(raw.values[i]))
                error(name, ": element ", i / width, " has a non-finite coordinate (",
                      raw.values[i], ")");
        return std::move(raw.values);
    }

    std::vector<std::uint32_t> read_indices(int index, std::size_t vertices,
                                            const std::string& what) {
        const auto& acc = checked_accessor(index, what);
        const std::string name = accessor_name(index, what);
        if (acc.type != TINYGLTF_TYPE_SCALAR) error(name, " are not scalars");
        if (acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            error(name, " are ", component_name(acc.componentType),
                  "; indices must be uint8, uint16 or uint32");
        auto raw = read_raw<std::uint32_t>(index, what);
        for (std::size_t i = 0; i < raw.values.size(); ++i)
            if (raw.values[i] >= vertices)
                error(name, ": index ", i, " is ", raw.values[i], " but the primitive has ",
                      vertices, " vertices");
        return std::move(raw.values);
    }

    // Normals must be unit length; the validator allows | |n| − 1 | ≤ 0.00674. Those beyond are
    // renormalised (and reported once per accessor); a zero normal cannot be, and is an error.
    void check_unit(std::vector<float>& normals, int index, const std::string& what) {
        constexpr double tolerance = 0.00674;  // gltf-validator's unitLengthThresholdVec3
        std::size_t off = 0, worst_at = 0;
        double worst = 0;
        for (std::size_t v = 0; v < normals.size() / 3; ++v) {
            float* n = &normals[3 * v];
            const double len = std::sqrt(double{n[0]} * n[0] + double{n[1]} * n[1] +
                                         double{n[2]} * n[2]);
            if (std::abs(len - 1.0) <= tolerance) continue;
            if (!(len > 0)) error(accessor_name(index, what), ": normal ", v, " has length 0");
            if (off == 0 || std::abs(len - 1.0) > std::abs(worst)) {
                worst = len - 1.0;
                worst_at = v;
            }
            ++off;
            for (std::size_t k = 0; k < 3; ++k) n[k] = static_cast<float>(n[k] / len);
        }
        if (off > 0)
            warn(index, "NORMAL_NOT_UNIT", accessor_name(index, what), ": ", off, " of ",
                 normals.size() / 3,
                 " normals are not unit length (worst |n| - 1 = ", std::setprecision(6), worst,
                 ", element ", worst_at, "); renormalised on read");
    }

    // Triangles of a strip or fan in the specification's order (§3.7.2.1), so that their
    // winding matches the first triangle's.
    std::vector<std::uint32_t> triangulate(std::vector<std::uint32_t> idx, int mode,
                                           const std::string& what) const {
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (idx.size() % 3 != 0)
                error(what, " has ", idx.size(), " indices, not a multiple of 3");
            return idx;
        }
        std::vector<std::uint32_t> tris;
        if (idx.size() < 3) return tris;
        tris.reserve(3 * (idx.size() - 2));
        for (std::size_t i = 0; i + 2 < idx.size(); ++i) {
            if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                tris.insert(tris.end(), {idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]});
            } else {
                tris.insert(tris.end(), {idx[i + 1], idx[i + 2], idx[0]});
            }
        }
        return tris;
    }

    void primitive(const tinygltf::Mesh& mesh, std::size_t m, std::size_t p, const Mat4& world,
                   std::optional<std::size_t> node, const std::vector<double>& node_weights) {
        const tinygltf::Primitive& prim = mesh.primitives[p];
        const std::string what = "meshes[" + std::to_string(m) + "].primitives[" +
                                 std::to_string(p) + "]";
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        GltfPrimitiveReport report;
        report.node = node;
        report.mesh = m;
        report.primitive = p;
        report.mode = mode_name(mode);
        for (const auto& [name, ext] : prim.extensions)
            report.ignored.push_back("extension " + name);
        if (mode < TINYGLTF_MODE_TRIANGLES) {
            warn(-1, "PRIMITIVE_SKIPPED", what,
                 node ? " (nodes[" + std::to_string(*node) + "])" : "", " is ", mode_name(mode),
                 " (mode ", mode, "), which holds no triangles; skipped");
            out.primitives.push_back(std::move(report));
            return;
        }
        const auto pos_it = prim.attributes.find("POSITION");
        if (pos_it == prim.attributes.end()) error(what, " has no POSITION");
        {
            const auto& acc = checked_accessor(pos_it->second, what + " POSITION");
            if (acc.minValues.empty() || acc.maxValues.empty())
                warn(pos_it->second, "POSITION_WITHOUT_BOUNDS",
                     accessor_name(pos_it->second, what + " POSITION"),
                     " has no min/max (glTF requires both on POSITION)");
        }
        auto positions = read_attribute(pos_it->second, 3, what + " POSITION");
        const std::size_t nv = positions.size() / 3;
        report.attributes.push_back("POSITION");
        std::vector<float> normals;
        if (const auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
            normals = read_attribute(it->second, 3, what + " NORMAL");
            if (normals.size() != positions.size())
                error(what, " has ", normals.size() / 3, " normals for ", nv, " positions");
            check_unit(normals, it->second, what + " NORMAL");
            report.attributes.push_back("NORMAL");
        }
        std::vector<core::VertexAttribute> extra;
        for (const auto& [name, index] : prim.attributes) {
            if (name == "POSITION" || name == "NORMAL") continue;
            if (!is_kept_attribute(name)) {
                report.ignored.push_back(name);
                continue;
            }
            extra.push_back(read_kept_attribute(name, index, what));
            if (extra.back().values.size() != nv * extra.back().width)
                error(what, " has ", extra.back().values.size() / extra.back().width, " ", name,
                      " values for ", nv, " positions");
            report.attributes.push_back(name);
        }
        morph(prim, mesh, node_weights, positions, normals, what, report);

        std::vector<std::uint32_t> indices;
        if (prim.indices >= 0) {
            indices = read_indices(prim.indices, nv, what + " indices");
        } else {
            indices.resize(nv);
            for (std::size_t i = 0; i < nv; ++i) indices[i] = static_cast<std::uint32_t>(i);
        }
        indices = triangulate(std::move(indices), mode, what);
        const std::size_t base = out.buffers.vertex_count();
        if (base + nv > std::numeric_limits<std::uint32_t>::max())
            error("more than 2^32 - 1 vertices");

        (normals.empty() ? without_normals : with_normals).push_back(what);
        transform(world, positions, normals, what);
        out.buffers.positions.insert(out.buffers.positions.end(), positions.begin(),
                                     positions.end());
        out.buffers.normals.insert(out.buffers.normals.end(), normals.begin(), normals.end());
        attributes.push_back(std::move(extra));
        attribute_vertices.push_back(nv);
        for (auto i : indices) out.buffers.indices.push_back(static_cast<std::uint32_t>(base + i));
        if (prim.material >= 0 && static_cast<std::size_t>(prim.material) >= model.materials.size())
            error(what, " refers to material ", prim.material, " of ", model.materials.size());
        report.read = true;
        report.triangles = indices.size() / 3;
        report.material = prim.material;
        if (prim.material >= 0) ignored_of_material(prim.material, report.ignored);
        out.primitives.push_back(std::move(report));

        if (!material_seen && prim.material >= 0) {
            out.material =
                phong_from_extras(model.materials[static_cast<std::size_t>(prim.material)]);
            material_seen = true;
        }
    }

    // What the Phong mapping does not use of material `index`: its textures (the images are
    // never decoded) and its extensions other than KHR_materials_specular and _ior.
    void ignored_of_material(int index, std::vector<std::string>& ignored) const {
        const auto& mat = model.materials[static_cast<std::size_t>(index)];
        const std::string what = "materials[" + std::to_string(index) + "].";
        const std::pair<const char*, int> textures[] = {
            {"pbrMetallicRoughness.baseColorTexture",
             mat.pbrMetallicRoughness.baseColorTexture.index},
            {"pbrMetallicRoughness.metallicRoughnessTexture",
             mat.pbrMetallicRoughness.metallicRoughnessTexture.index},
            {"normalTexture", mat.normalTexture.index},
            {"occlusionTexture", mat.occlusionTexture.index},
            {"emissiveTexture", mat.emissiveTexture.index}};
        for (const auto& [name, texture] : textures)
            if (texture >= 0) ignored.push_back(what + name);
        for (const auto& [name, ext] : mat.extensions)
            if (name != "KHR_materials_specular" && name != "KHR_materials_ior")
                ignored.push_back(what + "extension " + name);
    }

    // Morph targets with the default weights (§3.7.2.2): the node's, else the mesh's, else 0.
    void morph(const tinygltf::Primitive& prim, const tinygltf::Mesh& mesh,
               const std::vector<double>& node_weights, std::vector<float>& positions,
               std::vector<float>& normals, const std::string& what, GltfPrimitiveReport& report) {
        if (prim.targets.empty()) return;
        const auto& weights = node_weights.empty() ? mesh.weights : node_weights;
        if (!weights.empty() && weights.size() != prim.targets.size())
            error(what, " has ", prim.targets.size(), " morph targets but ", weights.size(),
                  " weights");
        std::vector<double> pos(positions.begin(), positions.end()),
            nor(normals.begin(), normals.end());
        bool moved = false;
        for (std::size_t t = 0; t < prim.targets.size(); ++t) {
            const double w = weights.empty() ? 0.0 : weights[t];
            if (!std::isfinite(w)) error(what, " morph weight ", t, " is not finite");
            const std::string tw = what + " targets[" + std::to_string(t) + "]";
            for (const auto& [name, index] : prim.targets[t]) {
                std::vector<double>* dst = name == "POSITION"                       ? &pos
                                           : (name == "NORMAL" && !normals.empty()) ? &nor
                                                                                    : nullptr;
                if (!dst) {
                    report.ignored.push_back("targets[" + std::to_string(t) + "]." + name);
                    continue;
                }
                const auto d = read_attribute(index, 3, tw + " " + name);
                if (d.size() != dst->size())
                    error(tw, " ", name, " has ", d.size() / 3, " elements for ", dst->size() / 3,
                          " vertices");
                if (w == 0) continue;
                for (std::size_t i = 0; i < d.size(); ++i) (*dst)[i] += w * d[i];
                moved = true;
            }
        }
        std::ostringstream note;
        note << prim.targets.size() << " morph target(s), weights";
        for (std::size_t t = 0; t < prim.targets.size(); ++t)
            note << ' ' << (weights.empty() ? 0.0 : weights[t]);
        report.attributes.push_back(note.str());
        if (!moved) return;
        for (std::size_t i = 0; i < pos.size(); ++i) positions[i] = static_cast<float>(pos[i]);
        for (std::size_t v = 0; v < nor.size() / 3; ++v) {
            const double len = std::sqrt(nor[3 * v] * nor[3 * v] + nor[3 * v + 1] * nor[3 * v + 1] +
                                         nor[3 * v + 2] * nor[3 * v + 2]);
            if (!(len > 0)) error(what, ": morphed normal ", v, " has length 0");
            for (std::size_t k = 0; k < 3; ++k)
                normals[3 * v + k] = static_cast<float>(nor[3 * v + k] / len);
        }
        for (std::size_t i = 0; i < positions.size(); ++i)
            if (!std::isfinite(positions[i]))
                error(what, " POSITION: element ", i / 3, " is not finite after morphing");
    }

    void transform(const Mat4& world, std::vector<float>& positions, std::vector<float>& normals,
                   const std::string& what) const {
        if (world == identity()) return;
        for (std::size_t v = 0; v < positions.size() / 3; ++v) {
            float* p = &positions[3 * v];
            const double x = p[0], y = p[1], z = p[2];
            for (std::size_t r = 0; r < 3; ++r)
                p[r] = static_cast<float>(world[r] * x + world[4 + r] * y + world[8 + r] * z +
                                          world[12 + r]);
        }
        if (!normals.empty()) {
            const auto nm = normal_matrix(world, path);
            for (std::size_t v = 0; v < normals.size() / 3; ++v) {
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
        for (std::size_t i = 0; i < positions.size(); ++i)
            if (!std::isfinite(positions[i]))
                error(what, " POSITION after the node transforms: element ", i / 3,
                      " has a non-finite coordinate (", positions[i], ")");
    }
};

}  // namespace

Mat4 multiply(const Mat4& a, const Mat4& b) {
    Mat4 c{};
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row) {
            double s = 0;
            for (int k = 0; k < 4; ++k)
                s += a[static_cast<std::size_t>(k * 4 + row)] *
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
        r = {1 - 2 * (y * y + z * z),
             2 * (x * y + z * w),
             2 * (x * z - y * w),
             0,
             2 * (x * y - z * w),
             1 - 2 * (x * x + z * z),
             2 * (y * z + x * w),
             0,
             2 * (x * z + y * w),
             2 * (y * z - x * w),
             1 - 2 * (x * x + y * y),
             0,
             0,
             0,
             0,
             1};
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
    const std::function<void(std::size_t, const tinygltf::Node&, const Mat4&)>& visit,
    std::optional<std::size_t> scene) {
    if (scene && *scene >= model.scenes.size())
        core::fail<core::InvalidInput>(who, ": ", path, ": scene ", *scene,
                                       " does not exist (the file has ", model.scenes.size(),
                                       " scenes)");
    if (model.scenes.empty()) return false;
    const std::size_t s = scene                     ? *scene
                          : model.defaultScene >= 0 ? static_cast<std::size_t>(model.defaultScene)
                                                    : 0;
    if (s >= model.scenes.size())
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
    for (int n : model.scenes[s].nodes) node(node, n, identity());
    return true;
}

GltfMesh read_model(const tinygltf::Model& model, const fs::path& path, bool require_triangles,
                    const GltfReadOptions& opts) {
    GltfMesh out;
    Reader reader{model, path, out, {}, {}, {}, false, {}, {}};
    const bool has_scene = walk_default_scene(
        model, path, "read_gltf",
        [&](std::size_t index, const tinygltf::Node& n, const Mat4& world) {
            if (n.mesh < 0) return;
            if (static_cast<std::size_t>(n.mesh) >= model.meshes.size())
                reader.error("node ", index, " refers to mesh ", n.mesh, " of ",
                             model.meshes.size());
            if (n.skin >= 0)
                reader.warn(-1, "SKIN_NOT_APPLIED", "nodes[", index, "] has skins[", n.skin,
                            "], which is not applied: meshes[", n.mesh,
                            "] is drawn as stored (bind pose), with the node's transform");
            const auto m = static_cast<std::size_t>(n.mesh);
            for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p)
                reader.primitive(model.meshes[m], m, p, world, index, n.weights);
        },
        opts.scene);
    if (!has_scene) {
        // No scene: every mesh as it is, untransformed.
        for (std::size_t m = 0; m < model.meshes.size(); ++m)
            for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p)
                reader.primitive(model.meshes[m], m, p, identity(), std::nullopt, {});
    }
    if (require_triangles && out.buffers.triangle_count() == 0)
        core::fail<core::IOError>("read_gltf: ", path, ": the file holds no triangles");
    reader.merge_attributes();
    if (!reader.with_normals.empty() && !reader.without_normals.empty()) {
        reader.warn(-1, "NORMALS_DROPPED", reader.without_normals.size(),
                    " triangle primitive(s) (", reader.without_normals.front(),
                    reader.without_normals.size() > 1 ? ", …" : "", ") have no NORMAL and ",
                    reader.with_normals.size(), " have; the merged mesh keeps none");
        out.buffers.normals.clear();
    }
    if (opts.strict && !out.warnings.empty())
        core::fail<core::IOError>("read_gltf: ", path, ": ", out.warnings.front().message,
                                  " (strict: warnings are errors; ", out.warnings.size(),
                                  " warning(s) in all)");
    return out;
}

GltfMesh read_mesh_untransformed(const tinygltf::Model& model, const fs::path& path,
                                 std::size_t mesh_index, int& material) {
    GltfMesh out;
    Reader reader{model, path, out, {}, {}, {}, false, {}, {}};
    material = -1;
    const auto& mesh = model.meshes.at(mesh_index);
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
        reader.primitive(mesh, mesh_index, p, identity(), std::nullopt, {});
        if (material < 0) material = mesh.primitives[p].material;
    }
    if (out.buffers.triangle_count() == 0)
        core::fail<core::IOError>("read_gltf: ", path, ": mesh ", mesh_index,
                                  " holds no triangles");
    reader.merge_attributes();
    if (!reader.with_normals.empty() && !reader.without_normals.empty())
        core::fail<core::IOError>("read_gltf: ", path, ": mesh ", mesh_index,
                                  ": some triangle primitives have normals and some do not");
    return out;
}

}  // namespace detail

GltfMesh read_gltf_mesh(const fs::path& path, const GltfReadOptions& opts) {
    return detail::read_model(detail::load_model(path, "read_gltf").model, path, true, opts);
}

core::MeshBuffers read_gltf(const fs::path& path, const GltfReadOptions& opts) {
    return read_gltf_mesh(path, opts).buffers;
}

GltfSummary summarize_gltf(const fs::path& path, const GltfReadOptions& opts) {
    const detail::LoadedModel loaded = detail::load_model(path, "summarize_gltf");
    const auto& model = loaded.model;
    GltfSummary s;
    s.generator = model.asset.generator;
    s.version = model.asset.version;
    s.meshes = model.meshes.size();
    s.nodes = model.nodes.size();
    s.scenes = model.scenes.size();
    s.materials = model.materials.size();
    s.cameras = model.cameras.size();
    s.lights = model.lights.size();
    s.file_bytes = loaded.file_bytes;
    s.extensions_used = model.extensionsUsed;
    s.extensions_required = model.extensionsRequired;
    for (const auto& m : model.meshes) s.primitives += m.primitives.size();
    for (const auto& b : model.buffers)
        if (!b.uri.empty() && b.uri.rfind("data:", 0) != 0) s.external_bytes += b.data.size();

    // Counts and bounds of what read_gltf would return (chosen scene, transforms applied).
    GltfMesh mesh = detail::read_model(model, path, false, opts);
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
    for (const auto& r : mesh.primitives) {
        if (!r.read) continue;
        const auto& p = model.meshes[r.mesh].primitives[r.primitive];
        std::string t = "none";
        if (p.indices >= 0 && static_cast<std::size_t>(p.indices) < model.accessors.size())
            t = detail::component_name(
                model.accessors[static_cast<std::size_t>(p.indices)].componentType);
        if (std::find(types.begin(), types.end(), t) == types.end()) types.push_back(t);
    }
    for (const auto& t : types) s.index_type += (s.index_type.empty() ? "" : ", ") + t;
    if (s.index_type.empty()) s.index_type = "none";
    s.warnings = std::move(mesh.warnings);
    s.drawn = std::move(mesh.primitives);
    return s;
}

}  // namespace subdivkit::io
