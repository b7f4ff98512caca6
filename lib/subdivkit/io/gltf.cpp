// glTF 2.0 export and import through tinygltf (the only file of the toolkit that includes
// tiny_gltf.h).
//
// Based on: the glTF 2.0 specification (Khronos, 2021), §3.6 (buffers, accessors, alignment),
// §3.7.2 (meshes: attribute semantics, indices, primitive restart), §3.9 (materials) and
// Appendix B (BRDF: alpha = roughness^2); KHR_materials_specular; Walter, Marschner, Li,
// Torrance, "Microfacet Models for Refraction through Rough Surfaces", EGSR 2007, §5.2 (eq. 30:
// Blinn-Phong exponent n and Beckmann width alpha_b are related by n = 2 / alpha_b^2 - 2).
//
// Layout of what we write: one buffer holding POSITION (float32 vec3), then NORMAL (float32
// vec3, if any), then the indices (uint16 when every index is below 65535, else uint32), each
// in its own buffer view starting on a 4-byte boundary; one mesh with one triangle primitive,
// one node, one scene, and one material.
//
// Material mapping (the Phong values themselves are kept in material.extras.phong, so our own
// reader gets them back exactly; the PBR fields are for every other viewer):
//   baseColorFactor     = (kd, 1)
//   metallicFactor      = 0                 a Phong material is a dielectric with a highlight
//   roughnessFactor     = (2 / (n + 2))^(1/4)
//                         Walter et al. give the Beckmann width alpha_b = sqrt(2 / (n + 2)) for
//                         a Blinn-Phong exponent n; glTF squares its roughness to get alpha, so
//                         roughness = sqrt(alpha_b). n = 0 gives 1, n = 32 gives 0.49,
//                         n = 1000 gives 0.21.
//   KHR_materials_specular.specularColorFactor = ks, specularFactor = 1
//   emissiveFactor      = ke
//   ka has no PBR counterpart (ambient light comes from the environment) and lives only in
//   extras.

#include "subdivkit/io/gltf.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <span>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "subdivkit/core/error.h"

#ifndef SUBDIVKIT_VERSION
#error "SUBDIVKIT_VERSION must be defined by the build (see lib/CMakeLists.txt)"
#endif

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

// ---------------------------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------------------------

void check_writable(const core::MeshBuffers& mesh, const fs::path& path) {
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
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        if (!std::isfinite(mesh.positions[i]))
            core::fail<core::InvalidInput>("write_gltf: ", path, ": vertex ", i / 3,
                                           " has a non-finite coordinate");
    for (std::size_t v = 0; v < mesh.normals.size() / 3; ++v) {
        const float* n = &mesh.normals[3 * v];
        const double len = std::sqrt(double{n[0]} * n[0] + double{n[1]} * n[1] +
                                     double{n[2]} * n[2]);
        // glTF requires unit normals (the Khronos validator reports ACCESSOR_VECTOR3_NON_UNIT);
        // float rounding of a unit double vector is far inside this tolerance.
        if (!std::isfinite(len) || std::abs(len - 1.0) > 1e-4)
            core::fail<core::InvalidInput>("write_gltf: ", path, ": normal ", v, " has length ",
                                           len, ", glTF needs unit normals");
    }
    for (std::size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= mesh.vertex_count())
            core::fail<core::InvalidInput>("write_gltf: ", path, ": index ", i, " of triangle ",
                                           i / 3, " is ", mesh.indices[i], " but there are only ",
                                           mesh.vertex_count(), " vertices");
}

void check_material(const PhongMaterial& m, const fs::path& path) {
    const std::pair<const char*, const OpenMesh::Vec3d*> colours[] = {
        {"ka", &m.ka}, {"kd", &m.kd}, {"ks", &m.ks}, {"ke", &m.ke}};
    for (const auto& [name, c] : colours)
        for (int k = 0; k < 3; ++k)
            if (!((*c)[k] >= 0.0 && (*c)[k] <= 1.0))
                core::fail<core::InvalidInput>("write_gltf: ", path, ": material ", name, "[", k,
                                               "] = ", (*c)[k], " is outside [0, 1]");
    if (!(m.shininess >= 0.0) || !std::isfinite(m.shininess))
        core::fail<core::InvalidInput>("write_gltf: ", path, ": material shininess ",
                                       m.shininess, " is not a non-negative number");
}

// The binary buffer as pieces laid end to end, each starting on a 4-byte boundary. The pieces
// point into the caller's arrays, so the data is written to the file without being copied
// (only narrowed indices get an array of their own).
struct BinaryLayout {
    struct Piece {
        const void* data;
        std::size_t bytes;
    };
    std::vector<Piece> pieces;
    std::vector<std::uint16_t> narrow_indices;
    std::size_t size = 0;  // a multiple of 4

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

int add_view(tinygltf::Model& model, BinaryLayout& layout, const void* bytes, std::size_t size,
             int target) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = layout.add(bytes, size);
    view.byteLength = size;
    view.target = target;
    model.bufferViews.push_back(view);
    return static_cast<int>(model.bufferViews.size() - 1);
}

