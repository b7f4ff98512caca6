#include "subdivkit/io/gltf.h"
#include "subdivkit/io/gltf_material.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/normals/analytic.h"
#include "subdivkit/normals/face_average.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/subdiv/subdivide.h"

#include <gtest/gtest.h>

#include "support/test_dirs.h"
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

// Files that must pass the Khronos glTF-Validator go under SUBDIVKIT_GLTF_OUT (the ctest test
// gltf_validate checks them all); deliberately broken files and failure cases use a scratch
// folder beside it.
#ifndef SUBDIVKIT_GLTF_OUT
#error "SUBDIVKIT_GLTF_OUT must name the folder for validated glTF output"
#endif

using namespace subdivkit;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

/// A fresh folder for this test's validated files.
fs::path out_dir() { return test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT) / "io"); }

/// A fresh folder for this test's files that are not meant to be valid glTF.
fs::path scratch_dir() {
    const fs::path dir = fs::path(SUBDIVKIT_GLTF_OUT).parent_path() / "gltf_scratch" / "io" /
                         test::current_test_name();
    std::error_code ec;
    fs::permissions(dir, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

std::string slurp(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spill(const fs::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::uint32_t le32(const std::string& b, std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k)
        v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(k)]);
    return v;
}

/// The glTF JSON of a file, parsed here with nlohmann (not tinygltf), and the GLB BIN chunk.
struct Parsed {
    json doc;
    std::string bin;  // GLB only
};

Parsed parse_file(const fs::path& path) {
    const std::string bytes = slurp(path);
    Parsed p;
    if (bytes.compare(0, 4, "glTF") == 0) {
        EXPECT_EQ(le32(bytes, 4), 2u) << "GLB version";
        EXPECT_EQ(le32(bytes, 8), bytes.size()) << "GLB length field";
        EXPECT_EQ(bytes.size() % 4, 0u);
        const std::uint32_t json_len = le32(bytes, 12);
        EXPECT_EQ(le32(bytes, 16), 0x4E4F534Au) << "first chunk is JSON";
        EXPECT_EQ(json_len % 4, 0u);
        p.doc = json::parse(bytes.substr(20, json_len));
        const std::size_t bin_at = 20 + json_len;
        if (bin_at < bytes.size()) {
            const std::uint32_t bin_len = le32(bytes, bin_at);
            EXPECT_EQ(le32(bytes, bin_at + 4), 0x004E4942u) << "second chunk is BIN";
            EXPECT_EQ(bin_len % 4, 0u);
            p.bin = bytes.substr(bin_at + 8, bin_len);
        }
    } else {
        p.doc = json::parse(bytes);
    }
    return p;
}

/// A base solid refined onto the unit sphere with analytic (indexed) or flat (unwelded) normals.
core::MeshBuffers sphere(shapes::Base base, subdiv::Scheme scheme, int level, bool flat = false,
                         double radius = 1.0) {
    auto mesh = shapes::make_solid(base);
    for (auto v : mesh.vertices()) mesh.set_point(v, mesh.point(v) * radius);
    const subdiv::SphereProjection proj(core::Sphere{{0, 0, 0}, radius});
    subdiv::subdivide(mesh, scheme, level, proj);
    if (flat) return core::to_unwelded_buffers(mesh, normals::face_normals(mesh));
    return core::to_indexed_buffers(mesh, normals::analytic_normals(mesh, proj));
}

/// An (nx × ny)-vertex grid in the z = 0 plane with +z normals: nx·ny vertices, all used.
core::MeshBuffers grid(std::uint32_t nx, std::uint32_t ny) {
    core::MeshBuffers b;
    for (std::uint32_t j = 0; j < ny; ++j)
        for (std::uint32_t i = 0; i < nx; ++i) {
            b.positions.insert(b.positions.end(),
                               {static_cast<float>(i), static_cast<float>(j), 0.f});
            b.normals.insert(b.normals.end(), {0.f, 0.f, 1.f});
        }
    for (std::uint32_t j = 0; j + 1 < ny; ++j)
        for (std::uint32_t i = 0; i + 1 < nx; ++i) {
            const std::uint32_t a = j * nx + i, c = a + nx;
            b.indices.insert(b.indices.end(), {a, a + 1, c + 1, a, c + 1, c});
        }
    return b;
}

void expect_same_buffers(const core::MeshBuffers& a, const core::MeshBuffers& b) {
    ASSERT_EQ(a.positions.size(), b.positions.size());
    ASSERT_EQ(a.normals.size(), b.normals.size());
    ASSERT_EQ(a.indices.size(), b.indices.size());
    // Bit for bit: the file stores exactly the float32 values we hold.
    EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), 4 * a.positions.size()), 0);
    if (!a.normals.empty()) {
        EXPECT_EQ(std::memcmp(a.normals.data(), b.normals.data(), 4 * a.normals.size()), 0);
    }
    EXPECT_EQ(a.indices, b.indices);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Round trips
// ---------------------------------------------------------------------------------------------

struct RoundTripCase {
    const char* file;
    bool embed;
    bool flat;
    bool with_normals;
};

class GltfRoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(GltfRoundTrip, ReadBackEqualsWrittenBitForBit) {
    const auto& c = GetParam();
    auto mesh = c.flat ? sphere(shapes::Base::icosahedron, subdiv::Scheme::centroid, 2, true)
                       : sphere(shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 3);
    if (!c.with_normals) mesh.normals.clear();
    const fs::path path = out_dir() / c.file;
    io::write_gltf(path, mesh, {.embed_buffers = c.embed});

    const auto back = io::read_gltf(path);
    expect_same_buffers(mesh, back);

    // The container on disk is what the options asked for (checked on the raw JSON).
    const auto parsed = parse_file(path);
    const auto& buffers = parsed.doc.at("buffers");
    ASSERT_EQ(buffers.size(), 1u);
    const fs::path bin = fs::path(path).replace_extension(".bin");
    const bool glb = path.extension() == ".glb" || path.extension() == ".GLB";
    if (glb) {
        EXPECT_FALSE(buffers[0].contains("uri"));
        EXPECT_GE(parsed.bin.size(), buffers[0].at("byteLength").get<std::size_t>());
        EXPECT_FALSE(fs::exists(bin));
    } else if (c.embed) {
        EXPECT_EQ(buffers[0].at("uri").get<std::string>().rfind(
                      "data:application/octet-stream;base64,", 0),
                  0u);
        EXPECT_FALSE(fs::exists(bin));
    } else {
        EXPECT_TRUE(fs::exists(bin));
        EXPECT_EQ(fs::file_size(bin), buffers[0].at("byteLength").get<std::size_t>());
    }
    // Nothing but the outputs in the folder: no temporary files left.
    std::vector<std::string> expected{path.filename().string()};
    if (!glb && !c.embed) expected.push_back(bin.filename().string());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(entries(path.parent_path()), expected);
}

INSTANTIATE_TEST_SUITE_P(Containers, GltfRoundTrip,
                         ::testing::Values(RoundTripCase{"sphere.glb", false, false, true},
                                           RoundTripCase{"sphere.gltf", false, false, true},
                                           RoundTripCase{"sphere.gltf", true, false, true},
                                           RoundTripCase{"flat.glb", false, true, true},
                                           RoundTripCase{"flat.gltf", false, true, true},
                                           RoundTripCase{"bare.glb", false, false, false},
                                           RoundTripCase{"bare.gltf", true, false, false},
                                           RoundTripCase{"my sphere #1.gltf", false, false, true},
                                           RoundTripCase{"UPPER.GLB", false, false, true}),
                         [](const auto& param_info) {
                             std::string n = param_info.param.file;
                             for (auto& ch : n)
                                 if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                             return n + (param_info.param.embed ? "_embedded" : "");
                         });

