// The Khronos sample models of tests/data/khronos/ (see its README.md and models.json): each is
// read by subdivkit and by an independent reader, three.js's GLTFLoader in Node
// (tools/three_reference.mjs), whose triangle counts, vertex counts and bounding boxes after
// morph targets and node transforms must agree; each gives exactly the warnings models.json
// lists; and each renders to an image where the model covers pixels.

#include "support/process.h"
#include "support/test_dirs.h"

#include "subdivkit/io/gltf.h"
#include "subdivkit/io/gltf_scene.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/render/scene_render.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#ifndef SUBDIVKIT_NODE_EXE
#error "SUBDIVKIT_NODE_EXE must name node"
#endif

using namespace subdivkit;
namespace fs = std::filesystem;

namespace {

fs::path khronos() { return test::source_dir() / "tests" / "data" / "khronos"; }

const nlohmann::json& models() {
    static const nlohmann::json m =
        nlohmann::json::parse(test::slurp(khronos() / "models.json"))["models"];
    return m;
}

/// three.js's reading of `files`, by file path.
std::map<std::string, nlohmann::json> three_read(const std::vector<std::string>& files) {
    const auto dir = test::test_dir("khronos");
    std::vector<std::string> args{(test::source_dir() / "tools" / "three_reference.mjs").string()};
    args.insert(args.end(), files.begin(), files.end());
    const auto r = test::run(SUBDIVKIT_NODE_EXE, args, dir, dir);
    EXPECT_EQ(r.status, 0) << "three_reference.mjs failed (tools/setup.sh --tests installs three): "
                           << r.err;
    std::map<std::string, nlohmann::json> out;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) {
        auto j = nlohmann::json::parse(line);
        out[j["file"].get<std::string>()] = j;
    }
    return out;
}

std::vector<std::string> model_files() {
    std::vector<std::string> files;
    for (const auto& [name, entry] : models().items()) files.push_back((khronos() / name).string());
    return files;
}

}  // namespace

TEST(KhronosSamples, CorpusIsCompleteAndSmall) {
    ASSERT_GE(models().size(), 6u);
    std::uintmax_t bytes = 0;
    for (const auto& [name, entry] : models().items()) {
        ASSERT_TRUE(fs::exists(khronos() / name)) << name;
        bytes += fs::file_size(khronos() / name);
        for (const char* key : {"source", "commit", "licence"})
            EXPECT_TRUE(entry.contains(key)) << name << key;
    }
    EXPECT_LT(bytes, 2u << 20);
}

TEST(KhronosSamples, CountsAndBoundsEqualThreeJs) {
    const auto files = model_files();
    const auto three = three_read(files);
    ASSERT_EQ(three.size(), files.size());
    for (const auto& file : files) {
        const auto s = io::summarize_gltf(file);
        const auto& t = three.at(file);
        EXPECT_EQ(s.triangles, t["triangles"].get<std::size_t>()) << file;
        EXPECT_EQ(s.vertices, t["vertices"].get<std::size_t>()) << file;
        // Float positions against three.js's (double matrix products of the same floats):
        // 1e-6 of the model's size covers the rounding of the transformed float32.
        double size = 1;
        for (int k = 0; k < 3; ++k) size = std::max(size, s.max[k] - s.min[k]);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(s.min[k], t["min"][k].get<double>(), 1e-6 * size) << file << " min " << k;
            EXPECT_NEAR(s.max[k], t["max"][k].get<double>(), 1e-6 * size) << file << " max " << k;
        }
    }
}

TEST(KhronosSamples, TheComparisonSeesAMorphOrTransformError) {
    // Negative control: SimpleMorph with its default weights (0.5, 0.5) zeroed, and
    // MeshPrimitiveModes without its node translations, as three.js reads them, differ from
    // subdivkit's readings of the originals by far more than the tolerance above: the
    // comparison catches unapplied morph weights (what issue 18 found) and dropped transforms.
    const auto dir = test::test_dir("khronos_control");
    auto morph = nlohmann::json::parse(test::slurp(khronos() / "SimpleMorph.gltf"));
    morph["meshes"][0]["weights"] = {0.0, 0.0};
    std::ofstream(dir / "morph.gltf") << morph.dump();
    auto modes = nlohmann::json::parse(test::slurp(khronos() / "MeshPrimitiveModes.gltf"));
    for (auto& n : modes["nodes"]) n.erase("translation");
    std::ofstream(dir / "modes.gltf") << modes.dump();
    const auto three = three_read({(dir / "morph.gltf").string(), (dir / "modes.gltf").string()});
    ASSERT_EQ(three.size(), 2u);
    const auto morph_ours = io::summarize_gltf(khronos() / "SimpleMorph.gltf");
    EXPECT_EQ(morph_ours.max[1], 1.5);  // apex 0.5 + 0.5 · 1 + 0.5 · 1
    EXPECT_EQ(three.at((dir / "morph.gltf").string())["max"][1].get<double>(), 0.5);
    const auto modes_ours = io::summarize_gltf(khronos() / "MeshPrimitiveModes.gltf");
    EXPECT_EQ(modes_ours.max[1], -2.0);
    EXPECT_EQ(three.at((dir / "modes.gltf").string())["max"][1].get<double>(), 1.0);
}

TEST(KhronosSamples, WarningsAreExactlyTheListedOnes) {
    for (const auto& [name, entry] : models().items()) {
        const auto got = io::read_gltf_mesh(khronos() / name);
        const auto& want = entry["warnings"];
        ASSERT_EQ(got.warnings.size(), want.size())
            << name << (got.warnings.empty() ? "" : ": " + got.warnings[0].message);
        for (std::size_t i = 0; i < want.size(); ++i) {
            EXPECT_EQ(got.warnings[i].code, want[i][0].get<std::string>()) << name << " " << i;
            EXPECT_NE(got.warnings[i].message.find(want[i][1].get<std::string>()),
                      std::string::npos)
                << name << " " << i << ": " << got.warnings[i].message;
        }
    }
}