// A float vec3 accessor with min/max taken from the float values themselves.
int add_vec3_accessor(tinygltf::Model& model, BinaryLayout& layout, const std::vector<float>& xyz) {
    tinygltf::Accessor acc;
    acc.bufferView = add_view(model, layout, xyz.data(), xyz.size() * sizeof(float),
                              TINYGLTF_TARGET_ARRAY_BUFFER);
    acc.componentType = kComponentFloat;
    acc.type = TINYGLTF_TYPE_VEC3;
    acc.count = xyz.size() / 3;
    std::array<float, 3> lo{xyz[0], xyz[1], xyz[2]}, hi = lo;
    for (std::size_t i = 0; i < xyz.size(); i += 3)
        for (std::size_t k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], xyz[i + k]);
            hi[k] = std::max(hi[k], xyz[i + k]);
        }
    acc.minValues.assign(lo.begin(), lo.end());
    acc.maxValues.assign(hi.begin(), hi.end());
    model.accessors.push_back(acc);
    return static_cast<int>(model.accessors.size() - 1);
}

// uint16 when every index is below 65535 (uint16's primitive-restart value), else uint32.
int add_index_accessor(tinygltf::Model& model, BinaryLayout& layout,
                       const std::vector<std::uint32_t>& indices) {
    const std::uint32_t largest = *std::max_element(indices.begin(), indices.end());
    tinygltf::Accessor acc;
    acc.type = TINYGLTF_TYPE_SCALAR;
    acc.count = indices.size();
    if (largest < 0xFFFFu) {
        layout.narrow_indices.assign(indices.begin(), indices.end());
        acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
        acc.bufferView = add_view(model, layout, layout.narrow_indices.data(),
                                  layout.narrow_indices.size() * 2,
                                  TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    } else {
        acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        acc.bufferView = add_view(model, layout, indices.data(), indices.size() * 4,
                                  TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    }
    model.accessors.push_back(acc);
    return static_cast<int>(model.accessors.size() - 1);
}

tinygltf::Value vec3_value(const OpenMesh::Vec3d& v) {
    return tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(v[0]), tinygltf::Value(v[1]),
                                                  tinygltf::Value(v[2])});
}

tinygltf::Material make_material(const PhongMaterial& m) {
    tinygltf::Material mat;
    mat.name = "phong";
    mat.pbrMetallicRoughness.baseColorFactor = {m.kd[0], m.kd[1], m.kd[2], 1.0};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = phong_roughness(m.shininess);
    mat.emissiveFactor = {m.ke[0], m.ke[1], m.ke[2]};
    mat.extensions["KHR_materials_specular"] = tinygltf::Value(tinygltf::Value::Object{
        {"specularFactor", tinygltf::Value(1.0)}, {"specularColorFactor", vec3_value(m.ks)}});
    mat.extras = tinygltf::Value(tinygltf::Value::Object{
        {"phong", tinygltf::Value(tinygltf::Value::Object{{"ka", vec3_value(m.ka)},
                                                          {"kd", vec3_value(m.kd)},
                                                          {"ks", vec3_value(m.ks)},
                                                          {"shininess", tinygltf::Value(m.shininess)},
                                                          {"ke", vec3_value(m.ke)}})}});
    return mat;
}

// The model with an empty buffer; `layout` receives the buffer's pieces.
tinygltf::Model make_model(const core::MeshBuffers& mesh, const GltfWriteOptions& opts,
                           BinaryLayout& layout) {
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "subdivkit " SUBDIVKIT_VERSION;

    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = add_vec3_accessor(model, layout, mesh.positions);
    if (mesh.has_normals())
        prim.attributes["NORMAL"] = add_vec3_accessor(model, layout, mesh.normals);
    prim.indices = add_index_accessor(model, layout, mesh.indices);
    if (opts.material) {
        model.materials.push_back(make_material(*opts.material));
        model.extensionsUsed.push_back("KHR_materials_specular");
        prim.material = 0;
    }
    model.buffers.emplace_back();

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
        core::fail<core::IOError>("write_gltf: ", failed, ": cannot move the temporary file into "
                                  "place: ", why);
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
        core::fail<core::IOError>("write_gltf: ", path, ": writing ", tmp.filename(), " failed: ",
                                  std::strerror(errno));
}

}  // namespace

double phong_roughness(double shininess) {
    return std::sqrt(std::sqrt(2.0 / (std::max(shininess, 0.0) + 2.0)));
}

