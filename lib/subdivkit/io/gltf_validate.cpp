// load_model: a glTF file checked against the specification before tinygltf parses it.
//
// tinygltf trusts much of what a file says (GLB chunk lengths, URIs, counts), so every file is
// checked here first, against the glTF 2.0 specification (Khronos, 2021: §4.4 GLB layout, §3.6
// buffers, views and accessors, §2.8 URIs): a clear message naming the file and the problem,
// and no number in a file can make the reader allocate beyond the caps below or read outside a
// buffer.

#include "subdivkit/io/gltf_model.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "subdivkit/core/error.h"

namespace subdivkit::io::detail {

namespace fs = std::filesystem;

namespace {

// Extensions that compress geometry; a file that requires one cannot be read here. Any other
// required extension (KHR_mesh_quantization is read; material and texture extensions do not
// change the triangles) is read past and listed by `subdivkit info`.
void check_required_extensions(const tinygltf::Model& model, const fs::path& path,
                               const char* who) {
    static constexpr std::string_view geometry[] = {
        "KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_meshopt_compression"};
    for (const auto& ext : model.extensionsRequired)
        if (std::find(std::begin(geometry), std::end(geometry), ext) != std::end(geometry))
            core::fail<core::IOError>(who, ": ", path, ": requires the extension ", ext,
                                      ", which this reader does not support");
}

/// No file (.gltf, .glb or external buffer) larger than this is read, nor any size it states.
constexpr std::uint64_t kMaxFileBytes = std::uint64_t{2} << 30;  // 2 GiB
/// Accessor element counts above this are rejected (uint32 indices address no more).
constexpr std::uint64_t kMaxCount = 0xFFFFFFFFull;

using Json = nlohmann::json;

template <class... Parts>
[[noreturn]] void unreadable(const char* who, const fs::path& path, Parts&&... parts) {
    core::fail<core::IOError>(who, ": ", path,
                              ": not a readable glTF file: ", std::forward<Parts>(parts)...);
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
        core::fail<core::IOError>(who, ": ", file_for_errors, ": cannot read ", path.filename(),
                                  ": ", std::strerror(errno));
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
            unreadable(who, path, "GLB chunk ", index, " says ", chunk_length, " bytes but only ",
                       file.size() - at - 8, " follow (truncated)");
        if (chunk_length % 4 != 0)
            unreadable(who, path, "GLB chunk ", index, " length ", chunk_length,
                       " is not a multiple of 4");
        const std::string_view data = file.substr(at + 8, chunk_length);
        constexpr std::uint32_t kJson = 0x4E4F534A, kBin = 0x004E4942;
        if (index == 0 && type != kJson)
            unreadable(who, path, "the first GLB chunk is not JSON (type 0x", std::hex, type, ")");
        if (index == 0) out.json = data;
        else if (type == kJson)
            unreadable(who, path, "GLB chunk ", index, " is a second JSON chunk");
        else if (type == kBin && index == 1) out.bin = data;
        else if (type == kBin)
            unreadable(who, path, "GLB chunk ", index, " is a BIN chunk, allowed only second");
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
        unreadable(who, path, where, ".", key, " = ", it->dump(), " is not an integer in [0, ", max,
                   "]");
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
    static constexpr std::pair<std::string_view, int> types[] = {{"SCALAR", 1}, {"VEC2", 2},
                                                                 {"VEC3", 3},   {"VEC4", 4},
                                                                 {"MAT2", 4},   {"MAT3", 9},
                                                                 {"MAT4", 16}};
    for (const auto& [name, n] : types)
        if (name == type) return size * static_cast<std::uint64_t>(n);
    return 0;
}

// The document's structure, every reference and every stated size, before tinygltf sees it.
void check_document(const Json& doc, std::optional<std::string_view> bin, bool glb, const char* who,
                    const fs::path& path) {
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
            unreadable(who, path, where, ".", key, " = ", it->dump(), " refers to no ", target_name,
                       " (there are ", n, ")");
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
            if (!bin)
                unreadable(who, path, where, " refers to the GLB's BIN chunk, which is missing");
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
                unreadable(who, path, where, ".uri holds ", decoded, " bytes, byteLength says ",
                           length);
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
        if (fs::exists(file, ec) &&
            (!fs::is_regular_file(file, ec) || fs::file_size(file, ec) > kMaxFileBytes))
            unreadable(who, path, where, ".uri '", u,
                       "' is not a regular file within the size cap");
    }
    std::vector<std::pair<std::uint64_t, std::uint64_t>> view_bytes;  // length, stride (0 = packed)
    for (std::size_t i = 0; views && i < views->size(); ++i) {
        const auto& v = (*views)[i];
        const std::string where = "bufferViews[" + std::to_string(i) + "]";
        const auto buffer = *index_field(v, "buffer", where, kMaxCount, who, path, true);
        if (buffer >= buffer_bytes.size())
            unreadable(who, path, where, ".buffer = ", buffer, " refers to no buffer (there are ",
                       buffer_bytes.size(), ")");
        const auto offset =
            index_field(v, "byteOffset", where, kMaxFileBytes, who, path).value_or(0);
        const auto length = *index_field(v, "byteLength", where, kMaxFileBytes, who, path, true);
        const auto stride = index_field(v, "byteStride", where, 252, who, path).value_or(0);
        if (v.contains("byteStride") && (stride < 4 || stride % 4 != 0))
            unreadable(who, path, where, ".byteStride ", stride,
                       " is not a multiple of 4 in [4, 252]");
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
        const auto offset =
            index_field(a, "byteOffset", where, kMaxFileBytes, who, path).value_or(0);
        const auto component = *index_field(a, "componentType", where, kMaxCount, who, path, true);
        const auto type = a.find("type");
        if (type == a.end() || !type->is_string())
            unreadable(who, path, where, ".type is missing or not a string");
        const auto bytes = element_bytes(component, type->get<std::string>());
        if (bytes == 0)
            unreadable(who, path, where, ": componentType ", component, " with type ", type->dump(),
                       " is not a glTF accessor type");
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

}  // namespace

LoadedModel load_model(const fs::path& path, const char* who) {
    std::error_code ec;
    if (!fs::exists(path, ec)) core::fail<core::IOError>(who, ": ", path, ": no such file");
    if (!fs::is_regular_file(path, ec))
        core::fail<core::IOError>(who, ": ", path, ": not a regular file");
    LoadedModel out;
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
        doc = Json::parse(
            chunks.json.begin(), chunks.json.end(), [&](int depth, Json::parse_event_t, Json&) {
                if (depth > max_depth)
                    unreadable(who, path, "the JSON nests deeper than ", max_depth, " levels");
                return true;
            });
    } catch (const Json::exception& e) {
        unreadable(who, path, "invalid JSON: ", e.what());
    }
    check_document(doc, chunks.bin, glb, who, path);

    tinygltf::TinyGLTF gltf;
    // Geometry only: images are neither decoded nor required to exist.
    gltf.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int,
                           const unsigned char*, int, void*) { return true; },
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

}  // namespace subdivkit::io::detail