TEST(GltfWrite, SameInputGivesIdenticalBytes) {
    const auto mesh = sphere(shapes::Base::octahedron, subdiv::Scheme::incenter, 2);
    const auto dir = out_dir();
    for (const char* ext : {".glb", ".gltf"}) {
        io::write_gltf(dir / (std::string("a") + ext), mesh);
        io::write_gltf(dir / (std::string("b") + ext), mesh);
        EXPECT_EQ(
            slurp(dir / (std::string("a") + ext)),
            ext == std::string(".glb") ? slurp(dir / "b.glb") : [&] {
                // The .gltf names its own sidecar; compare with
                // that one name swapped.
                auto t = slurp(dir / "b.gltf");
                t.replace(t.find("\"b.bin\""), 7, "\"a.bin\"");
                return t;
            }());
    }
    EXPECT_EQ(slurp(dir / "a.bin"), slurp(dir / "b.bin"));
}

// ---------------------------------------------------------------------------------------------
// What the file says about the data, checked on the raw JSON and bytes
// ---------------------------------------------------------------------------------------------

TEST(GltfWrite, MinMaxAreTheWrittenFloatValues) {
    // Radius 1/3 makes every coordinate inexact in float; min/max must be the rounded values.
    const auto mesh = sphere(shapes::Base::icosahedron, subdiv::Scheme::midpoint, 2, false,
                             1.0 / 3.0);
    const fs::path path = out_dir() / "third.gltf";
    io::write_gltf(path, mesh);
    const auto doc = parse_file(path).doc;
    const auto& prim = doc.at("meshes").at(0).at("primitives").at(0);
    for (const auto& [semantic, values] :
         {std::pair{"POSITION", &mesh.positions}, std::pair{"NORMAL", &mesh.normals}}) {
        const auto& acc =
            doc.at("accessors").at(prim.at("attributes").at(semantic).get<std::size_t>());
        EXPECT_EQ(acc.at("componentType"), 5126) << semantic;
        EXPECT_EQ(acc.at("type"), "VEC3") << semantic;
        EXPECT_EQ(acc.at("count").get<std::size_t>(), mesh.vertex_count()) << semantic;
        for (std::size_t k = 0; k < 3; ++k) {
            float lo = (*values)[k], hi = (*values)[k];
            for (std::size_t i = k; i < values->size(); i += 3) {
                lo = std::min(lo, (*values)[i]);
                hi = std::max(hi, (*values)[i]);
            }
            // JSON numbers parse to doubles; they must be exactly the float values.
            EXPECT_EQ(acc.at("min").at(k).get<double>(), static_cast<double>(lo)) << semantic << k;
            EXPECT_EQ(acc.at("max").at(k).get<double>(), static_cast<double>(hi)) << semantic << k;
        }
    }
}

TEST(GltfWrite, EveryViewIsFourByteAligned) {
    // 3 triangles: 9 uint16 indices = 18 bytes, not a multiple of 4.
    core::MeshBuffers mesh;
    mesh.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    mesh.indices = {0, 1, 2, 1, 3, 2, 0, 1, 3};
    const fs::path path = out_dir() / "odd.glb";
    io::write_gltf(path, mesh, {.material = std::nullopt});
    const auto parsed = parse_file(path);
    std::size_t end = 0;
    for (const auto& view : parsed.doc.at("bufferViews")) {
        const auto offset = view.value("byteOffset", std::size_t{0});
        EXPECT_EQ(offset % 4, 0u);
        end = std::max(end, offset + view.at("byteLength").get<std::size_t>());
    }
    EXPECT_EQ(end, 4 * 12 + 2 * 9u);
    EXPECT_EQ(parsed.doc.at("buffers").at(0).at("byteLength").get<std::size_t>() % 4, 0u);
    EXPECT_EQ(parsed.bin.size() % 4, 0u);
    EXPECT_EQ(io::read_gltf(path).indices, mesh.indices);
}

TEST(GltfWrite, GeneratorNamesTheToolkitAndVersion) {
    const fs::path path = out_dir() / "gen.glb";
    io::write_gltf(path, sphere(shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 0));
    const auto doc = parse_file(path).doc;
    EXPECT_EQ(doc.at("asset").at("generator"), "subdivkit " SUBDIVKIT_VERSION);
    EXPECT_EQ(doc.at("asset").at("version"), "2.0");
}

class GltfIndexWidth : public ::testing::TestWithParam<std::pair<std::uint32_t, std::uint32_t>> {};

// 255 × 257 = 65535 vertices: largest index 65534, uint16. 256 × 256 = 65536 vertices: largest
// index 65535, which is uint16's primitive-restart value, so uint32.
TEST_P(GltfIndexWidth, Uint16OnlyWhenEveryIndexIsBelow65535) {
    const auto [nx, ny] = GetParam();
    const auto mesh = grid(nx, ny);
    const std::size_t nv = std::size_t{nx} * ny;
    const bool narrow = nv <= 65535;
    const fs::path path = out_dir() / ("grid" + std::to_string(nv) + ".glb");
    io::write_gltf(path, mesh);

    const auto parsed = parse_file(path);
    const auto& doc = parsed.doc;
    const auto& prim = doc.at("meshes").at(0).at("primitives").at(0);
    const auto& acc = doc.at("accessors").at(prim.at("indices").get<std::size_t>());
    EXPECT_EQ(acc.at("componentType"), narrow ? 5123 : 5125);
    EXPECT_EQ(acc.at("count").get<std::size_t>(), mesh.indices.size());
    const auto& view = doc.at("bufferViews").at(acc.at("bufferView").get<std::size_t>());
    EXPECT_EQ(view.at("target"), 34963);
    const std::size_t width = narrow ? 2 : 4;
    ASSERT_EQ(view.at("byteLength").get<std::size_t>(), width * mesh.indices.size());

    // Decode the indices from the BIN chunk by hand.
    const std::size_t at = view.value("byteOffset", std::size_t{0}) +
                           acc.value("byteOffset", std::size_t{0});
    std::vector<std::uint32_t> decoded(mesh.indices.size());
    for (std::size_t i = 0; i < decoded.size(); ++i) {
        std::uint32_t v = 0;
        for (std::size_t k = width; k-- > 0;)
            v = (v << 8) | static_cast<unsigned char>(parsed.bin[at + width * i + k]);
        decoded[i] = v;
    }
    EXPECT_EQ(decoded, mesh.indices);
    EXPECT_EQ(*std::max_element(decoded.begin(), decoded.end()), nv - 1);
    EXPECT_EQ(io::read_gltf(path).indices, mesh.indices);
}

INSTANTIATE_TEST_SUITE_P(Boundary, GltfIndexWidth,
                         ::testing::Values(std::pair{255u, 257u}, std::pair{256u, 256u}));

// ---------------------------------------------------------------------------------------------
// Material
// ---------------------------------------------------------------------------------------------

TEST(GltfMaterial, PhongRoundTripsExactlyThroughExtras) {
    const scene::Material m{.ka = {0.2, 0.1, 0.3},
                            .kd = {1.0, 0.8, 0.0},
                            .ks = {1.0 / 3.0, 0.8, 0.0},
                            .shininess = 57.5,
                            .ke = {0.0, 0.05, 0.1}};
    for (const char* name : {"phong.glb", "phong.gltf"}) {
        const fs::path path = out_dir() / name;
        io::write_gltf(path, sphere(shapes::Base::octahedron, subdiv::Scheme::midpoint, 2),
                       {.material = m});
        const auto back = io::read_gltf_mesh(path);
        ASSERT_TRUE(back.material.has_value()) << name;
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(back.material->ka[k], m.ka[k]);
            EXPECT_EQ(back.material->kd[k], m.kd[k]);
            EXPECT_EQ(back.material->ks[k], m.ks[k]);
            EXPECT_EQ(back.material->ke[k], m.ke[k]);
        }
        EXPECT_EQ(back.material->shininess, m.shininess);
    }
}