void write_gltf(const fs::path& path, const core::MeshBuffers& mesh, const GltfWriteOptions& opts) {
    static_assert(std::endian::native == std::endian::little,
                  "glTF buffers are little-endian; this writer copies memory as it is");
    const Container container = container_for(path);
    if (path.filename().empty() || path.stem().empty())
        core::fail<core::InvalidInput>("write_gltf: ", path, ": not a file name");
    check_writable(mesh, path);
    if (opts.material) check_material(*opts.material, path);

    BinaryLayout layout;
    tinygltf::Model model = make_model(mesh, opts, layout);
    if (container == Container::glb && layout.size > std::numeric_limits<std::uint32_t>::max() - (1u << 20))
        core::fail<core::InvalidInput>("write_gltf: ", path, ": ", layout.size,
                                       " bytes of data do not fit in a GLB file (4 GiB)");

    TempFiles temps;
    if (container == Container::gltf && opts.embed_buffers) {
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

// ---------------------------------------------------------------------------------------------
// Reading
// ---------------------------------------------------------------------------------------------

namespace {

// Extensions that change how geometry is stored; a file that requires one cannot be read here.
void check_required_extensions(const tinygltf::Model& model, const fs::path& path, const char* who) {
    static constexpr std::string_view geometry[] = {
        "KHR_draco_mesh_compression", "KHR_mesh_quantization", "EXT_meshopt_compression"};
    for (const auto& ext : model.extensionsRequired)
        if (std::find(std::begin(geometry), std::end(geometry), ext) != std::end(geometry))
            core::fail<core::IOError>(who, ": ", path, ": requires the extension ", ext,
                                      ", which this reader does not support");
}

// ---- Validation before tinygltf parses --------------------------------------------------------
// tinygltf trusts much of what a file says (GLB chunk lengths, URIs, counts), so every file is
// checked here first, against the glTF 2.0 specification (§4.4 GLB layout, §3.6 buffers, views
// and accessors, §2.8 URIs): a clear message naming the file and the problem, and no number in
// a file can make the reader allocate beyond the caps below or read outside a buffer.

/// No file (.gltf, .glb or external buffer) larger than this is read, nor any size it states.
constexpr std::uint64_t kMaxFileBytes = std::uint64_t{2} << 30;  // 2 GiB
/// Accessor element counts above this are rejected (uint32 indices address no more).
constexpr std::uint64_t kMaxCount = 0xFFFFFFFFull;

using Json = nlohmann::json;

template <class... Parts>
[[noreturn]] void unreadable(const char* who, const fs::path& path, Parts&&... parts) {
    core::fail<core::IOError>(who, ": ", path, ": not a readable glTF file: ",
                              std::forward<Parts>(parts)...);
}

std::uint32_t le32(std::string_view bytes, std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k)
        v = v << 8 | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(k)]);
    return v;
}