TEST(KhronosSamples, InfoNamesTheTexturesItDoesNotUse) {
    // Duck's and BoxTextured's base colour textures are not used (no image is decoded): each
    // drawn primitive's report lists them as ignored, as `info` prints them; Box, without
    // textures, ignores nothing (control).
    for (const char* name : {"Duck.gltf", "BoxTextured.gltf"}) {
        const auto s = io::summarize_gltf(khronos() / name);
        ASSERT_EQ(s.drawn.size(), 1u) << name;
        EXPECT_EQ(s.drawn[0].ignored,
                  std::vector<std::string>{"materials[0].pbrMetallicRoughness.baseColorTexture"})
            << name;
    }
    const auto box = io::summarize_gltf(khronos() / "Box.gltf");
    ASSERT_EQ(box.drawn.size(), 1u);
    EXPECT_TRUE(box.drawn[0].ignored.empty());
}

namespace {

/// `name` framed by a camera on +z looking at its bounding box's centre (the file's own camera,
/// if any, applies first and is replaced here), 64 × 64 on black, every covered pixel lit
/// whatever the light; each material drawn as `render` draws it (one draw per material).
/// `shift` moves the camera sideways by that fraction of the model's radius (for controls).
raster::Image framed_render(const std::string& name, double shift = 0.0) {
    const auto file = khronos() / name;
    const auto read = io::read_gltf_mesh(file);
    const auto s = io::summarize_gltf(file);
    auto sc = io::read_gltf_scene(file);
    sc.image.width = sc.image.height = 64;
    sc.image.background = {0, 0, 0};
    sc.cull = scene::Cull::none;
    sc.two_sided = true;
    const glm::dvec3 lo(s.min[0], s.min[1], s.min[2]), hi(s.max[0], s.max[1], s.max[2]);
    const double radius = glm::length(hi - lo) / 2.0;
    const glm::dvec3 centre = (lo + hi) / 2.0 + glm::dvec3(shift * radius, 0, 0);
    sc.camera.target = centre;
    sc.camera.up = {0, 1, 0};
    sc.camera.fovy = 45;
    sc.camera.aspect = std::nullopt;
    sc.camera.eye = centre + glm::dvec3(0, 0, 1.3 * radius / std::tan(glm::radians(22.5)));
    sc.camera.near = 0.01 * radius;
    sc.camera.far = 10 * radius + 10;
    const auto lit = [](scene::Material& m) {
        m.ka = {0.3, 0.3, 0.3};
        m.ke = {0.2, 0.2, 0.2};
    };
    lit(sc.material);
    sc.objects = io::gltf_material_objects(file, read, sc);
    for (auto& o : sc.objects) {
        lit(o.material);
        o.two_sided.reset();  // this scene's two-sided drawing for every material
    }
    return render::render_scene(sc, sc.objects.empty() ? &read.buffers : nullptr, {.threads = 1});
}

std::size_t covered_pixels(const raster::Image& image, std::size_t* border = nullptr) {
    std::size_t covered = 0;
    if (border) *border = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const auto* p = &image.rgb[static_cast<std::size_t>(3 * (y * image.width + x))];
            if (p[0] || p[1] || p[2]) {
                ++covered;
                if (border && (x == 0 || y == 0 || x == image.width - 1 || y == image.height - 1))
                    ++*border;
            }
        }
    return covered;
}

/// Pixels where some channel differs by more than 16 of 255.
std::size_t pixels_apart(const raster::Image& a, const raster::Image& b) {
    if (a.width != b.width || a.height != b.height)
        return static_cast<std::size_t>(a.width * a.height);
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
        bool apart = false;
        for (std::size_t k = 0; k < 3; ++k)
            apart = apart || std::abs(int{a.rgb[i + k]} - int{b.rgb[i + k]}) > 16;
        n += apart;
    }
    return n;
}

fs::path golden(const std::string& name) {
    return khronos() / "golden" / (fs::path(name).stem().string() + ".png");
}

}  // namespace

TEST(KhronosSamples, RendersShowTheModel) {
    // Each model covers the number of pixels models.json states ("covered": [min, max], the
    // counts this renderer gave ±10 %), and stays inside the frame (no covered pixel on the
    // border).
    for (const auto& [name, entry] : models().items()) {
        std::size_t border = 0;
        const std::size_t covered = covered_pixels(framed_render(name), &border);
        RecordProperty(name + "_covered_pixels", static_cast<int>(covered));
        ASSERT_TRUE(entry.contains("covered")) << name;
        EXPECT_GE(covered, entry["covered"][0].get<std::size_t>()) << name;
        EXPECT_LE(covered, entry["covered"][1].get<std::size_t>()) << name;
        EXPECT_EQ(border, 0u) << name;
    }
}

TEST(KhronosSamples, RendersMatchTheirGoldenImages) {
    // tests/data/khronos/golden/<model>.png: framed_render as this renderer draws it. At most
    // 8 of the 4096 pixels may differ by more than 16/255 (0 differ on the machine that made
    // them; the margin is for other compilers' rounding of the shading). The negative control
    // renders each model with the camera moved sideways by 10 % of its radius (about 3 pixels),
    // which must differ from the golden image in more than 40 pixels.
    // Regenerate (after a deliberate change of the renderer or the models):
    //   SUBDIVKIT_UPDATE_GOLDEN=1 build/tests/io/khronos_test --gtest_filter='*GoldenImages'
    const bool update = std::getenv("SUBDIVKIT_UPDATE_GOLDEN") != nullptr;
    std::vector<std::string> names;
    std::vector<raster::Image> renders;
    for (const auto& [name, entry] : models().items()) {
        names.push_back(name);
        renders.push_back(framed_render(name));
        if (update) {
            fs::create_directories(golden(name).parent_path());
            raster::write_png(golden(name), renders.back());
        }
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
        ASSERT_TRUE(fs::exists(golden(names[i]))) << golden(names[i]);
        const auto want = raster::read_png(golden(names[i]));
        const std::size_t apart = pixels_apart(renders[i], want);
        RecordProperty(names[i] + "_pixels_apart", static_cast<int>(apart));
        EXPECT_LE(apart, 8u) << names[i];
        const std::size_t moved = pixels_apart(framed_render(names[i], 0.1), want);
        RecordProperty(names[i] + "_pixels_apart_moved", static_cast<int>(moved));
        EXPECT_GT(moved, 40u) << names[i];
    }
}