TEST(GltfMaterial, PbrFieldsFollowTheDocumentedMapping) {
    const scene::Material m{.ka = {0.1, 0.1, 0.1},
                            .kd = {0.25, 0.5, 0.75},
                            .ks = {0.9, 0.6, 0.3},
                            .shininess = 30.0,
                            .ke = {0.1, 0.2, 0.0}};
    const fs::path path = out_dir() / "pbr.gltf";
    io::write_gltf(path, sphere(shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 1),
                   {.material = m});
    const auto doc = parse_file(path).doc;
    ASSERT_EQ(doc.at("materials").size(), 1u);
    const auto& mat = doc.at("materials").at(0);
    EXPECT_EQ(doc.at("meshes").at(0).at("primitives").at(0).at("material"), 0);
    const auto& pbr = mat.at("pbrMetallicRoughness");
    for (std::size_t k = 0; k < 3; ++k)
        EXPECT_EQ(pbr.at("baseColorFactor").at(k).get<double>(), m.kd[static_cast<int>(k)]);
    EXPECT_EQ(pbr.at("baseColorFactor").at(3).get<double>(), 1.0);
    EXPECT_EQ(pbr.at("metallicFactor").get<double>(), 0.0);
    // The mapping itself is checked against the GGX lobe in gltf_material_test.cpp; here, that
    // the writer stores it (default scene: reflect).
    const double r = pbr.at("roughnessFactor").get<double>();
    EXPECT_DOUBLE_EQ(r, io::phong_roughness(30.0, scene::SpecularModel::reflect));
    const double a2 = r * r * r * r;
    // F0 = 4 alpha² ks, stored as ior (largest channel) × specularColorFactor.
    const auto& spec = mat.at("extensions").at("KHR_materials_specular");
    const double ior = mat.at("extensions").at("KHR_materials_ior").at("ior").get<double>();
    const double f0_ior = std::pow((ior - 1) / (ior + 1), 2);
    EXPECT_NEAR(f0_ior, 4.0 * a2 * 0.9, 1e-12);
    EXPECT_EQ(spec.at("specularFactor").get<double>(), 1.0);
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_NEAR(spec.at("specularColorFactor").at(k).get<double>() * f0_ior,
                    4.0 * a2 * m.ks[static_cast<int>(k)], 1e-12);
        EXPECT_EQ(mat.at("emissiveFactor").at(k).get<double>(), m.ke[static_cast<int>(k)]);
        EXPECT_EQ(mat.at("extras").at("phong").at("ka").at(k).get<double>(),
                  m.ka[static_cast<int>(k)]);
    }
    EXPECT_EQ(mat.at("extras").at("phong").at("shininess").get<double>(), 30.0);
    const auto& used = doc.at("extensionsUsed");
    EXPECT_NE(std::find(used.begin(), used.end(), "KHR_materials_specular"), used.end());
    EXPECT_NE(std::find(used.begin(), used.end(), "KHR_materials_ior"), used.end());
}

TEST(GltfMaterial, NoMaterialWhenNoneAsked) {
    const fs::path path = out_dir() / "plain.glb";
    io::write_gltf(path, sphere(shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 1),
                   {.material = std::nullopt});
    const auto doc = parse_file(path).doc;
    EXPECT_FALSE(doc.contains("materials"));
    EXPECT_FALSE(doc.contains("extensionsUsed"));
    EXPECT_FALSE(doc.at("meshes").at(0).at("primitives").at(0).contains("material"));
    EXPECT_FALSE(io::read_gltf_mesh(path).material.has_value());
}

TEST(GltfMaterial, OutOfRangeValuesAreRejected) {
    const auto dir = scratch_dir();
    const auto mesh = sphere(shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 0);
    scene::Material bright;
    bright.kd = {1.5, 0.0, 0.0};
    scene::Material negative;
    negative.shininess = -1.0;
    scene::Material nan;
    nan.ke = {0.0, std::nan(""), 0.0};
    for (const auto& m : {bright, negative, nan})
        EXPECT_THROW(io::write_gltf(dir / "m.glb", mesh, {.material = m}), core::InvalidInput);
    EXPECT_TRUE(entries(dir).empty());
}

// ---------------------------------------------------------------------------------------------
// Bad input and atomic writes
// ---------------------------------------------------------------------------------------------

TEST(GltfWrite, UnknownExtensionIsRejected) {
    const auto dir = scratch_dir();
    const auto mesh = sphere(shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 1);
    for (const char* name : {"x.obj", "x", "x.gltf.tmp", "x.bin", ".glb"}) {
        try {
            io::write_gltf(dir / name, mesh);
            ADD_FAILURE() << name << " was accepted";
        } catch (const core::InvalidInput& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    }
    EXPECT_TRUE(entries(dir).empty());
}

TEST(GltfWrite, InvalidMeshesAreRejected) {
    const auto dir = scratch_dir();
    const auto good = sphere(shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 0);
    auto empty = core::MeshBuffers{};
    auto out_of_range = good;
    out_of_range.indices[4] = 4;
    auto ragged = good;
    ragged.indices.pop_back();
    auto short_normals = good;
    short_normals.normals.resize(3);
    auto long_normal = good;
    long_normal.normals[0] = 2.0f;
    auto infinite = good;
    infinite.positions[7] = INFINITY;
    auto nan_normal = good;
    nan_normal.normals[4] = NAN;
    // The tolerance |‖n‖ − 1| ≤ 1e-4 from both sides: 2e-4 off is refused, 0.5e-4 accepted.
    auto scaled = [&](double s) {
        auto m = good;
        for (std::size_t k = 3; k < 6; ++k) m.normals[k] = static_cast<float>(m.normals[k] * s);
        return m;
    };
    auto too_long = scaled(1 + 2e-4), too_short = scaled(1 - 2e-4);
    for (const auto* m : {&empty, &out_of_range, &ragged, &short_normals, &long_normal, &infinite,
                          &nan_normal, &too_long, &too_short})
        EXPECT_THROW(io::write_gltf(dir / "m.glb", *m), core::InvalidInput);
    EXPECT_TRUE(entries(dir).empty());
    EXPECT_NO_THROW(io::write_gltf(dir / "near.glb", scaled(1 + 0.5e-4)));
    EXPECT_NO_THROW(io::write_gltf(dir / "near.glb", scaled(1 - 0.5e-4)));
}

TEST(GltfWrite, MissingFolderThrowsAndCreatesNothing) {
    const auto dir = scratch_dir();
    const auto mesh = sphere(shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 1);
    for (const char* name : {"nowhere/s.glb", "nowhere/s.gltf"}) {
        try {
            io::write_gltf(dir / name, mesh);
            ADD_FAILURE() << name << " was written";
        } catch (const core::IOError& e) {
            EXPECT_NE(std::string(e.what()).find((dir / name).string()), std::string::npos)
                << e.what();
        }
    }
    EXPECT_TRUE(entries(dir).empty());
}

TEST(GltfWrite, ReadOnlyFolderThrowsAndLeavesNoTemporaryFile) {
    const auto dir = scratch_dir();
    const auto mesh = sphere(shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 1);
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                             fs::perms::group_exec | fs::perms::others_read |
                             fs::perms::others_exec);
    // Root ignores permission bits, so the write runs in a child that drops to `nobody` first.
    for (const char* name : {"s.glb", "s.gltf"}) {
        const pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(10);
            try {
                io::write_gltf(dir / name, mesh);
                _exit(11);  // written: wrong
            } catch (const core::IOError& e) {
                _exit(std::string(e.what()).find((dir / name).string()) != std::string::npos ? 0
                                                                                             : 12);
            } catch (...) {
                _exit(13);
            }
        }
        int status = 0;
        ASSERT_EQ(waitpid(pid, &status, 0), pid);
        ASSERT_TRUE(WIFEXITED(status));
        EXPECT_EQ(WEXITSTATUS(status), 0) << name
                                          << " (10: cannot drop privileges, 11: written, "
                                             "12: message without the path, 13: other error)";
    }
    EXPECT_TRUE(entries(dir).empty());
    fs::permissions(dir, fs::perms::owner_all, fs::perm_options::add);
}

