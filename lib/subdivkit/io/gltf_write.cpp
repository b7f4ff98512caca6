// write_gltf: a mesh as glTF 2.0 (.glb or .gltf), through tinygltf's serializer.
//
// Based on: the glTF 2.0 specification (Khronos, 2021), §3.6 (buffers, accessors, alignment),
// §3.7.2 (meshes: attribute semantics, indices, primitive restart) and §4.4 (GLB layout).
//
// Layout of what we write: one buffer holding POSITION (float32 vec3), then NORMAL (float32
// vec3, if any), then the indices (uint16 when every index is below 65535, else uint32), each
// in its own buffer view starting on a 4-byte boundary; one mesh with one triangle primitive,
// one node, one scene, and one material (mapped in gltf_material.cpp). The mesh's TEXCOORD_n
// and COLOR_n (float32) follow NORMAL. With colours in the options, COLOR_0 (float32 vec3)
// follows them; an unlit material is KHR_materials_unlit over white.

#include "subdivkit/io/gltf.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <span>
#include <sstream>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>

#include "subdivkit/core/atomic_file.h"
#include "subdivkit/core/error.h"
#include "subdivkit/core/parallel.h"
#include "subdivkit/io/gltf_model.h"
#include "subdivkit/io/gltf_scan.h"
#include "subdivkit/memory/huge_pages.h"
#include "subdivkit/version.h"