std::string read_capped(const fs::path& path, const char* who, const fs::path& file_for_errors) {
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (ec) core::fail<core::IOError>(who, ": ", file_for_errors, ": ", path, ": ", ec.message());
    if (size > kMaxFileBytes)
        unreadable(who, file_for_errors, path.filename(), " has ", size,
                   " bytes, over the reader's cap of ", kMaxFileBytes);
    std::string bytes(static_cast<std::size_t>(size), '\0');
    std::ifstream in(path, std::ios::binary);
    if (!in || !in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
        core::fail<core::IOError>(who, ": ", file_for_errors, ": cannot read ", path.filename(), ": ",
                                  std::strerror(errno));
    return bytes;
}

struct GlbChunks {
    std::string_view json;
    std::optional<std::string_view> bin;
};

// The GLB container (§4.4): 12-byte header, a JSON chunk, an optional BIN chunk, then chunks of
// other types, which readers must skip. Every length is checked against the bytes present.
GlbChunks split_glb(std::string_view file, const char* who, const fs::path& path) {
    if (file.size() < 12)
        unreadable(who, path, "the GLB header is truncated (", file.size(), " of 12 bytes)");
    const std::uint32_t version = le32(file, 4), length = le32(file, 8);
    if (version != 2) unreadable(who, path, "GLB version ", version, " (only version 2 exists)");
    if (length > file.size())
        unreadable(who, path, "the GLB header says ", length, " bytes but the file has ",
                   file.size(), " (truncated)");
    if (length < file.size())
        unreadable(who, path, "the GLB header says ", length, " bytes but the file has ",
                   file.size(), " (trailing bytes)");
    GlbChunks out;
    std::size_t at = 12;
    for (int index = 0; at < file.size(); ++index) {
        if (file.size() - at < 8)
            unreadable(who, path, "GLB chunk ", index, " at byte ", at, " is truncated (",
                       file.size() - at, " of 8 header bytes)");
        const std::uint32_t chunk_length = le32(file, at), type = le32(file, at + 4);
        if (chunk_length > file.size() - at - 8)
            unreadable(who, path, "GLB chunk ", index, " says ", chunk_length,
                       " bytes but only ", file.size() - at - 8, " follow (truncated)");
        if (chunk_length % 4 != 0)
            unreadable(who, path, "GLB chunk ", index, " length ", chunk_length,
                       " is not a multiple of 4");
        const std::string_view data = file.substr(at + 8, chunk_length);
        constexpr std::uint32_t kJson = 0x4E4F534A, kBin = 0x004E4942;
        if (index == 0 && type != kJson)
            unreadable(who, path, "the first GLB chunk is not JSON (type 0x", std::hex, type, ")");
        if (index == 0) out.json = data;
        else if (type == kJson) unreadable(who, path, "GLB chunk ", index, " is a second JSON chunk");
        else if (type == kBin && index == 1) out.bin = data;
        else if (type == kBin) unreadable(who, path, "GLB chunk ", index, " is a BIN chunk, allowed only second");
        at += 8 + std::size_t{chunk_length};
    }
    if (at == 12) unreadable(who, path, "the GLB has no JSON chunk");
    return out;
}

// An unsigned integer field, checked before tinygltf converts it to its own types.
std::optional<std::uint64_t> index_field(const Json& obj, const char* key, const std::string& where,
                                         std::uint64_t max, const char* who, const fs::path& path,
                                         bool required = false) {
    const auto it = obj.find(key);
    if (it == obj.end()) {
        if (required) unreadable(who, path, where, " has no ", key);
        return std::nullopt;
    }
    const bool ok = it->is_number_unsigned() ||
                    (it->is_number_integer() && it->get<std::int64_t>() >= 0);
    if (!ok || it->get<std::uint64_t>() > max)
        unreadable(who, path, where, ".", key, " = ", it->dump(), " is not an integer in [0, ", max, "]");
    return it->get<std::uint64_t>();
}

const Json* array_field(const Json& doc, const char* key, const char* who, const fs::path& path) {
    const auto it = doc.find(key);
    if (it == doc.end()) return nullptr;
    if (!it->is_array()) unreadable(who, path, key, " is not an array");
    for (std::size_t i = 0; i < it->size(); ++i)
        if (!(*it)[i].is_object()) unreadable(who, path, key, "[", i, "] is not an object");
    return &*it;
}

bool is_base64(unsigned char c) { return std::isalnum(c) || c == '+' || c == '/'; }

// A data URI tinygltf decodes: "data:<type>;base64,<payload>". Returns the decoded size.
std::uint64_t check_data_uri(std::string_view uri, const std::string& where, bool image,
                             const char* who, const fs::path& path) {
    static constexpr std::string_view buffer_types[] = {"application/octet-stream",
                                                        "application/gltf-buffer"};
    static constexpr std::string_view image_types[] = {"image/png", "image/jpeg", "image/bmp",
                                                       "image/gif"};
    const auto comma = uri.find(',');
    const std::string_view header = uri.substr(5, comma == std::string_view::npos ? 0 : comma - 5);
    constexpr std::string_view kBase64 = ";base64";
    if (comma == std::string_view::npos || header.size() < kBase64.size() ||
        header.substr(header.size() - kBase64.size()) != kBase64)
        unreadable(who, path, where, ": malformed data URI (expected data:<type>;base64,<data>)");
    const std::string_view type = header.substr(0, header.size() - kBase64.size());
    bool known = false;
    for (auto t : image ? std::span<const std::string_view>(image_types)
                        : std::span<const std::string_view>(buffer_types))
        known = known || t == type;
    if (!known) unreadable(who, path, where, ": malformed data URI (media type '", type, "')");
    const std::string_view data = uri.substr(comma + 1);
    std::size_t pad = 0;
    for (std::size_t i = 0; i < data.size(); ++i) {
        const auto c = static_cast<unsigned char>(data[i]);
        if (c == '=' && i + 2 >= data.size()) {
            ++pad;
        } else if (pad > 0 || !is_base64(c)) {
            unreadable(who, path, where, ": malformed data URI (character ", i,
                       " of the base64 data is invalid)");
        }
    }
    if (data.size() % 4 != 0)
        unreadable(who, path, where, ": malformed data URI (base64 length ", data.size(),
                   " is not a multiple of 4)");
    return data.size() / 4 * 3 - pad;
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

// A URI reference to a file (§2.8): relative, inside the file's folder, percent-decoded. It is
// only ever joined to the folder and opened, never expanded through a shell.
fs::path check_file_uri(std::string_view uri, const std::string& where, const char* who,
                        const fs::path& path) {
    if (uri.empty()) unreadable(who, path, where, ": empty URI");
    // A scheme is ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":" before any '/'.
    const auto colon = uri.find(':');
    if (colon != std::string_view::npos && std::isalpha(static_cast<unsigned char>(uri[0])) &&
        uri.find_first_of("/\\?#") > colon &&
        std::all_of(uri.begin(), uri.begin() + static_cast<std::ptrdiff_t>(colon), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
        }))
        unreadable(who, path, where, ": URI '", uri, "' ",
                   colon == 1 ? "is an absolute (drive) path"
                              : "uses a scheme; only relative file paths and data URIs are read");
    std::string decoded;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] != '%') {
            decoded.push_back(uri[i]);
            continue;
        }
        const int hi = i + 2 < uri.size() ? hex_digit(uri[i + 1]) : -1;
        const int lo = hi >= 0 ? hex_digit(uri[i + 2]) : -1;
        if (lo < 0) unreadable(who, path, where, ": URI '", uri, "' has a malformed %-escape");
        decoded.push_back(static_cast<char>(hi * 16 + lo));
        i += 2;
    }
    if (decoded.find('\0') != std::string::npos)
        unreadable(who, path, where, ": URI '", uri, "' contains a NUL character");
    if (decoded[0] == '/' || decoded[0] == '\\')
        unreadable(who, path, where, ": URI '", uri, "' is an absolute path");
    for (std::size_t start = 0; start <= decoded.size();) {
        const auto end = std::min(decoded.find_first_of("/\\", start), decoded.size());
        if (decoded.compare(start, end - start, "..") == 0)
            unreadable(who, path, where, ": URI '", uri, "' escapes the file's folder (..)");
        start = end + 1;
    }
    return path.parent_path() / fs::path(decoded);
}