TEST(GltfCamera, AnAspectRatioOtherThanTheImagesIsNotStretched) {
    // A unit square facing a glTF camera whose aspectRatio is 1.5, rendered 64 × 64: fitted,
    // its silhouette stays square (what three.js and Blender show); the control renders the
    // camera's aspect as it is and squashes it to 1/1.5 (issue 18: Duck.gltf squashed).
    const auto dir = test::test_dir("camera_aspect");
    core::MeshBuffers square;
    square.positions = {-0.5f, -0.5f, 0, 0.5f, -0.5f, 0, 0.5f, 0.5f, 0, -0.5f, 0.5f, 0};
    square.indices = {0, 1, 2, 0, 2, 3};
    io::write_gltf(dir / "square.gltf", square,
                   {.material = scene::Material{}, .embed_buffers = true});
    auto doc = nlohmann::json::parse(test::slurp(dir / "square.gltf"));
    doc["cameras"] = {
        {{"type", "perspective"},
         {"perspective", {{"aspectRatio", 1.5}, {"yfov", 0.6}, {"znear", 0.1}, {"zfar", 10}}}}};
    doc["nodes"].push_back({{"camera", 0}, {"translation", {0, 0, 3}}});
    doc["scenes"][0]["nodes"].push_back(1);
    std::ofstream(dir / "square.gltf") << doc.dump();

    const auto mesh = io::read_gltf(dir / "square.gltf");
    const auto base = io::read_gltf_scene(dir / "square.gltf");
    ASSERT_EQ(base.camera.aspect, std::optional<double>(1.5));
    const auto silhouette = [&](scene::Scene s) {
        s.image.width = s.image.height = 64;
        s.material.ke = {1, 1, 1};
        const auto image = raster::render(mesh, s, {.threads = 1});
        int x0 = 64, x1 = -1, y0 = 64, y1 = -1;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x)
                if (image.rgb[static_cast<std::size_t>(3 * (y * 64 + x))]) {
                    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y),
                    y1 = std::max(y1, y);
                }
        return static_cast<double>(x1 - x0 + 1) / (y1 - y0 + 1);
    };
    auto fitted = base;
    fitted.image.width = fitted.image.height = 64;
    const auto note = io::fit_gltf_camera_aspect(fitted, base.camera.aspect);
    ASSERT_TRUE(note.has_value());
    EXPECT_NE(note->find("aspectRatio 1.5 differs from the image's 64x64"), std::string::npos)
        << *note;
    EXPECT_FALSE(fitted.camera.aspect.has_value());
    EXPECT_NEAR(silhouette(fitted), 1.0, 0.05);
    EXPECT_NEAR(silhouette(base), 1 / 1.5, 0.05);  // negative control: stretched
    // An image of the camera's aspect, or an aspect the scene file set, is left alone.
    auto same = base;
    same.image.width = 96;
    same.image.height = 64;
    EXPECT_FALSE(io::fit_gltf_camera_aspect(same, base.camera.aspect).has_value());
    auto chosen = base;
    chosen.camera.aspect = 2.0;
    EXPECT_FALSE(io::fit_gltf_camera_aspect(chosen, base.camera.aspect).has_value());
}

// ---------------------------------------------------------------------------------------------
// subdivkit subdivide on the sample models
// ---------------------------------------------------------------------------------------------

namespace {

/// Edges used by exactly one triangle (0 for a closed mesh).
std::size_t boundary_edges(const core::MeshBuffers& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            auto a = m.indices[3 * t + static_cast<std::size_t>(k)],
                 b = m.indices[3 * t + static_cast<std::size_t>((k + 1) % 3)];
            ++uses[{std::min(a, b), std::max(a, b)}];
        }
    return static_cast<std::size_t>(std::count_if(uses.begin(), uses.end(),
                                                  [](const auto& u) { return u.second == 1; }));
}

}  // namespace