namespace subdivkit::io {

namespace fs = std::filesystem;

namespace {

constexpr int kComponentFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

enum class Container { glb, gltf };

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

Container container_for(const fs::path& path) {
    const auto ext = lower(path.extension().string());
    if (ext == ".glb") return Container::glb;
    if (ext == ".gltf") return Container::gltf;
    core::fail<core::InvalidInput>("write_gltf: ", path, ": unknown extension '",
                                   path.extension().string(), "' (expected .glb or .gltf)");
}

// The writer's checks of positions and normals, each a branch-free fast pass and, for what fails
// it, a walk naming the first offender (vertex `first` + i of the triples given).
bool any_non_finite(std::span<const float> xs) {
    std::uint32_t non_finite = 0;  // an exponent of all ones: infinity or NaN
    for (const float x : xs)
        non_finite |= static_cast<std::uint32_t>((std::bit_cast<std::uint32_t>(x) & 0x7F800000u) ==
                                                 0x7F800000u);
    return non_finite != 0;
}

void fail_on_non_finite(std::span<const float> xyz, std::uint64_t first, const fs::path& path) {
    for (std::size_t i = 0; i < xyz.size(); ++i)
        if (!std::isfinite(xyz[i]))
            core::fail<core::InvalidInput>("write_gltf: ", path, ": vertex ", first + i / 3,
                                           " has a non-finite coordinate");
}

// glTF requires unit normals (the Khronos validator reports ACCESSOR_VECTOR3_NON_UNIT); float
// rounding of a unit double vector is far inside this tolerance: |‖n‖ − 1| ≤ 1e-4. The fast
// pass tests ‖n‖² in float against a slightly narrower interval (its rounding error is below
// 2·10⁻⁷; a NaN fails it), so whatever it accepts the exact test would too, and the exact
// test, with its square root, decides every normal near the edge.
bool all_unit(std::span<const float> normals) {
    constexpr double lo = (1.0 - 1e-4) * (1.0 - 1e-4) * (1.0 + 1e-6);
    constexpr double hi = (1.0 + 1e-4) * (1.0 + 1e-4) * (1.0 - 1e-6);
    return detail::all_squared_lengths_within(normals, static_cast<float>(lo),
                                              static_cast<float>(hi));
}

void fail_on_non_unit(std::span<const float> normals, std::uint64_t first, const fs::path& path) {
    for (std::size_t v = 0; v < normals.size() / 3; ++v) {
        const float* m = &normals[3 * v];
        const double len = std::sqrt(double{m[0]} * m[0] + double{m[1]} * m[1] +
                                     double{m[2]} * m[2]);
        if (!std::isfinite(len) || std::abs(len - 1.0) > 1e-4)
            core::fail<core::InvalidInput>("write_gltf: ", path, ": normal ", first + v,
                                           " has length ", len, ", glTF needs unit normals");
    }
}

}  // namespace

std::uint32_t detail::check_writable(const core::MeshBuffers& mesh, const fs::path& path) {
    if (mesh.positions.empty() || mesh.indices.empty())
        core::fail<core::InvalidInput>("write_gltf: ", path, ": the mesh is empty (",
                                       mesh.vertex_count(), " vertices, ", mesh.triangle_count(),
                                       " triangles)");
    if (mesh.positions.size() % 3 != 0)
        core::fail<core::InvalidInput>("write_gltf: ", path, ": ", mesh.positions.size(),
                                       " position floats is not a multiple of 3");
    if (mesh.indices.size() % 3 != 0)
        core::fail<core::InvalidInput>("write_gltf: ", path, ": ", mesh.indices.size(),
                                       " indices is not a multiple of 3");
    if (mesh.has_normals() && mesh.normals.size() != mesh.positions.size())
        core::fail<core::InvalidInput>("write_gltf: ", path, ": ", mesh.normals.size() / 3,
                                       " normals for ", mesh.vertex_count(), " vertices");
    // The largest index of the widest type is primitive restart, which glTF forbids.
    if (mesh.vertex_count() > std::numeric_limits<std::uint32_t>::max())
        core::fail<core::InvalidInput>("write_gltf: ", path, ": ", mesh.vertex_count(),
                                       " vertices is more than uint32 indices can address");
    // Each check is first one branch-free pass (no early exit, no square root: at level 10
    // these passes cost 98 M instructions, 216 M as loops that could fail at every element,
    // more than generating the mesh); only a mesh that fails one walks it again to name the
    // first offender.
    if (any_non_finite(mesh.positions)) fail_on_non_finite(mesh.positions, 0, path);
    if (!all_unit(mesh.normals)) fail_on_non_unit(mesh.normals, 0, path);
    for (std::size_t a = 0; a < mesh.attributes.size(); ++a) {
        const auto& attr = mesh.attributes[a];
        const bool texcoord = attr.name.rfind("TEXCOORD_", 0) == 0,
                   colour = attr.name.rfind("COLOR_", 0) == 0;
        const auto digits = attr.name.substr(texcoord ? 9 : 6);
        if ((!texcoord && !colour) || digits.empty() ||
            digits.find_first_not_of("0123456789") != std::string::npos)
            core::fail<core::InvalidInput>("write_gltf: ", path, ": attribute '", attr.name,
                                           "' is not TEXCOORD_n or COLOR_n");
        if (texcoord ? attr.width != 2 : attr.width != 3 && attr.width != 4)
            core::fail<core::InvalidInput>("write_gltf: ", path, ": ", attr.name, " has ",
                                           attr.width,
                                           " components (TEXCOORD_n has 2, COLOR_n 3 or 4)");
        if (attr.values.size() != attr.width * mesh.vertex_count())
            core::fail<core::InvalidInput>("write_gltf: ", path, ": ", attr.name, " has ",
                                           attr.values.size(), " values for ", mesh.vertex_count(),
                                           " vertices");
        for (std::size_t b = 0; b < a; ++b)
            if (mesh.attributes[b].name == attr.name)
                core::fail<core::InvalidInput>("write_gltf: ", path, ": attribute ", attr.name,
                                               " is given twice");
        for (std::size_t i = 0; i < attr.values.size(); ++i)
            if (!std::isfinite(attr.values[i]))
                core::fail<core::InvalidInput>("write_gltf: ", path, ": ", attr.name, " of vertex ",
                                               i / attr.width, " is not finite");
    }
    const std::uint32_t top = detail::largest(mesh.indices);
    if (top >= mesh.vertex_count())
        for (std::size_t i = 0; i < mesh.indices.size(); ++i)
            if (mesh.indices[i] >= mesh.vertex_count())
                core::fail<core::InvalidInput>("write_gltf: ", path, ": index ", i, " of triangle ",
                                               i / 3, " is ", mesh.indices[i],
                                               " but there are only ", mesh.vertex_count(),
                                               " vertices");
    return top;
}

namespace {

void check_material(const scene::Material& m, const fs::path& path) {
    const std::pair<const char*, const scene::Color*> colours[] = {
        {"ka", &m.ka}, {"kd", &m.kd}, {"ks", &m.ks}, {"ke", &m.ke}};
    for (const auto& [name, c] : colours)
        for (int k = 0; k < 3; ++k)
            if (!((*c)[k] >= 0.0 && (*c)[k] <= 1.0))
                core::fail<core::InvalidInput>("write_gltf: ", path, ": material ", name, "[", k,
                                               "] = ", (*c)[k], " is outside [0, 1]");
    if (!(m.shininess >= 0.0) || !std::isfinite(m.shininess))
        core::fail<core::InvalidInput>("write_gltf: ", path, ": material shininess ", m.shininess,
                                       " is not a non-negative number");
}

// Component-wise minimum and maximum of vec3 values.
struct Bounds {
    std::array<float, 3> lo{}, hi{};
    // Folds `later` in as vec3_bounds folds later triples (ties keep the earlier value).
    void merge(const Bounds& later) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], later.lo[k]);
            hi[k] = std::max(hi[k], later.hi[k]);
        }
    }
};

int add_view(tinygltf::Model& model, detail::BinaryLayout& layout, const void* bytes,
             std::size_t size, int target) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = layout.add(bytes, size);
    view.byteLength = size;
    view.target = target;
    model.bufferViews.push_back(view);
    return static_cast<int>(model.bufferViews.size() - 1);
}