std::uint64_t element_bytes(std::uint64_t component_type, const std::string& type) {
    std::uint64_t size = 0;
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: size = 1; break;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: size = 2; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: size = 4; break;
        default: return 0;
    }
    static constexpr std::pair<std::string_view, int> types[] = {
        {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}};
    for (const auto& [name, n] : types)
        if (name == type) return size * static_cast<std::uint64_t>(n);
    return 0;
}

// The document's structure, every reference and every stated size, before tinygltf sees it.
void check_document(const Json& doc, std::optional<std::string_view> bin, bool glb,
                    const char* who, const fs::path& path) {
    if (!doc.is_object()) unreadable(who, path, "the JSON is not an object");
    const auto asset = doc.find("asset");
    if (asset == doc.end()) unreadable(who, path, "missing asset (required by glTF 2.0)");
    if (!asset->is_object()) unreadable(who, path, "asset is not an object");
    const auto version = asset->find("version");
    if (version == asset->end() || !version->is_string())
        unreadable(who, path, "asset.version is missing");
    if (version->get_ref<const std::string&>().rfind("2.", 0) != 0)
        unreadable(who, path, "asset.version \"", version->get_ref<const std::string&>(),
                   "\" is not 2.x");

    const Json* buffers = array_field(doc, "buffers", who, path);
    const Json* views = array_field(doc, "bufferViews", who, path);
    const Json* accessors = array_field(doc, "accessors", who, path);
    const Json* meshes = array_field(doc, "meshes", who, path);
    const Json* nodes = array_field(doc, "nodes", who, path);
    const Json* scenes = array_field(doc, "scenes", who, path);
    const Json* images = array_field(doc, "images", who, path);
    const Json* materials = array_field(doc, "materials", who, path);
    auto count = [](const Json* a) -> std::uint64_t { return a ? a->size() : 0; };
    auto ref = [&](const Json& obj, const char* key, const std::string& where, const Json* target,
                   const char* target_name) {
        const auto n = count(target);
        const auto it = obj.find(key);
        if (it == obj.end()) return;
        if (n == 0 || !it->is_number_integer() || it->get<std::int64_t>() < 0 ||
            it->get<std::uint64_t>() >= n)
            unreadable(who, path, where, ".", key, " = ", it->dump(), " refers to no ",
                       target_name, " (there are ", n, ")");
    };

    std::vector<std::uint64_t> buffer_bytes;
    for (std::size_t i = 0; buffers && i < buffers->size(); ++i) {
        const auto& b = (*buffers)[i];
        const std::string where = "buffers[" + std::to_string(i) + "]";
        const auto length = *index_field(b, "byteLength", where, kMaxFileBytes, who, path, true);
        buffer_bytes.push_back(length);
        const auto uri = b.find("uri");
        if (uri == b.end()) {
            if (!glb || i != 0)
                unreadable(who, path, where, " has no uri (only a GLB's first buffer may omit it)");
            if (!bin) unreadable(who, path, where, " refers to the GLB's BIN chunk, which is missing");
            if (bin->size() < length)
                unreadable(who, path, "the BIN chunk has ", bin->size(), " bytes, ", where,
                           ".byteLength says ", length);
            continue;
        }
        if (!uri->is_string()) unreadable(who, path, where, ".uri is not a string");
        const std::string_view u = uri->get_ref<const std::string&>();
        if (u.rfind("data:", 0) == 0) {
            const auto decoded = check_data_uri(u, where + ".uri", false, who, path);
            if (decoded < length)
                unreadable(who, path, where, ".uri holds ", decoded, " bytes, byteLength says ", length);
            continue;
        }
        const fs::path file = check_file_uri(u, where + ".uri", who, path);
        std::error_code ec;
        if (!fs::is_regular_file(file, ec))
            unreadable(who, path, where, ".uri '", u, "': no such file");
        const auto size = fs::file_size(file, ec);
        if (ec || size > kMaxFileBytes)
            unreadable(who, path, where, ".uri '", u, "' has ", size,
                       " bytes, over the reader's cap of ", kMaxFileBytes);
        if (size < length)
            unreadable(who, path, where, ".uri '", u, "' has ", size, " bytes, byteLength says ",
                       length, " (truncated)");
    }
    for (std::size_t i = 0; images && i < images->size(); ++i) {
        const auto& im = (*images)[i];
        const std::string where = "images[" + std::to_string(i) + "]";
        ref(im, "bufferView", where, views, "buffer view");
        const auto uri = im.find("uri");
        if (uri == im.end()) continue;
        if (!uri->is_string()) unreadable(who, path, where, ".uri is not a string");
        const std::string_view u = uri->get_ref<const std::string&>();
        if (u.rfind("data:", 0) == 0) {
            check_data_uri(u, where + ".uri", true, who, path);
            continue;
        }
        // Images are not decoded, but tinygltf still reads the file: it must be a small one.
        const fs::path file = check_file_uri(u, where + ".uri", who, path);
        std::error_code ec;
        if (fs::exists(file, ec) && (!fs::is_regular_file(file, ec) || fs::file_size(file, ec) > kMaxFileBytes))
            unreadable(who, path, where, ".uri '", u, "' is not a regular file within the size cap");
    }
    std::vector<std::pair<std::uint64_t, std::uint64_t>> view_bytes;  // length, stride (0 = packed)
    for (std::size_t i = 0; views && i < views->size(); ++i) {
        const auto& v = (*views)[i];
        const std::string where = "bufferViews[" + std::to_string(i) + "]";
        const auto buffer = *index_field(v, "buffer", where, kMaxCount, who, path, true);
        if (buffer >= buffer_bytes.size())
            unreadable(who, path, where, ".buffer = ", buffer, " refers to no buffer (there are ",
                       buffer_bytes.size(), ")");
        const auto offset = index_field(v, "byteOffset", where, kMaxFileBytes, who, path).value_or(0);
        const auto length = *index_field(v, "byteLength", where, kMaxFileBytes, who, path, true);
        const auto stride = index_field(v, "byteStride", where, 252, who, path).value_or(0);
        if (v.contains("byteStride") && (stride < 4 || stride % 4 != 0))
            unreadable(who, path, where, ".byteStride ", stride, " is not a multiple of 4 in [4, 252]");
        if (offset + length > buffer_bytes[buffer])  // both ≤ 2 GiB: no overflow
            unreadable(who, path, where, " (offset ", offset, ", length ", length,
                       ") runs past the end of buffers[", buffer, "] (", buffer_bytes[buffer],
                       " bytes)");
        view_bytes.emplace_back(length, stride);
    }
    for (std::size_t i = 0; accessors && i < accessors->size(); ++i) {
        const auto& a = (*accessors)[i];
        const std::string where = "accessors[" + std::to_string(i) + "]";
        const auto n = *index_field(a, "count", where, kMaxCount, who, path, true);
        const auto offset = index_field(a, "byteOffset", where, kMaxFileBytes, who, path).value_or(0);
        const auto component = *index_field(a, "componentType", where, kMaxCount, who, path, true);
        const auto type = a.find("type");
        if (type == a.end() || !type->is_string())
            unreadable(who, path, where, ".type is missing or not a string");
        const auto bytes = element_bytes(component, type->get<std::string>());
        if (bytes == 0)
            unreadable(who, path, where, ": componentType ", component, " with type ",
                       type->dump(), " is not a glTF accessor type");
        if (n == 0) unreadable(who, path, where, ".count is 0 (glTF requires at least 1)");
        ref(a, "bufferView", where, views, "buffer view");
        const auto view = index_field(a, "bufferView", where, kMaxCount, who, path);
        if (!view) continue;
        const auto [length, view_stride] = view_bytes[*view];
        const std::uint64_t stride = view_stride ? view_stride : bytes;
        if (stride < bytes)
            unreadable(who, path, where, ": byteStride ", stride, " of bufferViews[", *view,
                       "] is smaller than an element (", bytes, " bytes)");
        // n ≤ 2^32 − 1 and stride ≤ 252: the product fits 64 bits with room to spare.
        if (offset + (n - 1) * stride + bytes > length)
            unreadable(who, path, where, ": ", n, " elements of ", bytes, " bytes (stride ", stride,
                       ") from offset ", offset, " do not fit in bufferViews[", *view, "] (",
                       length, " bytes)");
    }
    for (std::size_t m = 0; meshes && m < meshes->size(); ++m) {
        const auto& mesh = (*meshes)[m];
        const auto prims = mesh.find("primitives");
        const std::string mwhere = "meshes[" + std::to_string(m) + "]";
        if (prims == mesh.end() || !prims->is_array())
            unreadable(who, path, mwhere, ".primitives is missing or not an array");
        for (std::size_t p = 0; p < prims->size(); ++p) {
            const auto& prim = (*prims)[p];
            const std::string where = mwhere + ".primitives[" + std::to_string(p) + "]";
            if (!prim.is_object()) unreadable(who, path, where, " is not an object");
            index_field(prim, "mode", where, 6, who, path);
            ref(prim, "indices", where, accessors, "accessor");
            ref(prim, "material", where, materials, "material");
            const auto attrs = prim.find("attributes");
            if (attrs == prim.end() || !attrs->is_object())
                unreadable(who, path, where, ".attributes is missing or not an object");
            for (const auto& [name, value] : attrs->items()) {
                (void)value;
                ref(*attrs, name.c_str(), where + ".attributes", accessors, "accessor");
            }
        }
    }
    for (std::size_t i = 0; nodes && i < nodes->size(); ++i) {
        const auto& node = (*nodes)[i];
        const std::string where = "nodes[" + std::to_string(i) + "]";
        ref(node, "mesh", where, meshes, "mesh");
        if (const auto children = node.find("children"); children != node.end()) {
            if (!children->is_array()) unreadable(who, path, where, ".children is not an array");
            for (const auto& c : *children)
                if (!c.is_number_integer() || c.get<std::int64_t>() < 0 ||
                    c.get<std::uint64_t>() >= count(nodes))
                    unreadable(who, path, where, ".children has ", c.dump(),
                               ", which refers to no node (there are ", count(nodes), ")");
        }
    }
    for (std::size_t i = 0; scenes && i < scenes->size(); ++i) {
        const auto& scene = (*scenes)[i];
        const std::string where = "scenes[" + std::to_string(i) + "]";
        if (const auto list = scene.find("nodes"); list != scene.end()) {
            if (!list->is_array()) unreadable(who, path, where, ".nodes is not an array");
            for (const auto& c : *list)
                if (!c.is_number_integer() || c.get<std::int64_t>() < 0 ||
                    c.get<std::uint64_t>() >= count(nodes))
                    unreadable(who, path, where, ".nodes has ", c.dump(),
                               ", which refers to no node (there are ", count(nodes), ")");
        }
    }
    ref(doc, "scene", "the document", scenes, "scene");
}