TEST(SubdivideCli, BoxStaysClosedWithFourToTheNTriangles) {
    const auto dir = test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT) / "subdivide");
    const auto box = (khronos() / "Box.gltf").string();
    for (int levels : {1, 2, 3}) {
        const auto out = "box" + std::to_string(levels) + ".glb";
        const auto r = test::run(SUBDIVKIT_EXE,
                                 {"subdivide", box, "--levels", std::to_string(levels), "-o", out},
                                 dir, dir);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("closed"), std::string::npos) << r.out;
        const auto got = io::read_gltf(dir / out);
        EXPECT_EQ(got.triangle_count(), 12u << (2 * levels));
        EXPECT_EQ(boundary_edges(got), 0u);  // welded: the 24 split corners are one surface
        EXPECT_TRUE(got.has_normals());
    }
    // Projected onto a sphere of radius 0.8: every vertex on it (to float rounding).
    auto r = test::run(SUBDIVKIT_EXE,
                       {"subdivide", box, "--levels", "3", "--project", "sphere:0,0,0,0.8", "-o",
                        "ball.gltf"},
                       dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto ball = io::read_gltf(dir / "ball.gltf");
    for (std::size_t v = 0; v < ball.vertex_count(); ++v) {
        const double x = ball.positions[3 * v], y = ball.positions[3 * v + 1],
                     z = ball.positions[3 * v + 2];
        const double len = std::sqrt(x * x + y * y + z * z);
        // The box's corners (radius √3/2 ≈ 0.866) are old vertices and never move.
        if (std::abs(len - std::sqrt(0.75)) > 1e-6) {
            EXPECT_NEAR(len, 0.8, 1e-6) << v;
        }
    }
    // 1→3 and √3: 3^N.
    for (const char* scheme : {"centroid", "incenter", "sqrt3"}) {
        r = test::run(SUBDIVKIT_EXE,
                      {"subdivide", box, "--scheme", scheme, "--levels", "2", "-o",
                       std::string(scheme) + ".glb"},
                      dir, dir);
        ASSERT_EQ(r.status, 0) << r.err;
        const auto got = io::read_gltf(dir / (std::string(scheme) + ".glb"));
        EXPECT_EQ(got.triangle_count(), 12u * 9u) << scheme;
        EXPECT_EQ(boundary_edges(got), 0u) << scheme;
    }
    // Negative control of the closedness check: an open model stays open.
    r = test::run(SUBDIVKIT_EXE,
                  {"subdivide", (khronos() / "TriangleWithoutIndices.gltf").string(), "-o",
                   "open.glb"},
                  dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(boundary_edges(io::read_gltf(dir / "open.glb")), 6u);  // 3 sides, each halved
}

TEST(SubdivideCli, BadRequestsExitTwoAndWriteNothing) {
    const auto dir = test::test_dir("subdivide_bad");
    const auto box = (khronos() / "Box.gltf").string();
    const std::vector<std::vector<std::string>> bad = {
        {"--scheme", "loop"},        {"--levels", "-1"},    {"--levels", "30"},
        {"--project", "sphere:1,2"}, {"--project", "cube"}, {"--normals", "magic"},
        {"--scene-index", "4"}};
    for (const auto& extra : bad) {
        std::vector<std::string> args{"subdivide", box, "-o", "out.glb"};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = test::run(SUBDIVKIT_EXE, args, dir, dir);
        EXPECT_EQ(r.status, 2) << extra[0] << " " << extra[1] << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_TRUE(test::entries(dir).empty()) << extra[0];
    }
    const auto r = test::run(SUBDIVKIT_EXE, {"subdivide", "missing.glb", "-o", "out.glb"}, dir,
                             dir);
    EXPECT_EQ(r.status, 3) << r.err;
    EXPECT_TRUE(test::entries(dir).empty());
}

// ---------------------------------------------------------------------------------------------
// UVs and colours through `subdivide`: seams kept, values interpolated inside their own face
// ---------------------------------------------------------------------------------------------

namespace {

/// The values of attribute `name` of triangle t's corners (width 2 or more; the first two).
std::array<std::array<double, 2>, 3> corner_uvs(const core::MeshBuffers& m, const std::string& name,
                                                std::size_t t) {
    const auto it = std::find_if(m.attributes.begin(), m.attributes.end(),
                                 [&](const auto& a) { return a.name == name; });
    EXPECT_NE(it, m.attributes.end()) << name;
    std::array<std::array<double, 2>, 3> out{};
    if (it == m.attributes.end()) return out;
    for (std::size_t k = 0; k < 3; ++k) {
        const auto v = m.indices[3 * t + k];
        out[k] = {it->values[v * it->width], it->values[v * it->width + 1]};
    }
    return out;
}

double cross2(const std::array<double, 2>& a, const std::array<double, 2>& b,
              const std::array<double, 2>& c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/// Corners of `out` whose UV lies outside the UV triangle of their source face (t / fan) of
/// `in`, to float rounding.
std::size_t uvs_outside_source(const core::MeshBuffers& in, const core::MeshBuffers& out,
                               std::size_t fan) {
    std::size_t bad = 0;
    for (std::size_t t = 0; t < out.triangle_count(); ++t) {
        const auto hull = corner_uvs(in, "TEXCOORD_0", t / fan);
        const double s = cross2(hull[0], hull[1], hull[2]) >= 0 ? 1.0 : -1.0;
        for (const auto& p : corner_uvs(out, "TEXCOORD_0", t)) {
            bool inside = true;
            for (int k = 0; k < 3; ++k)
                inside = inside && s * cross2(hull[k], hull[(k + 1) % 3], p) >= -1e-6;
            bad += !inside;
        }
    }
    return bad;
}

/// Boundary edges of the surface welded by position (seams are not boundaries).
std::size_t welded_boundary_edges(const core::MeshBuffers& m) {
    std::map<std::array<float, 3>, std::uint32_t> ids;
    core::MeshBuffers w;
    for (auto v : m.indices) {
        const std::array<float, 3> p{m.positions[3 * v], m.positions[3 * v + 1],
                                     m.positions[3 * v + 2]};
        w.indices.push_back(ids.emplace(p, static_cast<std::uint32_t>(ids.size())).first->second);
    }
    return boundary_edges(w);
}

}  // namespace

TEST(SubdivideCli, TexturedBoxKeepsItsUvSeams) {
    // BoxTextured: 24 corners on 8 positions, every cube edge a UV seam. Every output corner's
    // UV lies in its source face's UV triangle (nothing stretched across a seam), the welded
    // surface stays closed, and 1→4 gives 4^N times the faces. (The negative control, UVs
    // welded with the positions, is CornerAttributes.NegativeControlWeldedUvsStretchAcrossSeams.)
    const auto dir = test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT) / "subdivide_uv");
    const auto file = khronos() / "BoxTextured.gltf";
    const auto in = io::read_gltf(file);
    ASSERT_EQ(in.attributes.size(), 1u);
    ASSERT_EQ(in.attributes[0].name, "TEXCOORD_0");
    for (const auto& [scheme, fan_base] : {std::pair{"midpoint", 4u}, std::pair{"incenter", 3u}}) {
        for (int levels : {1, 2}) {
            const auto out = std::string(scheme) + std::to_string(levels) + ".glb";
            const auto r = test::run(SUBDIVKIT_EXE,
                                     {"subdivide", file.string(), "--scheme", scheme, "--levels",
                                      std::to_string(levels), "--normals", "keep", "-o", out},
                                     dir, dir);
            ASSERT_EQ(r.status, 0) << r.err;
            EXPECT_NE(r.out.find("per corner: NORMAL, TEXCOORD_0"), std::string::npos) << r.out;
            const auto got = io::read_gltf(dir / out);
            const std::size_t fan = levels == 1 ? fan_base : fan_base * fan_base;
            EXPECT_EQ(got.triangle_count(), 12 * fan) << out;
            EXPECT_EQ(welded_boundary_edges(got), 0u) << out;
            EXPECT_EQ(uvs_outside_source(in, got, fan), 0u) << out;
            // Kept normals: a cube's sides stay flat, so every normal is one of the six axes.
            for (std::size_t i = 0; i < got.normals.size(); ++i)
                EXPECT_TRUE(got.normals[i] == 0.0f || std::abs(got.normals[i]) == 1.0f)
                    << out << " " << i;
        }
    }
}