// A float vec3 accessor of `count` triples at `data` (null: streamed later) with min/max.
int add_vec3_accessor(tinygltf::Model& model, detail::BinaryLayout& layout, const float* data,
                      std::size_t count, const Bounds& bounds) {
    tinygltf::Accessor acc;
    acc.bufferView = add_view(model, layout, data, count * 3 * sizeof(float),
                              TINYGLTF_TARGET_ARRAY_BUFFER);
    acc.componentType = kComponentFloat;
    acc.type = TINYGLTF_TYPE_VEC3;
    acc.count = count;
    acc.minValues.assign(bounds.lo.begin(), bounds.lo.end());
    acc.maxValues.assign(bounds.hi.begin(), bounds.hi.end());
    model.accessors.push_back(acc);
    return static_cast<int>(model.accessors.size() - 1);
}

// ... with min/max taken from the float values themselves.
int add_vec3_accessor(tinygltf::Model& model, detail::BinaryLayout& layout,
                      std::span<const float> xyz) {
    Bounds b;
    detail::vec3_bounds(xyz, b.lo, b.hi);
    return add_vec3_accessor(model, layout, xyz.data(), xyz.size() / 3, b);
}

// A float accessor of `width` components (TEXCOORD_n, COLOR_n), no bounds.
int add_float_accessor(tinygltf::Model& model, detail::BinaryLayout& layout,
                       std::span<const float> values, std::size_t width) {
    tinygltf::Accessor acc;
    acc.bufferView = add_view(model, layout, values.data(), values.size() * sizeof(float),
                              TINYGLTF_TARGET_ARRAY_BUFFER);
    acc.componentType = kComponentFloat;
    acc.type = width == 2   ? TINYGLTF_TYPE_VEC2
               : width == 3 ? TINYGLTF_TYPE_VEC3
                            : TINYGLTF_TYPE_VEC4;
    acc.count = values.size() / width;
    // min/max per component (optional for these attributes; viewers and the validator use them).
    acc.minValues.assign(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(width));
    acc.maxValues = acc.minValues;
    for (std::size_t i = width; i < values.size(); ++i) {
        auto& lo = acc.minValues[i % width];
        auto& hi = acc.maxValues[i % width];
        lo = std::min(lo, double{values[i]});
        hi = std::max(hi, double{values[i]});
    }
    model.accessors.push_back(acc);
    return static_cast<int>(model.accessors.size() - 1);
}

// uint16 when every index is below 65535 (uint16's primitive-restart value), else uint32;
// `top` is the largest index.
bool narrow_indices(std::uint32_t top) { return top < 0xFFFFu; }

// `count` indices at `data` (null: streamed later), uint16 (`data` holding them so) or uint32.
int add_index_accessor(tinygltf::Model& model, detail::BinaryLayout& layout, const void* data,
                       std::size_t count, bool narrow) {
    tinygltf::Accessor acc;
    acc.type = TINYGLTF_TYPE_SCALAR;
    acc.count = count;
    acc.componentType = narrow ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
                               : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    acc.bufferView = add_view(model, layout, data, count * (narrow ? 2 : 4),
                              TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    model.accessors.push_back(acc);
    return static_cast<int>(model.accessors.size() - 1);
}

int add_index_accessor(tinygltf::Model& model, detail::BinaryLayout& layout,
                       const std::vector<std::uint32_t>& indices, std::uint32_t top) {
    if (!narrow_indices(top))
        return add_index_accessor(model, layout, indices.data(), indices.size(), false);
    const auto& narrow = layout.narrow_indices.emplace_back(indices.begin(), indices.end());
    return add_index_accessor(model, layout, narrow.data(), narrow.size(), true);
}

// The rest of the model around its one primitive: material, mesh, node and scene.
void finish_model(tinygltf::Model& model, tinygltf::Primitive prim, const GltfWriteOptions& opts) {
    if (opts.unlit) {
        tinygltf::Material unlit;
        unlit.name = "subdivkit baked (unlit)";
        unlit.pbrMetallicRoughness.baseColorFactor = {1.0, 1.0, 1.0, 1.0};
        unlit.pbrMetallicRoughness.metallicFactor = 0.0;
        unlit.pbrMetallicRoughness.roughnessFactor = 1.0;
        unlit.extensions["KHR_materials_unlit"] = tinygltf::Value(tinygltf::Value::Object());
        model.materials.push_back(std::move(unlit));
        model.extensionsUsed.push_back("KHR_materials_unlit");
        prim.material = 0;
    } else if (opts.material) {
        model.materials.push_back(detail::to_gltf_material(*opts.material, opts.specular_model));
        model.extensionsUsed.push_back("KHR_materials_specular");
        model.extensionsUsed.push_back("KHR_materials_ior");
        prim.material = 0;
    }

    tinygltf::Mesh m;
    m.name = "subdivkit";
    m.primitives.push_back(std::move(prim));
    model.meshes.push_back(std::move(m));
    tinygltf::Node node;
    node.mesh = 0;
    model.nodes.push_back(node);
    tinygltf::Scene scene;
    scene.nodes.push_back(0);
    model.scenes.push_back(scene);
    model.defaultScene = 0;
}

// The model with an empty buffer; `layout` receives the buffer's pieces.
tinygltf::Model make_model(const core::MeshBuffers& mesh, std::uint32_t largest_index,
                           const GltfWriteOptions& opts, detail::BinaryLayout& layout) {
    tinygltf::Model model = detail::empty_model();
    finish_model(model, detail::add_primitive(model, layout, mesh, largest_index), opts);
    return model;
}

// tinygltf's JSON for `model`, pretty-printed or compact.
std::string serialize(const tinygltf::Model& model, bool pretty, const fs::path& path) {
    tinygltf::TinyGLTF gltf;
    std::ostringstream os;
    if (!gltf.WriteGltfSceneToStream(&model, os, pretty, false) || !os)
        core::fail<core::IOError>("write_gltf: ", path, ": tinygltf could not serialize the model");
    return std::move(os).str();
}

void put_le32(std::ostream& out, std::uint32_t v) {
    const char b[4] = {static_cast<char>(v & 0xFF), static_cast<char>((v >> 8) & 0xFF),
                       static_cast<char>((v >> 16) & 0xFF), static_cast<char>((v >> 24) & 0xFF)};
    out.write(b, 4);
}

// RFC 3986 percent-encoding of a relative file name for a buffer URI.
std::string uri_encode(const std::string& name) {
    static constexpr char hex[] = "0123456789ABCDEF";
    std::string out;
    for (unsigned char c : name) {
        if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
            out.push_back(static_cast<char>(c));
        } else {
            out.push_back('%');
            out.push_back(hex[c >> 4]);
            out.push_back(hex[c & 15]);
        }
    }
    return out;
}