struct Loaded {
    tinygltf::Model model;
    std::size_t file_bytes = 0;
};

Loaded load(const fs::path& path, const char* who) {
    std::error_code ec;
    if (!fs::exists(path, ec))
        core::fail<core::IOError>(who, ": ", path, ": no such file");
    if (!fs::is_regular_file(path, ec))
        core::fail<core::IOError>(who, ": ", path, ": not a regular file");
    Loaded out;
    const std::string bytes = read_capped(path, who, path);
    out.file_bytes = bytes.size();

    // The container is told by the content, not the extension: GLB starts with "glTF".
    const bool glb = bytes.size() >= 4 && std::string_view(bytes).substr(0, 4) == "glTF";
    GlbChunks chunks;
    if (glb) chunks = split_glb(bytes, who, path);
    else chunks.json = bytes;
    Json doc;
    try {
        // Nesting is bounded before anything recurses over the document (tinygltf's extras
        // parser, error messages): deep brackets must be an error, not a stack overflow.
        constexpr int max_depth = 64;
        doc = Json::parse(chunks.json.begin(), chunks.json.end(),
                          [&](int depth, Json::parse_event_t, Json&) {
                              if (depth > max_depth)
                                  unreadable(who, path, "the JSON nests deeper than ", max_depth,
                                             " levels");
                              return true;
                          });
    } catch (const Json::exception& e) {
        unreadable(who, path, "invalid JSON: ", e.what());
    }
    check_document(doc, chunks.bin, glb, who, path);

    tinygltf::TinyGLTF gltf;
    // Geometry only: images are neither decoded nor required to exist.
    gltf.SetImageLoader(
        [](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*,
           int, void*) { return true; },
        nullptr);
    std::string err, warn;
    const std::string base_dir = path.parent_path().string();
    bool ok = false;
    if (glb)
        ok = gltf.LoadBinaryFromMemory(&out.model, &err, &warn,
                                       reinterpret_cast<const unsigned char*>(bytes.data()),
                                       static_cast<unsigned int>(bytes.size()), base_dir);
    else
        ok = gltf.LoadASCIIFromString(&out.model, &err, &warn, bytes.data(),
                                      static_cast<unsigned int>(bytes.size()), base_dir);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
        for (auto& c : err)
            if (c == '\n') c = ' ';
        core::fail<core::IOError>(who, ": ", path, ": not a readable glTF file: ",
                                  err.empty() ? std::string("unknown tinygltf error") : err);
    }
    check_required_extensions(out.model, path, who);
    return out;
}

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
    if (acc.type != TINYGLTF_TYPE_VEC3 || acc.componentType != kComponentFloat)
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