TEST(GltfWrite, ExistingFileIsReplacedWhole) {
    const auto dir = out_dir();
    const auto big = sphere(shapes::Base::icosahedron, subdiv::Scheme::midpoint, 3);
    const auto small = sphere(shapes::Base::tetrahedron, subdiv::Scheme::centroid, 1);
    const auto ref_dir = scratch_dir();  // the same name elsewhere, written fresh
    for (const char* ext : {".glb", ".gltf"}) {
        const fs::path path = dir / (std::string("s") + ext);
        const fs::path reference = ref_dir / (std::string("s") + ext);
        io::write_gltf(path, big);
        io::write_gltf(path, small);
        io::write_gltf(reference, small);
        EXPECT_EQ(slurp(path), slurp(reference)) << ext;
        expect_same_buffers(io::read_gltf(path), small);
    }
    EXPECT_EQ(slurp(dir / "s.bin"), slurp(ref_dir / "s.bin"));
    EXPECT_EQ(entries(dir), (std::vector<std::string>{"s.bin", "s.glb", "s.gltf"}));
}

TEST(GltfWrite, FailedWriteLeavesExistingFilesUntouched) {
    const auto dir = scratch_dir();
    const auto mesh = sphere(shapes::Base::octahedron, subdiv::Scheme::midpoint, 1);
    io::write_gltf(dir / "keep.gltf", mesh);
    const auto gltf_before = slurp(dir / "keep.gltf"), bin_before = slurp(dir / "keep.bin");
    auto bad = mesh;
    bad.indices[0] = 999;
    EXPECT_THROW(io::write_gltf(dir / "keep.gltf", bad), core::InvalidInput);
    EXPECT_EQ(slurp(dir / "keep.gltf"), gltf_before);
    EXPECT_EQ(slurp(dir / "keep.bin"), bin_before);

    // A failure at the very end: the .gltf target is a folder, so its rename fails after the
    // sidecar's went through; the sidecar must be put back as it was.
    fs::create_directory(dir / "taken.gltf");
    spill(dir / "taken.bin", "old sidecar");
    EXPECT_THROW(io::write_gltf(dir / "taken.gltf", mesh), core::IOError);
    EXPECT_TRUE(fs::is_directory(dir / "taken.gltf"));
    EXPECT_EQ(slurp(dir / "taken.bin"), "old sidecar");
    // And with no sidecar before, none after.
    fs::create_directory(dir / "fresh.gltf");
    EXPECT_THROW(io::write_gltf(dir / "fresh.gltf", mesh), core::IOError);
    EXPECT_FALSE(fs::exists(dir / "fresh.bin"));
    fs::create_directory(dir / "folder.glb");
    EXPECT_THROW(io::write_gltf(dir / "folder.glb", mesh), core::IOError);
    EXPECT_EQ(entries(dir), (std::vector<std::string>{"folder.glb", "fresh.gltf", "keep.bin",
                                                      "keep.gltf", "taken.bin", "taken.gltf"}));
}

// ---------------------------------------------------------------------------------------------
// Reading files we did not write: hand-made glTF, with a sidecar buffer
// ---------------------------------------------------------------------------------------------

namespace {

/// Builds a glTF JSON document and its .bin by hand, independently of tinygltf and write_gltf.
struct HandGltf {
    json doc = {{"asset", {{"version", "2.0"}, {"generator", "subdivkit tests (by hand)"}}}};
    std::string bin;