// Temporary files beside their targets; removed on destruction unless committed.
class TempFiles {
public:
    TempFiles() = default;
    TempFiles(const TempFiles&) = delete;
    TempFiles& operator=(const TempFiles&) = delete;
    ~TempFiles() {
        for (const auto& f : files_) {
            std::error_code ec;
            fs::remove(f.tmp, ec);
            if (!f.backup.empty()) fs::remove(f.backup, ec);
        }
    }

    fs::path make(const fs::path& target) {
        files_.push_back({unique_name(target), target, {}});
        return files_.back().tmp;
    }

    /// Renames every temporary file onto its target, in the order they were made. One file is
    /// one atomic rename. With several, an existing target is first hard-linked (or copied) to
    /// a backup so that a failing later rename can put every earlier target back as it was.
    void commit() {
        // Every temporary is whole and no target touched yet (core/atomic_file.h).
        for (const auto& f : files_) core::before_rename(f.tmp, f.target);
        std::size_t done = 0;
        std::error_code ec;
        const bool several = files_.size() > 1;
        for (; done < files_.size(); ++done) {
            auto& f = files_[done];
            if (several && fs::exists(f.target, ec)) {
                f.backup = unique_name(f.target);
                fs::create_hard_link(f.target, f.backup, ec);
                if (ec) fs::copy_file(f.target, f.backup, ec);
                if (ec) break;
                f.had_target = true;
            }
            fs::rename(f.tmp, f.target, ec);
            if (ec) break;
        }
        if (done == files_.size()) {
            for (const auto& f : files_)
                if (!f.backup.empty()) fs::remove(f.backup, ec);
            files_.clear();
            return;
        }
        const auto failed = files_[done].target;
        const auto why = ec.message();
        for (std::size_t i = done; i-- > 0;) {  // undo the renames that went through
            auto& f = files_[i];
            std::error_code undo;
            if (f.had_target) {
                fs::rename(f.backup, f.target, undo);
                if (!undo) f.backup.clear();
            } else {
                fs::remove(f.target, undo);
            }
        }
        core::fail<core::IOError>("write_gltf: ", failed,
                                  ": cannot move the temporary file into "
                                  "place: ",
                                  why);
    }

private:
    static fs::path unique_name(const fs::path& target) {
        thread_local std::mt19937_64 rng{std::random_device{}()};
        std::ostringstream name;
        name << '.' << target.filename().string() << ".tmp" << std::hex << rng();
        return target.parent_path() / name.str();
    }

    struct File {
        fs::path tmp, target, backup;
        bool had_target = false;
    };
    std::vector<File> files_;
};

// Writes `tmp` through `fill`; errors name `path`, the file the caller asked for.
template <class Fill>
void write_file(const fs::path& tmp, const fs::path& path, const Fill& fill) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
        core::fail<core::IOError>("write_gltf: ", path, ": cannot create a file in ",
                                  tmp.parent_path().empty() ? fs::path(".") : tmp.parent_path(),
                                  ": ", std::strerror(errno));
    fill(out);
    out.close();
    if (!out)
        core::fail<core::IOError>("write_gltf: ", path, ": writing ", tmp.filename(),
                                  " failed: ", std::strerror(errno));
}