TEST(SubdivideCli, VertexColoursStayTheLinearFunctionTheyWere) {
    // BoxVertexColors' colour is its position (README: the vertex at (1, 1, 0) is yellow), a
    // linear function, which the midpoint and centroid rules reproduce exactly at every new
    // corner: colour = position at every output vertex, to float rounding.
    const auto dir = test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT) / "subdivide_colour");
    const auto file = khronos() / "BoxVertexColors.gltf";
    for (const char* scheme : {"midpoint", "centroid", "sqrt3"}) {
        const auto out = std::string(scheme) + ".gltf";
        const auto r = test::run(
            SUBDIVKIT_EXE,
            {"subdivide", file.string(), "--scheme", scheme, "--levels", "2", "-o", out}, dir, dir);
        ASSERT_EQ(r.status, 0) << r.err;
        const auto got = io::read_gltf(dir / out);
        ASSERT_EQ(got.attributes.size(), 1u);
        const auto& c = got.attributes[0];
        ASSERT_EQ(c.name, "COLOR_0");
        ASSERT_EQ(c.width, 3u);
        std::size_t off = 0;
        for (std::size_t v = 0; v < got.vertex_count(); ++v)
            for (std::size_t k = 0; k < 3; ++k)
                off += std::abs(c.values[3 * v + k] - got.positions[3 * v + k]) > 1e-6f;
        EXPECT_EQ(off, 0u) << scheme;
        EXPECT_EQ(welded_boundary_edges(got), 0u) << scheme;
    }
}

namespace {

/// The attribute `name` of `m` (a test failure when missing).
core::VertexAttribute& attribute(core::MeshBuffers& m, const std::string& name) {
    const auto it = std::find_if(m.attributes.begin(), m.attributes.end(),
                                 [&](const auto& a) { return a.name == name; });
    EXPECT_NE(it, m.attributes.end()) << name;
    if (it == m.attributes.end()) return m.attributes.emplace_back();
    return *it;
}

/// Positions that carry more than one TEXCOORD_0 value: the vertices on a UV seam.
std::size_t uv_seam_positions(core::MeshBuffers m) {
    const auto& uv = attribute(m, "TEXCOORD_0");
    std::map<std::array<float, 3>, std::set<std::array<float, 2>>> uvs;
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
        uvs[{m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]}].insert(
            {uv.values[2 * v], uv.values[2 * v + 1]});
    return static_cast<std::size_t>(std::count_if(uvs.begin(), uvs.end(), [](const auto& p) {
        return p.second.size() > 1;
    }));
}

}  // namespace

TEST(SubdivideCli, DuckKeepsItsUvSeamsAndStaysClosed) {
    // Duck: 4212 triangles on 2399 corners at 2108 positions; welded by position it is closed,
    // 163 positions carry two or more UVs and 166 of its 6318 edges are UV seams (the two
    // faces give the edge's ends different UVs) — the seams of its texture atlas, counted by a
    // separate Python reading of the file. Subdivided by `subdivide`: every output corner's
    // UV lies in the UV triangle of its source face (nothing stretched across a seam), the
    // welded surface stays closed, 1→4 gives 4^N times the faces, 1→3 3^N, and the seams stay
    // seams: 1→4 splits each seam edge at a new seam position (each level doubles the seam
    // edges), so there are 163 + 166 · (2^N − 1) seam positions; 1→3 adds none (its new
    // points are inside faces). three.js reads the level-2 output with 16 × 4212
    // triangles and the input's bounding box (the midpoint rule adds only points on the input's
    // faces). Negative control: the level-1 output with its UVs welded by position (each
    // position keeping one UV, as a reader that ignores seams would) puts corners outside
    // their source face's UV triangle, and no seam positions are left.
    const auto dir = test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT) / "subdivide_duck");
    const auto file = khronos() / "Duck.gltf";
    const auto in = io::read_gltf(file);
    ASSERT_EQ(in.triangle_count(), 4212u);
    ASSERT_EQ(in.vertex_count(), 2399u);
    ASSERT_EQ(welded_boundary_edges(in), 0u);
    const std::size_t in_seams = uv_seam_positions(in);
    EXPECT_EQ(in_seams, 163u);
    const auto box = io::summarize_gltf(file);
    struct Run {
        const char* scheme;
        int levels;
        std::size_t fan;
    };
    for (const Run run : {Run{"midpoint", 1, 4}, Run{"midpoint", 2, 16}, Run{"incenter", 1, 3},
                          Run{"centroid", 2, 9}}) {
        const auto out = std::string(run.scheme) + std::to_string(run.levels) + ".glb";
        const auto r = test::run(SUBDIVKIT_EXE,
                                 {"subdivide", file.string(), "--scheme", run.scheme, "--levels",
                                  std::to_string(run.levels), "-o", out},
                                 dir, dir);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("TEXCOORD_0"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("closed"), std::string::npos) << r.out;
        auto got = io::read_gltf(dir / out);
        EXPECT_EQ(got.triangle_count(), 4212 * run.fan) << out;
        EXPECT_EQ(welded_boundary_edges(got), 0u) << out;
        EXPECT_EQ(uvs_outside_source(in, got, run.fan), 0u) << out;
        const std::size_t seams = uv_seam_positions(got);
        RecordProperty(out + "_seam_positions", static_cast<int>(seams));
        const bool one_to_four = std::string(run.scheme) == "midpoint";
        EXPECT_EQ(seams, one_to_four ? 163u + 166u * ((1u << run.levels) - 1u) : 163u) << out;
        if (run.levels == 1 && one_to_four) {
            // Negative control: one UV per position.
            auto& uv = attribute(got, "TEXCOORD_0");
            std::map<std::array<float, 3>, std::array<float, 2>> first;
            for (std::size_t v = 0; v < got.vertex_count(); ++v) {
                const auto it = first.emplace(
                    std::array<float, 3>{got.positions[3 * v], got.positions[3 * v + 1],
                                         got.positions[3 * v + 2]},
                    std::array<float, 2>{uv.values[2 * v], uv.values[2 * v + 1]});
                uv.values[2 * v] = it.first->second[0];
                uv.values[2 * v + 1] = it.first->second[1];
            }
            const std::size_t stretched = uvs_outside_source(in, got, run.fan);
            RecordProperty("welded_uv_corners_outside", static_cast<int>(stretched));
            EXPECT_GT(stretched, 100u);
            EXPECT_EQ(uv_seam_positions(got), 0u);
        }
    }
    const auto three = three_read({(dir / "midpoint2.glb").string()});
    ASSERT_EQ(three.size(), 1u);
    const auto& t = three.begin()->second;
    EXPECT_EQ(t["triangles"].get<std::size_t>(), 16u * 4212u);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(t["min"][k].get<double>(), box.min[k], 1e-6) << k;
        EXPECT_NEAR(t["max"][k].get<double>(), box.max[k], 1e-6) << k;
    }
}

