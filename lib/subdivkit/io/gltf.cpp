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
    out.file_bytes = static_cast<std::size_t>(fs::file_size(path, ec));
    if (ec) core::fail<core::IOError>(who, ": ", path, ": ", ec.message());

    // The container is told by the content, not the extension: GLB starts with "glTF".
    char magic[4] = {};
    {
        std::ifstream in(path, std::ios::binary);
        if (!in) core::fail<core::IOError>(who, ": ", path, ": cannot open: ", std::strerror(errno));
        in.read(magic, 4);
    }
    tinygltf::TinyGLTF gltf;
    // Geometry only: images are neither decoded nor required to exist.
    gltf.SetImageLoader(
        [](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*,
           int, void*) { return true; },
        nullptr);
    std::string err, warn;
    bool ok = false;
    if (std::string_view(magic, 4) == "glTF")
        ok = gltf.LoadBinaryFromFile(&out.model, &err, &warn, path.string());
    else
        ok = gltf.LoadASCIIFromFile(&out.model, &err, &warn, path.string());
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

    void primitive(const tinygltf::Primitive& prim, const Mat4& world, const std::string& what) {
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES) return;  // points, lines, strips: not triangles
        const auto pos_it = prim.attributes.find("POSITION");
        if (pos_it == prim.attributes.end())
            core::fail<core::IOError>("read_gltf: ", path, ": ", what, " has no POSITION");
        auto positions = read_vec3(model, pos_it->second, path, what + " POSITION");
        const std::size_t nv = positions.size() / 3;
        std::vector<float> normals;
        if (const auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
            normals = read_vec3(model, it->second, path, what + " NORMAL");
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

GltfMesh read_model(const tinygltf::Model& model, const fs::path& path) {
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
    if (out.buffers.triangle_count() == 0)
        core::fail<core::IOError>("read_gltf: ", path, ": the file holds no triangles");
    if (walk.normals_seen && walk.normals_missing)
        core::fail<core::IOError>("read_gltf: ", path,
                                  ": some triangle primitives have normals and some do not");
    return out;
}

}  // namespace

GltfMesh read_gltf_mesh(const fs::path& path) { return read_model(load(path, "read_gltf").model, path); }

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

    // Counts and bounds of what read_gltf would return (default scene, transforms applied).
    const GltfMesh mesh = read_model(model, path);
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