// Unless the buffer is embedded, tinygltf serializes the model with the buffer left empty, and
// the data goes from our arrays straight into the file: this saves the three copies of it
// that tinygltf's writers make (and its file writer would write a sidecar under its final
// name, defeating the atomic rename). The buffer's byteLength and uri are set here.
nlohmann::json document(const tinygltf::Model& model, std::size_t bin_bytes, const fs::path& path) {
    auto doc = nlohmann::json::parse(serialize(model, false, path));
    auto& buffer = doc.at("buffers").at(0);
    buffer["byteLength"] = bin_bytes;
    buffer.erase("uri");
    return doc;
}

// The length of `model`'s GLB JSON when every accessor's min and max are numbers of the widest
// form the JSON prints a double in (17 significant digits, a sign and a three-digit exponent,
// as -DBL_MIN's "-2.2250738585072014e-308": 24 characters), so at least its length with any
// values there. Nothing else in the document depends on the data's values.
std::size_t reserved_json_size(tinygltf::Model model, std::size_t bin_bytes, const fs::path& path) {
    constexpr double widest = -std::numeric_limits<double>::min();
    for (auto& acc : model.accessors) {
        std::fill(acc.minValues.begin(), acc.minValues.end(), widest);
        std::fill(acc.maxValues.begin(), acc.maxValues.end(), widest);
    }
    return document(model, bin_bytes, path).dump().size();
}

// Everything of a GLB file before its binary chunk's data: the header, the JSON chunk and the
// binary chunk's header. The JSON chunk is padded with spaces (glTF's padding, which JSON
// allows as trailing whitespace) to its reserved size rounded up to 4 bytes, so the head's
// length, and every offset in the file after it, does not depend on the accessors' bounds: a
// streamed write (write_gltf of a MeshSource) writes the data first, at its final offset,
// and the head, of the same length, once the data has given its bounds.
std::string glb_head(const tinygltf::Model& model, std::size_t bin_bytes, const fs::path& path) {
    std::string text = document(model, bin_bytes, path).dump();
    const std::size_t reserved = reserved_json_size(model, bin_bytes, path);
    if (text.size() > reserved)
        core::fail<core::IOError>("write_gltf: ", path, ": the JSON (", text.size(),
                                  " bytes) is longer than its reservation (", reserved, ")");
    text.append(reserved - text.size() + (4 - reserved % 4) % 4, ' ');
    const std::size_t total = 12 + 8 + text.size() + 8 + bin_bytes;
    std::ostringstream out;
    out.write("glTF", 4);
    put_le32(out, 2);
    put_le32(out, static_cast<std::uint32_t>(total));
    put_le32(out, static_cast<std::uint32_t>(text.size()));
    put_le32(out, 0x4E4F534Au);  // "JSON"
    out << text;
    put_le32(out, static_cast<std::uint32_t>(bin_bytes));
    put_le32(out, 0x004E4942u);  // "BIN\0"
    return std::move(out).str();
}

// The .gltf text whose buffer is the sidecar `bin`.
std::string sidecar_json(const tinygltf::Model& model, std::size_t bin_bytes, const fs::path& path,
                         const fs::path& bin) {
    auto doc = document(model, bin_bytes, path);
    doc.at("buffers").at(0)["uri"] = uri_encode(bin.filename().string());
    return doc.dump(2) + "\n";
}

}  // namespace

namespace detail {

tinygltf::Model empty_model() {
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "subdivkit " SUBDIVKIT_VERSION;
    model.buffers.emplace_back();
    return model;
}

tinygltf::Primitive add_primitive(tinygltf::Model& model, BinaryLayout& layout,
                                  const core::MeshBuffers& mesh, std::uint32_t largest_index) {
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = add_vec3_accessor(model, layout, mesh.positions);
    if (mesh.has_normals())
        prim.attributes["NORMAL"] = add_vec3_accessor(model, layout, mesh.normals);
    for (const auto& a : mesh.attributes)
        prim.attributes[a.name] = add_float_accessor(model, layout, a.values, a.width);
    prim.indices = add_index_accessor(model, layout, mesh.indices, largest_index);
    return prim;
}

void check_path(const fs::path& path) {
    (void)container_for(path);
    if (path.filename().empty() || path.stem().empty())
        core::fail<core::InvalidInput>("write_gltf: ", path, ": not a file name");
}

void write_model(const fs::path& path, tinygltf::Model& model, const BinaryLayout& layout,
                 bool embed_buffers) {
    static_assert(std::endian::native == std::endian::little,
                  "glTF buffers are little-endian; this writer copies memory as it is");
    const Container container = container_for(path);
    if (container == Container::glb &&
        layout.size > std::numeric_limits<std::uint32_t>::max() - (1u << 20))
        core::fail<core::InvalidInput>("write_gltf: ", path, ": ", layout.size,
                                       " bytes of data do not fit in a GLB file (4 GiB)");

    TempFiles temps;
    if (container == Container::gltf && embed_buffers) {
        model.buffers[0].data = layout.joined();
        const std::string text = serialize(model, true, path);
        write_file(temps.make(path), path, [&](std::ostream& out) { out << text; });
        temps.commit();
        return;
    }
    if (container == Container::glb) {
        const std::string head = glb_head(model, layout.size, path);
        write_file(temps.make(path), path, [&](std::ostream& out) {
            out << head;
            layout.write(out);
        });
    } else {
        const fs::path bin = fs::path(path).replace_extension(".bin");
        const std::string text = sidecar_json(model, layout.size, path, bin);
        write_file(temps.make(bin), path, [&](std::ostream& out) { layout.write(out); });
        write_file(temps.make(path), path, [&](std::ostream& out) { out << text; });
    }
    temps.commit();
}

}  // namespace detail