// ---------------------------------------------------------------------------------------------
// Round trip: read → write → read keeps every value bit for bit
// ---------------------------------------------------------------------------------------------

TEST(GltfRoundTrip, EverySampleModelComesBackBitForBit) {
    // Each sample model read (transforms and morphs applied), written as .glb and .gltf, read
    // again: positions, normals, UVs and colours equal as float32 bit patterns, indices equal.
    // The written files are under SUBDIVKIT_GLTF_OUT, which the Khronos validator checks.
    const auto dir = test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT) / "round_trip");
    const auto same_bits = [](const std::vector<float>& a, const std::vector<float>& b) {
        return a.size() == b.size() &&
               (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
    };
    std::size_t with_attributes = 0;
    for (const auto& [name, entry] : models().items()) {
        const auto first = io::read_gltf(khronos() / name);
        with_attributes += !first.attributes.empty();
        for (const char* ext : {".glb", ".gltf"}) {
            const auto out = dir / (fs::path(name).stem().string() + ext);
            io::write_gltf(out, first, {.material = scene::Material{}});
            const auto again =
                io::read_gltf_mesh(out, {.strict = true, .scene = std::nullopt}).buffers;
            EXPECT_TRUE(same_bits(first.positions, again.positions)) << out;
            EXPECT_TRUE(same_bits(first.normals, again.normals)) << out;
            EXPECT_EQ(first.indices, again.indices) << out;
            ASSERT_EQ(first.attributes.size(), again.attributes.size()) << out;
            for (std::size_t a = 0; a < first.attributes.size(); ++a) {
                EXPECT_EQ(first.attributes[a].name, again.attributes[a].name) << out;
                EXPECT_EQ(first.attributes[a].width, again.attributes[a].width) << out;
                EXPECT_TRUE(same_bits(first.attributes[a].values, again.attributes[a].values))
                    << out << " " << a;
            }
        }
    }
    EXPECT_GE(with_attributes, 2u);  // the textured and the coloured box
}

