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
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <span>
#include <sstream>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include "subdivkit/core/atomic_file.h"
#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf_model.h"
#include "subdivkit/io/gltf_scan.h"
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
    std::uint32_t non_finite = 0;  // an exponent of all ones: infinity or NaN
    for (const float x : mesh.positions)
        non_finite |= static_cast<std::uint32_t>((std::bit_cast<std::uint32_t>(x) & 0x7F800000u) ==
                                                 0x7F800000u);
    if (non_finite)
        for (std::size_t i = 0; i < mesh.positions.size(); ++i)
            if (!std::isfinite(mesh.positions[i]))
                core::fail<core::InvalidInput>("write_gltf: ", path, ": vertex ", i / 3,
                                               " has a non-finite coordinate");
    // glTF requires unit normals (the Khronos validator reports ACCESSOR_VECTOR3_NON_UNIT);
    // float rounding of a unit double vector is far inside this tolerance: |‖n‖ − 1| ≤ 1e-4.
    // The fast pass tests ‖n‖² in float against a slightly narrower interval (its rounding
    // error is below 2·10⁻⁷; a NaN fails it), so whatever it accepts the exact test would too,
    // and the exact test, with its square root, decides every normal near the edge.
    constexpr double lo = (1.0 - 1e-4) * (1.0 - 1e-4) * (1.0 + 1e-6);
    constexpr double hi = (1.0 + 1e-4) * (1.0 + 1e-4) * (1.0 - 1e-6);
    const bool non_unit = !detail::all_squared_lengths_within(mesh.normals, static_cast<float>(lo),
                                                              static_cast<float>(hi));
    if (non_unit)
        for (std::size_t v = 0; v < mesh.normals.size() / 3; ++v) {
            const float* m = &mesh.normals[3 * v];
            const double len = std::sqrt(double{m[0]} * m[0] + double{m[1]} * m[1] +
                                         double{m[2]} * m[2]);
            if (!std::isfinite(len) || std::abs(len - 1.0) > 1e-4)
                core::fail<core::InvalidInput>("write_gltf: ", path, ": normal ", v, " has length ",
                                               len, ", glTF needs unit normals");
        }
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

// A float vec3 accessor with min/max taken from the float values themselves.
int add_vec3_accessor(tinygltf::Model& model, detail::BinaryLayout& layout,
                      std::span<const float> xyz) {
    tinygltf::Accessor acc;
    acc.bufferView = add_view(model, layout, xyz.data(), xyz.size() * sizeof(float),
                              TINYGLTF_TARGET_ARRAY_BUFFER);
    acc.componentType = kComponentFloat;
    acc.type = TINYGLTF_TYPE_VEC3;
    acc.count = xyz.size() / 3;
    std::array<float, 3> lo, hi;
    detail::vec3_bounds(xyz, lo, hi);
    acc.minValues.assign(lo.begin(), lo.end());
    acc.maxValues.assign(hi.begin(), hi.end());
    model.accessors.push_back(acc);
    return static_cast<int>(model.accessors.size() - 1);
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
int add_index_accessor(tinygltf::Model& model, detail::BinaryLayout& layout,
                       const std::vector<std::uint32_t>& indices, std::uint32_t top) {
    tinygltf::Accessor acc;
    acc.type = TINYGLTF_TYPE_SCALAR;
    acc.count = indices.size();
    if (top < 0xFFFFu) {
        const auto& narrow = layout.narrow_indices.emplace_back(indices.begin(), indices.end());
        acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
        acc.bufferView = add_view(model, layout, narrow.data(), narrow.size() * 2,
                                  TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    } else {
        acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        acc.bufferView = add_view(model, layout, indices.data(), indices.size() * 4,
                                  TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    }
    model.accessors.push_back(acc);
    return static_cast<int>(model.accessors.size() - 1);
}

// The model with an empty buffer; `layout` receives the buffer's pieces.
tinygltf::Model make_model(const core::MeshBuffers& mesh, std::uint32_t largest_index,
                           const GltfWriteOptions& opts, detail::BinaryLayout& layout) {
    tinygltf::Model model = detail::empty_model();
    tinygltf::Primitive prim = detail::add_primitive(model, layout, mesh, largest_index);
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
    // Otherwise tinygltf serializes the model with the buffer left empty, and the data goes
    // from our arrays straight into the file: this saves the three copies of it that
    // tinygltf's writers make (and its file writer would write a sidecar under its final name,
    // defeating the atomic rename). The buffer's byteLength and uri are set here.
    auto doc = nlohmann::json::parse(serialize(model, false, path));
    auto& buffer = doc.at("buffers").at(0);
    buffer["byteLength"] = layout.size;
    buffer.erase("uri");
    if (container == Container::glb) {
        std::string text = doc.dump();
        text.append((4 - text.size() % 4) % 4, ' ');  // the JSON chunk is padded with spaces
        const std::size_t total = 12 + 8 + text.size() + 8 + layout.size;
        write_file(temps.make(path), path, [&](std::ostream& out) {
            out.write("glTF", 4);
            put_le32(out, 2);
            put_le32(out, static_cast<std::uint32_t>(total));
            put_le32(out, static_cast<std::uint32_t>(text.size()));
            put_le32(out, 0x4E4F534Au);  // "JSON"
            out << text;
            put_le32(out, static_cast<std::uint32_t>(layout.size));
            put_le32(out, 0x004E4942u);  // "BIN\0"
            layout.write(out);
        });
    } else {
        const fs::path bin = fs::path(path).replace_extension(".bin");
        buffer["uri"] = uri_encode(bin.filename().string());
        const std::string text = doc.dump(2) + "\n";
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

}  // namespace subdivkit::io