void check_gltf_path(const fs::path& path) { detail::check_path(path); }

void write_gltf(const fs::path& path, const core::MeshBuffers& mesh, const GltfWriteOptions& opts) {
    detail::check_path(path);
    const std::uint32_t largest_index = detail::check_writable(mesh, path);
    if (opts.material && !opts.unlit) check_material(*opts.material, path);
    detail::BinaryLayout layout;
    tinygltf::Model model = make_model(mesh, largest_index, opts, layout);
    detail::write_model(path, model, layout, opts.embed_buffers);
}

namespace {

// The temporary file of a streamed write, written at offsets (pwrite) so that chunks made on
// two threads land where they belong whichever finishes first. Errors as write_file's.
class OffsetFile {
public:
    OffsetFile(const fs::path& tmp, const fs::path& path) : tmp_(tmp), path_(path) {
        fd_ = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
        if (fd_ < 0)
            core::fail<core::IOError>("write_gltf: ", path, ": cannot create a file in ",
                                      tmp.parent_path().empty() ? fs::path(".") : tmp.parent_path(),
                                      ": ", std::strerror(errno));
    }
    OffsetFile(const OffsetFile&) = delete;
    OffsetFile& operator=(const OffsetFile&) = delete;
    ~OffsetFile() {
        if (fd_ >= 0) ::close(fd_);
    }

    void write(const void* data, std::size_t bytes, std::uint64_t offset) const {
        const char* p = static_cast<const char*>(data);
        while (bytes > 0) {
            const ssize_t n = ::pwrite(fd_, p, bytes, static_cast<off_t>(offset));
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) fail(n < 0 ? errno : ENOSPC);
            p += n;
            offset += static_cast<std::uint64_t>(n);
            bytes -= static_cast<std::size_t>(n);
        }
    }

    void close() {
        const int r = ::close(fd_);
        fd_ = -1;
        if (r != 0) fail(errno);
    }

private:
    [[noreturn]] void fail(int err) const {
        core::fail<core::IOError>("write_gltf: ", path_, ": writing ", tmp_.filename(),
                                  " failed: ", std::strerror(err));
    }

    fs::path tmp_, path_;
    int fd_ = -1;
};

// One chunk's buffer for each worker of a parallel_for, taken by a chunk and given back after:
// slots of one block, allocated once (uncleared) and on huge pages where the kernel has them
// (a first touch of fresh 4 KiB pages runs at about 0.4 GB/s on these machines, which for a
// few MiB of chunk buffers would cost as much as generating what goes in them).
class ChunkSlots {
public:
    ChunkSlots(int workers, std::size_t slot_bytes)
        : slot_bytes_((slot_bytes + 63) / 64 * 64),
          bytes_(std::max(slot_bytes_ * static_cast<std::size_t>(std::max(workers, 1)),
                          memory::kHugePageThreshold)),
          block_(new unsigned char[bytes_ + 64]) {
        memory::advise_huge_pages(block_.get(), bytes_ + 64);
        const auto start = (reinterpret_cast<std::uintptr_t>(block_.get()) + 63) / 64 * 64;
        auto* first = block_.get() + (start - reinterpret_cast<std::uintptr_t>(block_.get()));
        for (int w = 0; w < std::max(workers, 1); ++w)
            free_.push_back(first + slot_bytes_ * static_cast<std::size_t>(w));
    }

    // A slot (64-byte aligned), held for one chunk.
    class Lease {
    public:
        explicit Lease(ChunkSlots& slots) : slots_(slots) {
            const std::lock_guard lock(slots_.mutex_);
            slot_ = slots_.free_.back();
            slots_.free_.pop_back();
        }
        Lease(const Lease&) = delete;
        Lease& operator=(const Lease&) = delete;
        ~Lease() {
            const std::lock_guard lock(slots_.mutex_);
            slots_.free_.push_back(slot_);
        }
        template <class T>
        T* at(std::size_t byte_offset) const {
            return reinterpret_cast<T*>(slot_ + byte_offset);
        }

    private:
        ChunkSlots& slots_;
        unsigned char* slot_ = nullptr;
    };

private:
    std::size_t slot_bytes_, bytes_;
    std::unique_ptr<unsigned char[]> block_;
    std::vector<unsigned char*> free_;
    std::mutex mutex_;
};

// What the pass over the vertices learns from one chunk.
struct VertexChunk {
    Bounds positions, normals;
    bool non_finite = false, non_unit = false;
};