TEST(GltfRoundTrip, NormalizedAndQuantizedAttributesAreRead) {
    // COLOR_0 as normalized uint8 vec4 and uint16 vec3, TEXCOORD_0 as normalized uint16 and as
    // sparse float: read as the specification maps them (c / 255, c / 65535).
    const auto dir = test::test_dir("attributes_quantized");
    core::MeshBuffers tri;
    tri.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    tri.indices = {0, 1, 2};
    io::write_gltf(dir / "t.gltf", tri, {.material = std::nullopt, .embed_buffers = true});
    auto doc = nlohmann::json::parse(test::slurp(dir / "t.gltf"));
    // Extra data appended to buffer 0 as a second buffer (data URI).
    const unsigned char bytes[] = {255,  0,    51,   255,  0,   255,
                                   0,    128,  0,    0,    255, 0,  // uint8 rgba ×3
                                   0xFF, 0xFF, 0,    0,    0,   0x80,
                                   0,    0,    0xFF, 0xFF, 0,   0,  // uint16 uv ×3
                                   0,    0};                        // padding
    static constexpr char b64[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string enc;
    for (std::size_t i = 0; i < sizeof bytes; i += 3) {
        const unsigned n = (bytes[i] << 16) | ((i + 1 < sizeof bytes ? bytes[i + 1] : 0) << 8) |
                           (i + 2 < sizeof bytes ? bytes[i + 2] : 0);
        enc += b64[(n >> 18) & 63];
        enc += b64[(n >> 12) & 63];
        enc += i + 1 < sizeof bytes ? b64[(n >> 6) & 63] : '=';
        enc += i + 2 < sizeof bytes ? b64[n & 63] : '=';
    }
    doc["buffers"].push_back({{"byteLength", sizeof bytes},
                              {"uri", "data:application/octet-stream;base64," + enc}});
    const int buffer = static_cast<int>(doc["buffers"].size()) - 1;
    doc["bufferViews"].push_back({{"buffer", buffer}, {"byteOffset", 0}, {"byteLength", 12}});
    doc["bufferViews"].push_back({{"buffer", buffer}, {"byteOffset", 12}, {"byteLength", 12}});
    const int view = static_cast<int>(doc["bufferViews"].size()) - 2;
    doc["accessors"].push_back({{"bufferView", view},
                                {"componentType", 5121},
                                {"normalized", true},
                                {"count", 3},
                                {"type", "VEC4"}});
    doc["accessors"].push_back({{"bufferView", view + 1},
                                {"componentType", 5123},
                                {"normalized", true},
                                {"count", 3},
                                {"type", "VEC2"}});
    const int acc = static_cast<int>(doc["accessors"].size()) - 2;
    doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = acc;
    doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = acc + 1;
    std::ofstream(dir / "q.gltf") << doc.dump();
    const auto got = io::read_gltf(dir / "q.gltf");
    ASSERT_EQ(got.attributes.size(), 2u);
    EXPECT_EQ(got.attributes[0].name, "COLOR_0");  // the file's name order
    EXPECT_EQ(got.attributes[0].width, 4u);
    EXPECT_EQ(got.attributes[0].values,
              (std::vector<float>{1.0f, 0.0f, 51 / 255.0f, 1.0f, 0.0f, 1.0f, 0.0f, 128 / 255.0f,
                                  0.0f, 0.0f, 1.0f, 0.0f}));
    EXPECT_EQ(got.attributes[1].name, "TEXCOORD_0");
    EXPECT_EQ(got.attributes[1].values,
              (std::vector<float>{1.0f, 0.0f, 0x8000 / 65535.0f, 0.0f, 1.0f, 0.0f}));
    // A colour of non-normalized integers is refused, naming the accessor.
    doc["accessors"][static_cast<std::size_t>(acc)]["normalized"] = false;
    std::ofstream(dir / "bad.gltf") << doc.dump();
    try {
        (void)io::read_gltf(dir / "bad.gltf");
        ADD_FAILURE() << "accepted a non-normalized uint8 colour";
    } catch (const core::IOError& e) {
        EXPECT_NE(std::string(e.what()).find("colours must be float32 or normalized uint8/uint16"),
                  std::string::npos)
            << e.what();
    }
}

// ---------------------------------------------------------------------------------------------
// Several materials per mesh: each primitive drawn with its own
// ---------------------------------------------------------------------------------------------

namespace {

/// `path`: two unit quads side by side in z = 0 facing +z (x in [−1, 0] and [0, 1]), one mesh
/// of two primitives, the left one with materials[0], the right one with materials[1] of
/// `materials`. Returns `path`.
fs::path two_quads(const fs::path& path, const nlohmann::json& materials) {
    core::MeshBuffers quads;
    quads.positions = {-1, -0.5f, 0, 0, -0.5f, 0, 0, 0.5f, 0, -1, 0.5f, 0,
                       0,  -0.5f, 0, 1, -0.5f, 0, 1, 0.5f, 0, 0,  0.5f, 0};
    quads.normals.assign(24, 0.0f);
    for (std::size_t v = 0; v < 8; ++v) quads.normals[3 * v + 2] = 1.0f;
    quads.indices = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    const auto one = fs::path(path).replace_extension(".one.gltf");
    io::write_gltf(one, quads, {.material = std::nullopt, .embed_buffers = true});
    auto doc = nlohmann::json::parse(test::slurp(one));
    auto& prim = doc["meshes"][0]["primitives"][0];
    const auto indices = prim["indices"].get<std::size_t>();
    auto second_half = doc["accessors"][indices];
    doc["accessors"][indices]["count"] = 6;
    second_half["count"] = 6;
    second_half["byteOffset"] = 12;  // six uint16 indices further
    doc["accessors"].push_back(second_half);
    auto right = prim;
    right["indices"] = doc["accessors"].size() - 1;
    right["material"] = 1;
    prim["material"] = 0;
    doc["meshes"][0]["primitives"].push_back(right);
    doc["materials"] = materials;
    std::ofstream(path) << doc.dump();
    return path;
}

}  // namespace

TEST(GltfMaterials, EachPrimitiveIsDrawnWithItsOwnMaterial) {
    // One mesh, two primitives side by side facing the default camera: the left one red, the
    // right one green (base colours). Rendered as `render` does (one object, one draw, per
    // material), the left half is red and the right half green. The negative control draws
    // the merged mesh with the first material only (what the renderer did before): no green.
    const auto dir = test::test_dir("two_materials");
    const auto file = two_quads(
        dir / "two.gltf",
        {{{"name", "red"},
          {"pbrMetallicRoughness", {{"baseColorFactor", {1, 0, 0, 1}}, {"metallicFactor", 0}}}},
         {{"name", "green"},
          {"pbrMetallicRoughness", {{"baseColorFactor", {0, 1, 0, 1}}, {"metallicFactor", 0}}}}});
    const auto read = io::read_gltf_mesh(file);
    ASSERT_EQ(read.primitives.size(), 2u);
    EXPECT_EQ(read.primitives[1].material, 1);
    auto s = io::read_gltf_scene(file);
    s.image.width = s.image.height = 64;
    s.camera.eye = {0, 0, 3};
    s.camera.target = {0, 0, 0};
    const auto halves = [](const raster::Image& image, int& red_left, int& green_right) {
        red_left = green_right = 0;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                const auto* p = &image.rgb[static_cast<std::size_t>(3 * (y * 64 + x))];
                if (x < 30) red_left += p[0] > p[1] + 40;
                if (x > 33) green_right += p[1] > p[0] + 40;
            }
    };
    auto per_material = s;
    per_material.objects = io::gltf_material_objects(file, read, s);
    ASSERT_EQ(per_material.objects.size(), 2u);
    int red = 0, green_px = 0;
    halves(render::render_scene(per_material, nullptr, {.threads = 1}), red, green_px);
    RecordProperty("red_left", red);
    RecordProperty("green_right", green_px);
    EXPECT_GE(red, 200);
    EXPECT_GE(green_px, 200);
    // Negative control: one material for the whole mesh.
    halves(raster::render(read.buffers, s, {.threads = 1}), red, green_px);
    EXPECT_GE(red, 200);
    EXPECT_EQ(green_px, 0);
    // One material: no split (the merged mesh says it all).
    EXPECT_TRUE(io::gltf_material_objects(khronos() / "Box.gltf",
                                          io::read_gltf_mesh(khronos() / "Box.gltf"), s)
                    .empty());
    // The CLI draws the two as two objects.
    const auto r = test::run(SUBDIVKIT_EXE,
                             {"render", file.string(), "--size", "32x32", "-o", "two.png"}, dir,
                             dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("2 object(s)"), std::string::npos) << r.out;
}

namespace {

/// Pixels whose colour is mostly blue (b above r by more than 40/255) and mostly pink (r and b
/// within 40 of each other, both above g by more than 40): BoxAnimated's outer material
/// (0.30, 0.53, 0.80) and inner one (0.80, 0.42, 0.80), lit.
void blue_and_pink(const raster::Image& image, std::size_t& blue, std::size_t& pink) {
    blue = pink = 0;
    for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
        const int r = image.rgb[i], g = image.rgb[i + 1], b = image.rgb[i + 2];
        blue += b > r + 40;
        pink += std::abs(r - b) <= 40 && r > g + 40 && b > g + 40;
    }
}

}  // namespace