// Column-major 4x4, as glTF stores it.
using Mat4 = std::array<double, 16>;

constexpr Mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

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

Mat4 local_matrix(const tinygltf::Node& node, const fs::path& path, std::size_t index) {
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16)
            core::fail<core::IOError>("read_gltf: ", path, ": node ", index, " has a matrix of ",
                                      node.matrix.size(), " numbers");
        Mat4 m;
        std::copy(node.matrix.begin(), node.matrix.end(), m.begin());
        return m;
    }
    Mat4 t = identity(), r = identity(), s = identity();
    if (!node.translation.empty()) {
        if (node.translation.size() != 3)
            core::fail<core::IOError>("read_gltf: ", path, ": node ", index, " translation has ",
                                      node.translation.size(), " numbers");
        t[12] = node.translation[0];
        t[13] = node.translation[1];
        t[14] = node.translation[2];
    }
    if (!node.rotation.empty()) {
        if (node.rotation.size() != 4)
            core::fail<core::IOError>("read_gltf: ", path, ": node ", index, " rotation has ",
                                      node.rotation.size(), " numbers");
        double x = node.rotation[0], y = node.rotation[1], z = node.rotation[2],
               w = node.rotation[3];
        const double len = std::sqrt(x * x + y * y + z * z + w * w);
        if (!(len > 0))
            core::fail<core::IOError>("read_gltf: ", path, ": node ", index,
                                      " rotation is not a unit quaternion");
        x /= len, y /= len, z /= len, w /= len;
        r = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),     0,
             2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),     0,
             2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y), 0,
             0,                       0,                       0,                       1};
    }
    if (!node.scale.empty()) {
        if (node.scale.size() != 3)
            core::fail<core::IOError>("read_gltf: ", path, ": node ", index, " scale has ",
                                      node.scale.size(), " numbers");
        s[0] = node.scale[0];
        s[5] = node.scale[1];
        s[10] = node.scale[2];
    }
    return multiply(t, multiply(r, s));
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