std::size_t round64(std::size_t bytes) { return (bytes + 63) / 64 * 64; }

}  // namespace

void write_gltf(const fs::path& path, const MeshSource& src, const GltfWriteOptions& opts,
                int threads) {
    detail::check_path(path);
    const Container container = container_for(path);
    if (!src.fill_vertices || !src.fill_triangles)
        core::fail<core::InvalidInput>("write_gltf: ", path,
                                       ": the mesh source has no fill functions");
    if (src.vertices == 0 || src.triangles == 0)
        core::fail<core::InvalidInput>("write_gltf: ", path, ": the mesh is empty (", src.vertices,
                                       " vertices, ", src.triangles, " triangles)");
    if (src.vertices > std::numeric_limits<std::uint32_t>::max())
        core::fail<core::InvalidInput>("write_gltf: ", path, ": ", src.vertices,
                                       " vertices is more than uint32 indices can address");
    const std::size_t step = std::max<std::uint64_t>(src.triangle_step, 1);
    if (src.triangles % step != 0)
        core::fail<core::InvalidInput>("write_gltf: ", path, ": ", src.triangles,
                                       " triangles is not a multiple of the source's step ", step);
    const auto nv = static_cast<std::size_t>(src.vertices);
    const auto nt = static_cast<std::size_t>(src.triangles);
    if (container == Container::gltf && opts.embed_buffers) {
        // The JSON holds the data itself: gathered, and written as buffers are.
        core::MeshBuffers mesh;
        mesh.positions.resize(3 * nv);
        if (src.normals) mesh.normals.resize(3 * nv);
        mesh.indices.resize(3 * nt);
        src.fill_vertices(0, nv, mesh.positions.data(),
                          src.normals ? mesh.normals.data() : nullptr);
        src.fill_triangles(0, nt, mesh.indices.data());
        write_gltf(path, mesh, opts);
        return;
    }

    // Chunks: `per_chunk` vertices (a slot holds their positions and normals) or `tri_chunk`
    // triangles (a slot holds their uint32 triples and, for uint16 indices, a narrowed copy).
    const std::size_t per_chunk = std::max<std::size_t>(src.chunk_bytes / 12, 1);
    const std::size_t vertex_chunks = (nv + per_chunk - 1) / per_chunk;
    const std::size_t tri_chunk = std::max<std::size_t>(src.chunk_bytes / 12 / step, 1) * step;
    const std::size_t triangle_chunks = (nt + tri_chunk - 1) / tri_chunk;
    const std::size_t section = round64(12 * per_chunk), wide_bytes = round64(12 * tri_chunk);
    ChunkSlots slots(threads, std::max(2 * section, wide_bytes + 6 * tri_chunk));
    const auto fill_chunk = [&](std::size_t k, const ChunkSlots::Lease& slot) {
        const std::size_t begin = k * per_chunk, end = std::min(nv, begin + per_chunk);
        float* p = slot.at<float>(0);
        float* n = slot.at<float>(section);
        src.fill_vertices(begin, end, p, src.normals ? n : nullptr);
        return std::pair{std::span<const float>(p, 3 * (end - begin)),
                         std::span<const float>(n, src.normals ? 3 * (end - begin) : 0)};
    };

    // The model for bounds yet to come: the GLB head's length does not depend on them
    // (glb_head), so the data streams to its final offsets first and the head follows.
    const auto model_with = [&](const Bounds& positions, const Bounds& normals,
                                detail::BinaryLayout& layout) {
        tinygltf::Model model = detail::empty_model();
        tinygltf::Primitive prim;
        prim.mode = TINYGLTF_MODE_TRIANGLES;
        prim.attributes["POSITION"] = add_vec3_accessor(model, layout, nullptr, nv, positions);
        if (src.normals)
            prim.attributes["NORMAL"] = add_vec3_accessor(model, layout, nullptr, nv, normals);
        // Every vertex is used (checked below), so the largest index is the last vertex.
        prim.indices = add_index_accessor(model, layout, nullptr, 3 * nt,
                                          narrow_indices(static_cast<std::uint32_t>(nv - 1)));
        finish_model(model, std::move(prim), opts);
        return model;
    };
    detail::BinaryLayout layout;
    tinygltf::Model model = model_with({}, {}, layout);
    if (container == Container::glb &&
        layout.size > std::numeric_limits<std::uint32_t>::max() - (1u << 20))
        core::fail<core::InvalidInput>("write_gltf: ", path, ": ", layout.size,
                                       " bytes of data do not fit in a GLB file (4 GiB)");
    const auto top = static_cast<std::uint32_t>(nv - 1);
    const bool narrow = narrow_indices(top);
    const std::uint64_t normals_at = 12 * std::uint64_t(nv);
    const std::uint64_t indices_at = normals_at * (src.normals ? 2 : 1);
    const std::uint64_t width = narrow ? 2 : 4;

    TempFiles temps;
    const fs::path bin = fs::path(path).replace_extension(".bin");
    OffsetFile file(temps.make(container == Container::glb ? path : bin), path);
    const std::uint64_t data_at = container == Container::glb
                                      ? glb_head(model, layout.size, path).size()
                                      : 0;
    std::atomic<bool> failed{false};  // a chunk that failed stops the ones after it
    const auto guarded = [&](const auto& body) {
        return [&](std::size_t k, std::size_t) {
            if (failed.load(std::memory_order_relaxed)) return;
            try {
                body(k);
            } catch (...) {
                failed = true;
                throw;
            }
        };
    };

    // The vertices, once: each chunk made, its bounds and the checks write_gltf makes of
    // buffers noted, and written. A bad mesh fails after this pass (the temporary file then
    // removed), naming the first offender as write_gltf of buffers does: positions first.
    std::vector<VertexChunk> chunks(vertex_chunks);
    core::parallel_for(vertex_chunks, 1, threads, guarded([&](std::size_t k) {
                           const ChunkSlots::Lease slot(slots);
                           const auto [p, n] = fill_chunk(k, slot);
                           VertexChunk& c = chunks[k];
                           c.non_finite = any_non_finite(p);
                           detail::vec3_bounds(p, c.positions.lo, c.positions.hi);
                           if (!n.empty()) {
                               c.non_unit = !all_unit(n);
                               detail::vec3_bounds(n, c.normals.lo, c.normals.hi);
                           }
                           const std::uint64_t at = data_at + 12 * std::uint64_t(k * per_chunk);
                           file.write(p.data(), p.size_bytes(), at);
                           if (!n.empty()) file.write(n.data(), n.size_bytes(), at + normals_at);
                       }));
    for (const bool positions : {true, false})
        for (std::size_t k = 0; k < vertex_chunks; ++k)
            if (positions ? chunks[k].non_finite : chunks[k].non_unit) {
                const ChunkSlots::Lease slot(slots);
                const auto [p, n] = fill_chunk(k, slot);
                if (positions) fail_on_non_finite(p, k * per_chunk, path);
                else fail_on_non_unit(n, k * per_chunk, path);
            }
    // Merged in chunk order: vec3_bounds' fold over the whole array (ties keep the earlier).
    Bounds positions = chunks[0].positions, normals = chunks[0].normals;
    for (std::size_t k = 1; k < vertex_chunks; ++k) {
        positions.merge(chunks[k].positions);
        normals.merge(chunks[k].normals);
    }
    if (opts.material && !opts.unlit) check_material(*opts.material, path);

    // The triangles, once, each chunk's largest index checked.
    std::vector<std::uint32_t> largest(triangle_chunks, 0);
    core::parallel_for(
        triangle_chunks, 1, threads, guarded([&](std::size_t k) {
            const ChunkSlots::Lease slot(slots);
            const std::size_t begin = k * tri_chunk, end = std::min(nt, begin + tri_chunk);
            const std::size_t n = 3 * (end - begin);
            std::uint32_t* wide = slot.at<std::uint32_t>(0);
            src.fill_triangles(begin, end, wide);
            largest[k] = detail::largest({wide, n});
            if (largest[k] > top)
                core::fail<core::InvalidInput>("write_gltf: ", path, ": an index of triangles ",
                                               begin, "-", end - 1, " is ", largest[k],
                                               " but there are only ", nv, " vertices");
            const std::uint64_t at = data_at + indices_at + width * 3 * begin;
            if (narrow) {
                auto* narrowed = slot.at<std::uint16_t>(wide_bytes);
                std::copy(wide, wide + n, narrowed);
                file.write(narrowed, 2 * n, at);
            } else {
                file.write(wide, 4 * n, at);
            }
        }));
    if (*std::max_element(largest.begin(), largest.end()) != top)
        core::fail<core::InvalidInput>("write_gltf: ", path,
                                       ": the mesh source's triangles do not use its last "
                                       "vertex, ",
                                       top);
    const std::uint64_t index_bytes = width * 3 * nt;
    if (index_bytes % 4 != 0) {
        static constexpr char zeros[4] = {};
        file.write(zeros, 4 - index_bytes % 4, data_at + indices_at + index_bytes);
    }

    // The JSON, now that the bounds are known: before the data in a GLB (the same length as
    // reserved), else in the .gltf beside the .bin.
    detail::BinaryLayout final_layout;
    model = model_with(positions, normals, final_layout);
    if (container == Container::glb) {
        const std::string head = glb_head(model, final_layout.size, path);
        if (head.size() != data_at)
            core::fail<core::IOError>("write_gltf: ", path, ": the GLB head is ", head.size(),
                                      " bytes, not the ", data_at, " reserved");
        file.write(head.data(), head.size(), 0);
    }
    file.close();
    if (container == Container::gltf) {
        const std::string text = sidecar_json(model, final_layout.size, path, bin);
        write_file(temps.make(path), path, [&](std::ostream& out) { out << text; });
    }
    temps.commit();
}

}  // namespace subdivkit::io