TEST(GltfMaterials, BoxAnimatedShowsItsBlueOuterBox) {
    // BoxAnimated (issue 18): a blue outer box (materials[1]) around a pink inner box
    // (materials[0], first in file order). `render` draws each primitive with its own material,
    // so the picture is the blue box; the same holds with the scene's nodes reordered so that
    // the pink box is drawn first. Negative control: the merged mesh drawn with one material,
    // the first drawn one of the reordered file (pink, what a reader taking one material shows):
    // no blue pixel.
    const auto dir = test::test_dir("box_animated");
    const auto file = khronos() / "BoxAnimated.gltf";
    auto doc = nlohmann::json::parse(test::slurp(file));
    ASSERT_EQ(doc["scenes"][0]["nodes"], nlohmann::json({3, 0}));
    doc["scenes"][0]["nodes"] = {0, 3};
    std::ofstream(dir / "reordered.gltf") << doc.dump();
    std::size_t blue = 0, pink = 0;
    for (const auto& model : {file, dir / "reordered.gltf"}) {
        const auto r = test::run(SUBDIVKIT_EXE,
                                 {"render", model.string(), "--size", "64x64", "-o", "box.png"},
                                 dir, dir);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("2 object(s)"), std::string::npos) << r.out;
        blue_and_pink(raster::read_png(dir / "box.png"), blue, pink);
        RecordProperty(model.stem().string() + "_blue", static_cast<int>(blue));
        RecordProperty(model.stem().string() + "_pink", static_cast<int>(pink));
        EXPECT_GE(blue, 800u) << model;  // 900 of the 1156 pixels the box covers
        EXPECT_LE(pink, 9u) << model;    // 0: the inner box is hidden
    }
    const auto read = io::read_gltf_mesh(dir / "reordered.gltf");
    auto s = io::read_gltf_scene(dir / "reordered.gltf");
    s.image.width = s.image.height = 64;
    blue_and_pink(raster::render(read.buffers, s, {.threads = 1}), blue, pink);
    RecordProperty("one_material_blue", static_cast<int>(blue));
    RecordProperty("one_material_pink", static_cast<int>(pink));
    EXPECT_EQ(blue, 0u);
    EXPECT_GE(pink, 800u);
}

namespace {

/// two_quads: materials[0] emits red and is doubleSided, materials[1] emits green and is not.
fs::path two_sided_and_one_sided(const fs::path& dir) {
    const auto pbr = nlohmann::json{{"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 0}};
    return two_quads(dir / "sides.gltf", {{{"name", "red, two-sided"},
                                           {"pbrMetallicRoughness", pbr},
                                           {"emissiveFactor", {1, 0, 0}},
                                           {"doubleSided", true}},
                                          {{"name", "green, one-sided"},
                                           {"pbrMetallicRoughness", pbr},
                                           {"emissiveFactor", {0, 1, 0}}}});
}

void red_and_green(const raster::Image& image, std::size_t& red, std::size_t& green) {
    red = green = 0;
    for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
        red += image.rgb[i] > image.rgb[i + 1] + 40;
        green += image.rgb[i + 1] > image.rgb[i] + 40;
    }
}

}  // namespace

TEST(GltfMaterials, EachDrawHasItsOwnMaterialsSidedness) {
    // Seen from behind (camera at z = −3), the two-sided red quad is drawn and the one-sided
    // green one is culled, as glTF's doubleSided says per material. Negative control: the
    // sidedness of the first drawn material for the whole model (what the reader did before:
    // two-sided) draws the green one too.
    const auto dir = test::test_dir("sidedness");
    const auto file = two_sided_and_one_sided(dir);
    const auto read = io::read_gltf_mesh(file);
    auto s = io::read_gltf_scene(file);
    EXPECT_TRUE(s.two_sided);  // the first drawn material's
    s.image.width = s.image.height = 64;
    s.camera.eye = {0, 0, -3};
    s.camera.target = {0, 0, 0};
    s.objects = io::gltf_material_objects(file, read, s);
    ASSERT_EQ(s.objects.size(), 2u);
    EXPECT_EQ(s.objects[0].two_sided, std::optional<bool>(true));
    EXPECT_EQ(s.objects[1].two_sided, std::optional<bool>(false));
    std::size_t red = 0, green = 0;
    red_and_green(render::render_scene(s, nullptr, {.threads = 1}), red, green);
    RecordProperty("red", static_cast<int>(red));
    EXPECT_GE(red, 200u);
    EXPECT_EQ(green, 0u);
    for (auto& o : s.objects) o.two_sided.reset();  // the scene's (first material's) sidedness
    red_and_green(render::render_scene(s, nullptr, {.threads = 1}), red, green);
    EXPECT_GE(red, 200u);
    EXPECT_GE(green, 200u);
}

TEST(GltfMaterials, ASceneFilesMaterialAndSidesApplyToEveryMaterial) {
    // `render MODEL --scene FILE`: what the scene file sets wins over the glTF file's, for a
    // model of several materials as for one. A scene file with a blue emissive `material`
    // turns both quads blue; `"cull": "none"` draws the one-sided quad from behind too. The
    // control, the same render without the scene file, shows red and green.
    const auto dir = test::test_dir("scene_over_materials");
    const auto file = two_sided_and_one_sided(dir);
    std::ofstream(dir / "front.json")
        << R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}, "image": {"width": 64, "height": 64}})";
    std::ofstream(dir / "blue.json")
        << R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}, "image": {"width": 64, "height": 64},
              "material": {"ka": [0, 0, 0], "kd": [0, 0, 0], "ks": [0, 0, 0], "ke": [0, 0, 1]}})";
    std::ofstream(dir / "behind.json")
        << R"({"camera": {"eye": [0, 0, -3], "target": [0, 0, 0]}, "image": {"width": 64, "height": 64},
              "cull": "none"})";
    const auto draw = [&](const char* scene, std::size_t& red, std::size_t& green,
                          std::size_t& blue) {
        const auto r = test::run(SUBDIVKIT_EXE,
                                 {"render", file.string(), "--scene", scene, "-o", "out.png"}, dir,
                                 dir);
        ASSERT_EQ(r.status, 0) << r.err;
        const auto image = raster::read_png(dir / "out.png");
        red_and_green(image, red, green);
        blue = 0;
        for (std::size_t i = 0; i < image.rgb.size(); i += 3)
            blue += image.rgb[i + 2] > std::max(image.rgb[i], image.rgb[i + 1]) + 40;
    };
    std::size_t red = 0, green = 0, blue = 0;
    draw("front.json", red, green, blue);  // control
    EXPECT_GE(red, 200u);
    EXPECT_GE(green, 200u);
    EXPECT_EQ(blue, 0u);
    draw("blue.json", red, green, blue);
    EXPECT_EQ(red, 0u);
    EXPECT_EQ(green, 0u);
    EXPECT_GE(blue, 400u);
    draw("behind.json", red, green, blue);
    EXPECT_GE(red, 200u);
    EXPECT_GE(green, 200u);
}