std::optional<OpenMesh::Vec3d> value_vec3(const tinygltf::Value& v) {
    if (!v.IsArray() || v.ArrayLen() != 3) return std::nullopt;
    OpenMesh::Vec3d out;
    for (int k = 0; k < 3; ++k) {
        const auto& e = v.Get(k);
        if (!e.IsNumber()) return std::nullopt;
        out[k] = e.GetNumberAsDouble();
    }
    return out;
}

std::optional<PhongMaterial> phong_from_extras(const tinygltf::Material& mat) {
    if (!mat.extras.IsObject() || !mat.extras.Has("phong")) return std::nullopt;
    const auto& p = mat.extras.Get("phong");
    if (!p.IsObject()) return std::nullopt;
    PhongMaterial out;
    const std::pair<const char*, OpenMesh::Vec3d*> colours[] = {
        {"ka", &out.ka}, {"kd", &out.kd}, {"ks", &out.ks}, {"ke", &out.ke}};
    for (const auto& [name, dst] : colours) {
        if (!p.Has(name)) return std::nullopt;
        const auto v = value_vec3(p.Get(name));
        if (!v) return std::nullopt;
        *dst = *v;
    }
    if (!p.Has("shininess") || !p.Get("shininess").IsNumber()) return std::nullopt;
    out.shininess = p.Get("shininess").GetNumberAsDouble();
    return out;
}

struct Walk {
    const tinygltf::Model& model;
    const fs::path& path;
    GltfMesh& out;
    std::vector<char> visiting;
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

    void node(int index, const Mat4& parent) {
        if (index < 0 || static_cast<std::size_t>(index) >= model.nodes.size())
            core::fail<core::IOError>("read_gltf: ", path, ": node ", index, " does not exist (",
                                      model.nodes.size(), " nodes)");
        const auto i = static_cast<std::size_t>(index);
        if (visiting[i])
            core::fail<core::IOError>("read_gltf: ", path, ": node ", index,
                                      " is its own ancestor (the node graph has a cycle)");
        visiting[i] = 1;
        const auto& n = model.nodes[i];
        const Mat4 world = multiply(parent, local_matrix(n, path, i));
        if (n.mesh >= 0) {
            if (static_cast<std::size_t>(n.mesh) >= model.meshes.size())
                core::fail<core::IOError>("read_gltf: ", path, ": node ", index, " refers to mesh ",
                                          n.mesh, " of ", model.meshes.size());
            const auto& mesh = model.meshes[static_cast<std::size_t>(n.mesh)];
            for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
                primitive(mesh.primitives[p], world,
                          "mesh " + std::to_string(n.mesh) + " primitive " + std::to_string(p));
        }
        for (int child : n.children) node(child, world);
        visiting[i] = 0;
    }
};

}  // namespace

namespace {

// `require_triangles`: a file without any is an error (read_gltf) or just empty (summaries).
GltfMesh read_model(const tinygltf::Model& model, const fs::path& path, bool require_triangles) {
    GltfMesh out;
    Walk walk{model, path, out, std::vector<char>(model.nodes.size(), 0)};
    if (!model.scenes.empty()) {
        const int s = model.defaultScene >= 0 ? model.defaultScene : 0;
        if (static_cast<std::size_t>(s) >= model.scenes.size())
            core::fail<core::IOError>("read_gltf: ", path, ": default scene ", s,
                                      " does not exist (", model.scenes.size(), " scenes)");
        for (int n : model.scenes[static_cast<std::size_t>(s)].nodes) walk.node(n, identity());
    } else {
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

}  // namespace

GltfMesh read_gltf_mesh(const fs::path& path) {
    return read_model(load(path, "read_gltf").model, path, true);
}

core::MeshBuffers read_gltf(const fs::path& path) { return read_gltf_mesh(path).buffers; }

GltfSummary summarize_gltf(const fs::path& path) {
    const Loaded loaded = load(path, "summarize_gltf");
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
    const GltfMesh mesh = read_model(model, path, false);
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
                t = component_name(model.accessors[static_cast<std::size_t>(p.indices)].componentType);
            if (std::find(types.begin(), types.end(), t) == types.end()) types.push_back(t);
        }
    for (const auto& t : types) s.index_type += (s.index_type.empty() ? "" : ", ") + t;
    if (s.index_type.empty()) s.index_type = "none";
    return s;
}

}  // namespace subdivkit::io