    int view(const void* data, std::size_t bytes, int target) {
        while (bin.size() % 4) bin.push_back('\0');
        json v = {
            {"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}, {"target", target}};
        bin.append(static_cast<const char*>(data), bytes);
        doc["bufferViews"].push_back(v);
        return static_cast<int>(doc["bufferViews"].size() - 1);
    }
    int vec3(const std::vector<float>& xyz) {
        json acc = {{"bufferView", view(xyz.data(), 4 * xyz.size(), 34962)},
                    {"componentType", 5126},
                    {"count", xyz.size() / 3},
                    {"type", "VEC3"}};
        std::vector<float> lo(xyz.begin(), xyz.begin() + 3), hi = lo;
        for (std::size_t i = 0; i < xyz.size(); ++i) {
            lo[i % 3] = std::min(lo[i % 3], xyz[i]);
            hi[i % 3] = std::max(hi[i % 3], xyz[i]);
        }
        acc["min"] = lo;
        acc["max"] = hi;
        doc["accessors"].push_back(acc);
        return static_cast<int>(doc["accessors"].size() - 1);
    }
    /// Any accessor over `count` elements of the given bytes; `extra` merged into its JSON.
    int accessor(const void* data, std::size_t bytes, int component, const char* type,
                 std::size_t count, const json& extra = json::object()) {
        json acc = {{"bufferView", view(data, bytes, 34962)},
                    {"componentType", component},
                    {"count", count},
                    {"type", type}};
        acc.update(extra);
        doc["accessors"].push_back(acc);
        return static_cast<int>(doc["accessors"].size() - 1);
    }
    template <class I>
    int indices(const std::vector<I>& idx) {
        json acc = {{"bufferView", view(idx.data(), sizeof(I) * idx.size(), 34963)},
                    {"componentType", sizeof(I) == 1   ? 5121
                                      : sizeof(I) == 2 ? 5123
                                                       : 5125},
                    {"count", idx.size()},
                    {"type", "SCALAR"}};
        doc["accessors"].push_back(acc);
        return static_cast<int>(doc["accessors"].size() - 1);
    }
    void save(const fs::path& path) {
        while (bin.size() % 4) bin.push_back('\0');
        const auto bin_path = fs::path(path).replace_extension(".bin");
        doc["buffers"] =
            json::array({{{"byteLength", bin.size()}, {"uri", bin_path.filename().string()}}});
        spill(bin_path, bin);
        spill(path, doc.dump(1));
    }
};

void expect_vec3(const std::vector<float>& v, std::size_t i, double x, double y, double z,
                 double tol = 1e-6) {
    EXPECT_NEAR(v[3 * i], x, tol) << "element " << i;
    EXPECT_NEAR(v[3 * i + 1], y, tol) << "element " << i;
    EXPECT_NEAR(v[3 * i + 2], z, tol) << "element " << i;
}

}  // namespace

// One triangle in the plane x + y = 0 (normal (1, 1, 0)/√2), placed by two nodes:
//
//   root (translation (1, 2, 3)) ── child (scale (2, 1, 1)) ── mesh
//   turned (rotation 90° about z, matrix form) ───────────────── mesh
//
// Scaling x by 2 maps the plane x + y = 0 to x/2 + y = 0: normal (1, 2, 0)/√5.
// Turning by 90° about z maps (x, y, z) to (−y, x, z): normal (−1, 1, 0)/√2.
TEST(GltfRead, NodeTransformsApplyToPositionsAndNormals) {
    HandGltf g;
    const std::vector<float> p = {1, -1, 0, -1, 1, 0, 1, -1, 1};
    const float s = static_cast<float>(1 / std::sqrt(2.0));
    const std::vector<float> n = {s, s, 0, s, s, 0, s, s, 0};
    const int pos = g.vec3(p), nor = g.vec3(n);
    const int idx = g.indices(std::vector<std::uint16_t>{0, 1, 2});
    g.doc["meshes"] = json::array(
        {{{"primitives", json::array({{{"attributes", {{"POSITION", pos}, {"NORMAL", nor}}},
                                       {"indices", idx}}})}}});
    g.doc["nodes"] =
        json::array({{{"translation", {1, 2, 3}}, {"children", {1}}},
                     {{"scale", {2, 1, 1}}, {"mesh", 0}},
                     {{"matrix", {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}, {"mesh", 0}}});
    g.doc["scenes"] = json::array({{{"nodes", {0, 2}}}});
    g.doc["scene"] = 0;
    const fs::path path = out_dir() / "transforms.gltf";
    g.save(path);

    const auto got = io::read_gltf(path);
    ASSERT_EQ(got.vertex_count(), 6u);
    ASSERT_EQ(got.triangle_count(), 2u);
    EXPECT_EQ(got.indices, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
    // Child of the translated root: (2x + 1, y + 2, z + 3).
    expect_vec3(got.positions, 0, 3, 1, 3);
    expect_vec3(got.positions, 1, -1, 3, 3);
    expect_vec3(got.positions, 2, 3, 1, 4);
    // Turned: (−y, x, z).
    expect_vec3(got.positions, 3, 1, 1, 0);
    expect_vec3(got.positions, 4, -1, -1, 0);
    expect_vec3(got.positions, 5, 1, 1, 1);
    const double a = 1 / std::sqrt(5.0), b = 1 / std::sqrt(2.0);
    for (std::size_t v = 0; v < 3; ++v) expect_vec3(got.normals, v, a, 2 * a, 0);
    for (std::size_t v = 3; v < 6; ++v) expect_vec3(got.normals, v, -b, b, 0);
}

TEST(GltfRead, RotationQuaternionAndSceneChoice) {
    HandGltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
    g.doc["meshes"] =
        json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", pos}}}}})}}});
    // 90° about x: (x, y, z) -> (x, −z, y). Quaternion (sin 45°, 0, 0, cos 45°).
    const double h = std::sqrt(0.5);
    g.doc["nodes"] = json::array({{{"rotation", {h, 0, 0, h}}, {"mesh", 0}}, {{"mesh", 0}}});
    // Scene 1 is the default; scene 0 (the untransformed node) must be ignored.
    g.doc["scenes"] = json::array({{{"nodes", {1}}}, {{"nodes", {0}}}});
    g.doc["scene"] = 1;
    const fs::path path = out_dir() / "rotation.gltf";
    g.save(path);

    const auto got = io::read_gltf(path);
    ASSERT_EQ(got.vertex_count(), 3u);
    EXPECT_FALSE(got.has_normals());
    expect_vec3(got.positions, 0, 0, 0, 0);
    expect_vec3(got.positions, 1, 1, 0, 0);
    expect_vec3(got.positions, 2, 0, 0, 1);
}

// Three primitives in one mesh: uint8-indexed triangles, non-indexed triangles, and lines
// (skipped). The triangles are merged, the second primitive's indices offset by the first's
// vertex count.
TEST(GltfRead, MergesTrianglePrimitivesAndSkipsOthers) {
    HandGltf g;
    const int quad = g.vec3({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
    const int quad_idx = g.indices(std::vector<std::uint8_t>{0, 1, 2, 0, 2, 3});
    const int soup = g.vec3({0, 0, 1, 1, 0, 1, 0, 1, 1, 5, 5, 5, 6, 5, 5, 5, 6, 5});
    const int line = g.vec3({0, 0, 0, 9, 9, 9});
    g.doc["meshes"] = json::array(
        {{{"primitives", json::array({{{"attributes", {{"POSITION", quad}}}, {"indices", quad_idx}},
                                      {{"attributes", {{"POSITION", soup}}}, {"mode", 4}},
                                      {{"attributes", {{"POSITION", line}}}, {"mode", 1}}})}}});
    g.doc["nodes"] = json::array({{{"mesh", 0}}});
    g.doc["scenes"] = json::array({{{"nodes", {0}}}});
    const fs::path path = out_dir() / "merged.gltf";
    g.save(path);

    const auto read = io::read_gltf_mesh(path);
    const auto& got = read.buffers;
    EXPECT_EQ(got.vertex_count(), 10u);
    EXPECT_EQ(got.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 4, 5, 6, 7, 8, 9}));
    expect_vec3(got.positions, 9, 5, 6, 5);
    ASSERT_EQ(read.warnings.size(), 1u);
    EXPECT_EQ(read.warnings[0].code, "PRIMITIVE_SKIPPED");
    EXPECT_NE(read.warnings[0].message.find("meshes[0].primitives[2] (nodes[0]) is lines (mode 1)"),
              std::string::npos)
        << read.warnings[0].message;
    ASSERT_EQ(read.primitives.size(), 3u);
    EXPECT_TRUE(read.primitives[0].read);
    EXPECT_EQ(read.primitives[1].triangles, 2u);
    EXPECT_FALSE(read.primitives[2].read);
    EXPECT_EQ(read.primitives[2].mode, "lines");

    const auto s = io::summarize_gltf(path);
    EXPECT_EQ(s.meshes, 1u);
    EXPECT_EQ(s.primitives, 3u);
    EXPECT_EQ(s.triangles, 4u);
    EXPECT_EQ(s.vertices, 10u);
    EXPECT_EQ(s.index_type, "uint8, none");
    EXPECT_EQ(s.generator, "subdivkit tests (by hand)");
    EXPECT_FALSE(s.has_normals);
    EXPECT_EQ(s.max, OpenMesh::Vec3d(6, 6, 5));
}

TEST(GltfRead, Uint32IndicesWithByteStrideAndOffsets) {
    // Positions interleaved with padding (stride 16) and an accessor byteOffset into the view.
    HandGltf g;
    const std::vector<float> interleaved = {7, 7, 7, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0};
    const int v = g.view(interleaved.data(), 4 * interleaved.size(), 34962);
    g.doc["bufferViews"][static_cast<std::size_t>(v)]["byteStride"] = 16;
    g.doc["accessors"].push_back({{"bufferView", v},
                                  {"byteOffset", 16},
                                  {"componentType", 5126},
                                  {"count", 3},
                                  {"type", "VEC3"},
                                  {"min", {0, 0, 0}},
                                  {"max", {1, 1, 0}}});
    const int idx = g.indices(std::vector<std::uint32_t>{2, 1, 0});
    g.doc["meshes"] = json::array(
        {{{"primitives", json::array({{{"attributes", {{"POSITION", 0}}}, {"indices", idx}}})}}});
    g.doc["nodes"] = json::array({{{"mesh", 0}}});
    g.doc["scenes"] = json::array({{{"nodes", {0}}}});
    const fs::path path = out_dir() / "strided.gltf";
    g.save(path);
    const auto got = io::read_gltf(path);
    ASSERT_EQ(got.vertex_count(), 3u);
    expect_vec3(got.positions, 0, 0, 0, 0);
    expect_vec3(got.positions, 1, 1, 0, 0);
    expect_vec3(got.positions, 2, 0, 1, 0);
    EXPECT_EQ(got.indices, (std::vector<std::uint32_t>{2, 1, 0}));
    EXPECT_EQ(io::summarize_gltf(path).index_type, "uint32");
}

namespace {

void expect_read_error(const fs::path& path, const std::string& reason) {
    try {
        io::read_gltf(path);
        ADD_FAILURE() << path << " was read";
    } catch (const core::IOError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(path.string()), std::string::npos) << what;
        EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
}

HandGltf one_triangle() {
    HandGltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
    g.doc["meshes"] =
        json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", pos}}}}})}}});
    g.doc["nodes"] = json::array({{{"mesh", 0}}});
    g.doc["scenes"] = json::array({{{"nodes", {0}}}});
    return g;
}

}  // namespace

TEST(GltfRead, RejectsWhatItCannotRead) {
    const auto dir = scratch_dir();
    expect_read_error(dir / "missing.glb", "no such file");
    spill(dir / "garbage.glb", "this is not glTF at all");
    expect_read_error(dir / "garbage.glb", "not a readable glTF file");
    fs::create_directory(dir / "folder.gltf");
    expect_read_error(dir / "folder.gltf", "not a regular file");

    io::write_gltf(dir / "cut.glb", sphere(shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 2));
    const auto whole = slurp(dir / "cut.glb");
    spill(dir / "cut.glb", whole.substr(0, whole.size() / 2));
    expect_read_error(dir / "cut.glb", "not a readable glTF file");

    io::write_gltf(dir / "nobin.gltf",
                   sphere(shapes::Base::tetrahedron, subdiv::Scheme::midpoint, 1));
    fs::remove(dir / "nobin.bin");
    expect_read_error(dir / "nobin.gltf", "not a readable glTF file");

    auto lines = one_triangle();
    lines.doc["meshes"][0]["primitives"][0]["mode"] = 1;
    lines.bin.clear();
    lines.doc.erase("accessors");
    lines.doc.erase("bufferViews");
    lines.vec3({0, 0, 0, 1, 0, 0});
    lines.save(dir / "lines.gltf");
    expect_read_error(dir / "lines.gltf", "no triangles");

    auto vec2 = one_triangle();
    vec2.doc["accessors"][0]["type"] = "VEC2";
    vec2.doc["accessors"][0]["min"] = {0, 0};
    vec2.doc["accessors"][0]["max"] = {1, 1};
    vec2.save(dir / "vec2.gltf");
    expect_read_error(dir / "vec2.gltf", "only float32 vec3");

    auto bad_index = one_triangle();
    bad_index.doc["meshes"][0]["primitives"][0]["indices"] =
        bad_index.indices(std::vector<std::uint16_t>{0, 1, 3});
    bad_index.save(dir / "index.gltf");
    expect_read_error(dir / "index.gltf", "index 2 is 3");

    auto cycle = one_triangle();
    cycle.doc["nodes"] = json::array({{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}});
    cycle.save(dir / "cycle.gltf");
    expect_read_error(dir / "cycle.gltf", "node");
}

TEST(GltfRead, NormalsOnSomePrimitivesOnlyAreDroppedWithAWarning) {
    auto some_normals = one_triangle();
    const int nor = some_normals.vec3({0, 0, 1, 0, 0, 1, 0, 0, 1});
    const int pos2 = some_normals.vec3({0, 0, 1, 1, 0, 1, 0, 1, 1});
    some_normals.doc["meshes"][0]["primitives"].push_back(
        {{"attributes", {{"POSITION", pos2}, {"NORMAL", nor}}}});
    const auto path = scratch_dir() / "some_normals.gltf";
    some_normals.save(path);
    const auto got = io::read_gltf_mesh(path);
    EXPECT_EQ(got.buffers.triangle_count(), 2u);
    EXPECT_FALSE(got.buffers.has_normals());
    ASSERT_EQ(got.warnings.size(), 1u);
    EXPECT_EQ(got.warnings[0].code, "NORMALS_DROPPED");
    EXPECT_NE(got.warnings[0].message.find("meshes[0].primitives[0]"), std::string::npos)
        << got.warnings[0].message;
}

TEST(GltfSummary, AFileWithoutTrianglesIsEmptyNotAnError) {
    HandGltf g;
    const int line = g.vec3({0, 0, 0, 1, 2, 3});
    g.doc["meshes"] = json::array(
        {{{"primitives", json::array({{{"attributes", {{"POSITION", line}}}, {"mode", 1}}})}}});
    g.doc["nodes"] = json::array({{{"mesh", 0}}});
    g.doc["scenes"] = json::array({{{"nodes", {0}}}});
    const fs::path path = out_dir() / "lines.gltf";
    g.save(path);
    const auto s = io::summarize_gltf(path);
    EXPECT_EQ(s.meshes, 1u);
    EXPECT_EQ(s.primitives, 1u);
    EXPECT_EQ(s.triangles, 0u);
    EXPECT_EQ(s.vertices, 0u);
    EXPECT_EQ(s.index_type, "none");
    EXPECT_THROW(io::read_gltf(path), core::IOError);
}

TEST(GltfSummary, DescribesWhatWasWritten) {
    const auto mesh = sphere(shapes::Base::icosahedron, subdiv::Scheme::midpoint, 2, false, 2.0);
    const fs::path path = out_dir() / "summary.glb";
    io::write_gltf(path, mesh);
    const auto s = io::summarize_gltf(path);
    EXPECT_EQ(s.generator, "subdivkit " SUBDIVKIT_VERSION);
    EXPECT_EQ(s.version, "2.0");
    EXPECT_EQ(s.meshes, 1u);
    EXPECT_EQ(s.primitives, 1u);
    EXPECT_EQ(s.nodes, 1u);
    EXPECT_EQ(s.materials, 1u);
    EXPECT_EQ(s.triangles, 20u * 16u);
    EXPECT_EQ(s.vertices, 2u + 20u * 16u / 2u);
    EXPECT_EQ(s.index_type, "uint16");
    EXPECT_TRUE(s.has_normals);
    EXPECT_TRUE(s.has_phong_material);
    EXPECT_EQ(s.file_bytes, fs::file_size(path));
    EXPECT_EQ(s.external_bytes, 0u);
    const fs::path text = out_dir() / "summary.gltf";
    io::write_gltf(text, mesh);
    EXPECT_EQ(io::summarize_gltf(text).external_bytes,
              fs::file_size(fs::path(text).replace_extension(".bin")));
    // The icosahedron (0, ±1, ±φ) and its cyclic permutations has the edge from (0, 1, φ) to
    // (0, −1, φ), whose midpoint projects onto the pole (0, 0, r); likewise in every axis and
    // both directions, so the level-2 bounding box is [−r, r]³ with r = 2.
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(s.max[k], 2.0, 1e-6);
        EXPECT_NEAR(s.min[k], -2.0, 1e-6);
    }
}

// ---------------------------------------------------------------------------------------------
// Core-specification conformance: modes, sparse and quantized accessors, scenes, morph targets,
// skins, extensions (glTF 2.0 §3.6.2, §3.7.2; KHR_mesh_quantization)
// ---------------------------------------------------------------------------------------------

namespace {

/// One primitive of `mode` over `positions` (float32, with exact min/max), optionally indexed.
HandGltf one_primitive(const std::vector<float>& positions, int mode,
                       const std::vector<std::uint8_t>& idx = {}) {
    HandGltf g;
    json prim = {{"attributes", {{"POSITION", g.vec3(positions)}}}, {"mode", mode}};
    if (!idx.empty()) prim["indices"] = g.indices(idx);
    g.doc["meshes"] = json::array({{{"primitives", json::array({prim})}}});
    g.doc["nodes"] = json::array({{{"mesh", 0}}});
    g.doc["scenes"] = json::array({{{"nodes", {0}}}});
    return g;
}

/// The z component of each triangle's (unnormalized) geometric normal.
std::vector<double> normal_z(const core::MeshBuffers& m) {
    std::vector<double> out;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const float* a = &m.positions[3 * m.indices[3 * t]];
        const float* b = &m.positions[3 * m.indices[3 * t + 1]];
        const float* c = &m.positions[3 * m.indices[3 * t + 2]];
        out.push_back((double{b[0]} - a[0]) * (double{c[1]} - a[1]) -
                      (double{b[1]} - a[1]) * (double{c[0]} - a[0]));
    }
    return out;
}

}  // namespace

// A strip zig-zagging up the plane z = 0 and a fan around the origin, the first triangle of
// each counter-clockwise: the specification's rules (§3.7.2.1) keep every triangle so.
TEST(GltfConformance, StripsAndFansBecomeTrianglesWithTheSpecWinding) {
    const auto dir = scratch_dir();
    const std::vector<float> strip = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0};
    one_primitive(strip, 5).save(dir / "strip.gltf");
    auto got = io::read_gltf(dir / "strip.gltf");
    EXPECT_EQ(got.indices, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4}));
    for (double z : normal_z(got)) EXPECT_GT(z, 0);

    // The same strip indexed backwards from a shuffled vertex order: same triangles.
    one_primitive({0, 2, 0, 1, 1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 0}, 5, {4, 3, 2, 1, 0})
        .save(dir / "strip_idx.gltf");
    got = io::read_gltf(dir / "strip_idx.gltf");
    EXPECT_EQ(got.indices, (std::vector<std::uint32_t>{4, 3, 2, 3, 1, 2, 2, 1, 0}));
    for (double z : normal_z(got)) EXPECT_GT(z, 0);

    const std::vector<float> fan = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0};
    one_primitive(fan, 6).save(dir / "fan.gltf");
    got = io::read_gltf(dir / "fan.gltf");
    EXPECT_EQ(got.indices, (std::vector<std::uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
    for (double z : normal_z(got)) EXPECT_GT(z, 0);

    // Negative control: reading the strip as a list of triangles would flip every other one.
    one_primitive({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, 4, {})
        .save(dir / "list.gltf");
    EXPECT_GT(normal_z(io::read_gltf(dir / "list.gltf"))[1], 0);
    std::vector<double> naive;
    for (std::size_t i = 0; i + 2 < 5; ++i) {
        const float* a = &strip[3 * i];
        const float* b = &strip[3 * i + 3];
        const float* c = &strip[3 * i + 6];
        naive.push_back((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    }
    EXPECT_LT(naive[1], 0);
}

TEST(GltfConformance, PointsAndLineModesAreSkippedByName) {
    const auto dir = scratch_dir();
    for (int mode : {0, 1, 2, 3}) {
        auto g = one_primitive({0, 0, 0, 1, 0, 0, 0, 1, 0}, mode);
        const int tri = g.vec3({0, 0, 1, 1, 0, 1, 0, 1, 1});
        g.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", tri}}}});
        const auto path = dir / ("mode" + std::to_string(mode) + ".gltf");
        g.save(path);
        const auto got = io::read_gltf_mesh(path);
        EXPECT_EQ(got.buffers.triangle_count(), 1u) << mode;
        ASSERT_EQ(got.warnings.size(), 1u) << mode;
        EXPECT_NE(got.warnings[0].message.find("meshes[0].primitives[0] (nodes[0]) is"),
                  std::string::npos)
            << got.warnings[0].message;
        EXPECT_NE(got.warnings[0].message.find("(mode " + std::to_string(mode) + ")"),
                  std::string::npos);
        EXPECT_THROW(io::read_gltf(path, {.strict = true, .scene = {}}), core::IOError) << mode;
    }
}

// POSITION sparse over a dense view (elements 1 and 3 replaced; uint8 sparse indices), NORMAL
// sparse with no buffer view at all (zeros, then element 0..2 replaced), and sparse indices.
TEST(GltfConformance, SparseAccessorsReplaceTheirElements) {
    HandGltf g;
    const std::vector<float> dense = {0, 0, 0, 9, 9, 9, 0, 1, 0, 9, 9, 9};
    const std::vector<std::uint8_t> at = {1, 3};
    const std::vector<float> values = {1, 0, 0, 1, 1, 0};
    const int v_dense = g.view(dense.data(), 4 * dense.size(), 34962);
    const int v_at = g.view(at.data(), at.size(), 0);
    const int v_values = g.view(values.data(), 4 * values.size(), 0);
    for (auto& v : g.doc["bufferViews"]) v.erase("target");
    g.doc["accessors"].push_back({{"bufferView", v_dense},
                                  {"componentType", 5126},
                                  {"count", 4},
                                  {"type", "VEC3"},
                                  {"min", {0, 0, 0}},
                                  {"max", {1, 1, 0}},
                                  {"sparse",
                                   {{"count", 2},
                                    {"indices", {{"bufferView", v_at}, {"componentType", 5121}}},
                                    {"values", {{"bufferView", v_values}}}}}});
    const std::vector<std::uint16_t> n_at = {0, 1, 2, 3};
    const std::vector<float> n_values = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const int v_nat = g.view(n_at.data(), 2 * n_at.size(), 0);
    const int v_nval = g.view(n_values.data(), 4 * n_values.size(), 0);
    g.doc["bufferViews"][static_cast<std::size_t>(v_nat)].erase("target");
    g.doc["bufferViews"][static_cast<std::size_t>(v_nval)].erase("target");
    g.doc["accessors"].push_back({{"componentType", 5126},
                                  {"count", 4},
                                  {"type", "VEC3"},
                                  {"sparse",
                                   {{"count", 4},
                                    {"indices", {{"bufferView", v_nat}, {"componentType", 5123}}},
                                    {"values", {{"bufferView", v_nval}, {"byteOffset", 0}}}}}});
    // Indices 0 1 2 0 0 0, sparse: elements 4, 5 become 2, 3.
    const std::vector<std::uint16_t> idx = {0, 1, 2, 0, 0, 0};
    const std::vector<std::uint32_t> i_at = {4, 5};
    const std::vector<std::uint16_t> i_val = {2, 3};
    const int v_idx = g.view(idx.data(), 2 * idx.size(), 0);
    const int v_iat = g.view(i_at.data(), 4 * i_at.size(), 0);
    const int v_ival = g.view(i_val.data(), 2 * i_val.size(), 0);
    for (int v : {v_idx, v_iat, v_ival})
        g.doc["bufferViews"][static_cast<std::size_t>(v)].erase("target");
    g.doc["accessors"].push_back({{"bufferView", v_idx},
                                  {"componentType", 5123},
                                  {"count", 6},
                                  {"type", "SCALAR"},
                                  {"sparse",
                                   {{"count", 2},
                                    {"indices", {{"bufferView", v_iat}, {"componentType", 5125}}},
                                    {"values", {{"bufferView", v_ival}}}}}});
    g.doc["meshes"] = json::array(
        {{{"primitives",
           json::array({{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", 2}}})}}});
    g.doc["nodes"] = json::array({{{"mesh", 0}}});
    g.doc["scenes"] = json::array({{{"nodes", {0}}}});
    const auto path = scratch_dir() / "sparse.gltf";
    g.save(path);
    const auto got = io::read_gltf_mesh(path);
    EXPECT_TRUE(got.warnings.empty()) << got.warnings.front().message;
    EXPECT_EQ(got.buffers.positions, (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}));
    EXPECT_EQ(got.buffers.normals, n_values);
    EXPECT_EQ(got.buffers.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));

    // Declared bounds are those of the data after the substitution: the dense 9s would be
    // reported (negative control of the bounds check on sparse data).
    g.doc["accessors"][0]["max"] = {9, 9, 9};
    g.save(path);
    const auto wrong = io::read_gltf_mesh(path);
    ASSERT_EQ(wrong.warnings.size(), 1u);
    EXPECT_EQ(wrong.warnings[0].code, "MAX_MISMATCH");
}

// KHR_mesh_quantization: int16 positions (not normalized) scaled by the node, int8 normalized
// normals, uint16 normalized positions; min/max in the stored integers.
TEST(GltfConformance, QuantizedAndNormalizedAttributes) {
    HandGltf g;
    const std::vector<std::int16_t> pos = {0, 0,   0, 0, 100, 0,   0, 0,
                                           0, 100, 0, 0, 0,   100, 0, 0};  // stride 8
    const int v = g.view(pos.data(), 2 * pos.size(), 34962);
    g.doc["bufferViews"][static_cast<std::size_t>(v)]["byteStride"] = 8;
    g.doc["accessors"].push_back({{"bufferView", v},
                                  {"componentType", 5122},
                                  {"count", 3},
                                  {"type", "VEC3"},
                                  {"min", {0, 0, 0}},
                                  {"max", {100, 100, 0}}});
    const std::vector<std::int8_t> nor = {0, 0, 127, 0, -128, 0, 0, 0, 0, 127, 0, 0};  // stride 4
    const int vn = g.view(nor.data(), nor.size(), 34962);
    g.doc["bufferViews"][static_cast<std::size_t>(vn)]["byteStride"] = 4;
    g.doc["accessors"].push_back({{"bufferView", vn},
                                  {"componentType", 5120},
                                  {"normalized", true},
                                  {"count", 3},
                                  {"type", "VEC3"}});
    const std::vector<std::uint16_t> upos = {0, 0, 0, 65535, 0, 0, 0, 65535, 0};
    g.accessor(upos.data(), 2 * upos.size(), 5123, "VEC3", 3,
               {{"normalized", true}, {"min", {0, 0, 0}}, {"max", {65535, 65535, 0}}});
    g.doc["meshes"] = json::array(
        {{{"primitives", json::array({{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}},
                                      {{"attributes", {{"POSITION", 2}}}}})}}});
    g.doc["nodes"] = json::array({{{"mesh", 0}, {"scale", {0.01, 0.01, 0.01}}}});
    g.doc["scenes"] = json::array({{{"nodes", {0}}}});
    g.doc["extensionsUsed"] = {"KHR_mesh_quantization"};
    g.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
    const auto path = scratch_dir() / "quantized.gltf";
    g.save(path);
    const auto got = io::read_gltf_mesh(path);
    EXPECT_EQ(got.warnings.size(), 1u);  // NORMALS_DROPPED: the second primitive has none
    const auto& b = got.buffers;
    ASSERT_EQ(b.vertex_count(), 6u);
    expect_vec3(b.positions, 0, 0, 0, 0);
    expect_vec3(b.positions, 1, 1, 0, 0);
    expect_vec3(b.positions, 2, 0, 1, 0);
    expect_vec3(b.positions, 4, 0.01, 0, 0, 1e-7);  // 65535/65535 · 0.01
    expect_vec3(b.positions, 5, 0, 0.01, 0, 1e-7);
    EXPECT_FALSE(b.has_normals());

    // The first primitive alone keeps its normals.
    g.doc["meshes"][0]["primitives"].erase(1);
    g.save(path);
    const auto alone = io::read_gltf_mesh(path);
    EXPECT_TRUE(alone.warnings.empty()) << alone.warnings.front().message;
    expect_vec3(alone.buffers.normals, 0, 0, 0, 1);
    expect_vec3(alone.buffers.normals, 1, -1, 0, 0);  // −128 clamps to −1 (§3.11)
    expect_vec3(alone.buffers.normals, 2, 0, 1, 0);
}

TEST(GltfConformance, SceneIndexChoosesAScene) {
    auto g = one_primitive({0, 0, 0, 1, 0, 0, 0, 1, 0}, 4);
    g.doc["nodes"].push_back({{"mesh", 0}, {"translation", {0, 0, 5}}});
    g.doc["scenes"].push_back({{"nodes", {1}}});
    g.doc["scene"] = 0;
    const auto path = scratch_dir() / "scenes.gltf";
    g.save(path);
    EXPECT_EQ(io::read_gltf(path).positions[2], 0.0f);
    EXPECT_EQ(io::read_gltf(path, {.strict = false, .scene = 1}).positions[2], 5.0f);
    EXPECT_EQ(io::summarize_gltf(path, {.strict = false, .scene = 1}).max[2], 5.0);
    EXPECT_EQ(io::summarize_gltf(path).scenes, 2u);
    try {
        io::read_gltf(path, {.strict = false, .scene = 2});
        ADD_FAILURE() << "scene 2 was read";
    } catch (const core::InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("scene 2 does not exist (the file has 2 scenes)"),
                  std::string::npos)
            << e.what();
    }
}

// SimpleMorph's arrangement: a triangle, two targets moving one vertex each; the mesh's
// weights apply unless the node has its own (§3.7.2.2).
TEST(GltfConformance, MorphTargetsTakeTheirDefaultWeights) {
    HandGltf g;
    const int base = g.vec3({0, 0, 0, 1, 0, 0, 0.5f, 0.5f, 0});
    const int t0 = g.vec3({0, 0, 0, 0, 0, 0, 0, 1, 0});  // moves the apex up by 1
    const int t1 = g.vec3({0, 0, 0, 1, 0, 0, 0, 0, 0});  // moves the second vertex right by 1
    const int nor = g.vec3({0, 0, 1, 0, 0, 1, 0, 0, 1});
    const int dn = g.vec3({1, 0, 0, 1, 0, 0, 1, 0, 0});  // tilts the normals towards +x
    g.doc["meshes"] = json::array(
        {{{"primitives", json::array({{{"attributes", {{"POSITION", base}, {"NORMAL", nor}}},
                                       {"targets", json::array({{{"POSITION", t0}, {"NORMAL", dn}},
                                                                {{"POSITION", t1}}})}}})},
          {"weights", {0.5, 0.5}}}});
    g.doc["nodes"] = json::array({{{"mesh", 0}}});
    g.doc["scenes"] = json::array({{{"nodes", {0}}}});
    const auto path = scratch_dir() / "morph.gltf";
    g.save(path);
    auto got = io::read_gltf_mesh(path);
    EXPECT_TRUE(got.warnings.empty());
    expect_vec3(got.buffers.positions, 1, 1.5, 0, 0);
    expect_vec3(got.buffers.positions, 2, 0.5, 1.0, 0);
    const double r = 1 / std::sqrt(1.25);  // (0.5, 0, 1) normalized
    expect_vec3(got.buffers.normals, 0, 0.5 * r, 0, r);

    g.doc["nodes"][0]["weights"] = {1.0, 0.0};
    g.save(path);
    got = io::read_gltf_mesh(path);
    expect_vec3(got.buffers.positions, 1, 1, 0, 0);
    expect_vec3(got.buffers.positions, 2, 0.5, 1.5, 0);

    g.doc["nodes"][0]["weights"] = {1.0};
    g.save(path);
    EXPECT_THROW(io::read_gltf(path), core::IOError);  // 2 targets, 1 weight
}

TEST(GltfConformance, SkinsAreNotAppliedAndSaySo) {
    auto g = one_primitive({0, 0, 0, 1, 0, 0, 0, 1, 0}, 4);
    g.doc["nodes"] =
        json::array({{{"mesh", 0}, {"skin", 0}, {"translation", {0, 0, 2}}}, json::object()});
    g.doc["scenes"] = json::array({{{"nodes", {0, 1}}}});
    g.doc["skins"] = json::array({{{"joints", {1}}}});
    const auto path = scratch_dir() / "skin.gltf";
    g.save(path);
    const auto got = io::read_gltf_mesh(path);
    ASSERT_EQ(got.warnings.size(), 1u);
    EXPECT_EQ(got.warnings[0].code, "SKIN_NOT_APPLIED");
    EXPECT_NE(got.warnings[0].message.find("nodes[0] has skins[0]"), std::string::npos)
        << got.warnings[0].message;
    EXPECT_EQ(got.buffers.positions[2], 2.0f);
}

TEST(GltfConformance, CompressionIsRefusedOtherRequiredExtensionsAreListed) {
    const auto dir = scratch_dir();
    for (const char* ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"}) {
        auto g = one_primitive({0, 0, 0, 1, 0, 0, 0, 1, 0}, 4);
        g.doc["extensionsUsed"] = {ext};
        g.doc["extensionsRequired"] = {ext};
        g.save(dir / "compressed.gltf");
        expect_read_error(dir / "compressed.gltf", std::string("requires the extension ") + ext);
    }
    auto g = one_primitive({0, 0, 0, 1, 0, 0, 0, 1, 0}, 4);
    g.doc["extensionsUsed"] = {"KHR_texture_transform", "KHR_materials_unlit"};
    g.doc["extensionsRequired"] = {"KHR_texture_transform"};
    g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] =
        g.accessor(std::vector<float>{0, 0, 1, 0, 0, 1}.data(), 24, 5126, "VEC2", 3);
    g.save(dir / "texture_transform.gltf");
    const auto s = io::summarize_gltf(dir / "texture_transform.gltf");
    EXPECT_EQ(s.triangles, 1u);
    EXPECT_EQ(s.extensions_required, (std::vector<std::string>{"KHR_texture_transform"}));
    ASSERT_EQ(s.drawn.size(), 1u);
    // The UVs are read (and kept); the transform the extension would apply to them is not.
    EXPECT_EQ(s.drawn[0].attributes, (std::vector<std::string>{"POSITION", "TEXCOORD_0"}));
    EXPECT_TRUE(s.drawn[0].ignored.empty());
}
