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

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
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
    EXPECT_EQ(r.status, 0) << "three_reference.mjs failed (tools/setup.sh --tests installs three): " << r.err;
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
        for (const char* key : {"source", "commit", "licence"}) EXPECT_TRUE(entry.contains(key)) << name << key;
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
        ASSERT_EQ(got.warnings.size(), want.size()) << name << (got.warnings.empty() ? "" : ": " + got.warnings[0].message);
        for (std::size_t i = 0; i < want.size(); ++i) {
            EXPECT_EQ(got.warnings[i].code, want[i][0].get<std::string>()) << name << " " << i;
            EXPECT_NE(got.warnings[i].message.find(want[i][1].get<std::string>()), std::string::npos)
                << name << " " << i << ": " << got.warnings[i].message;
        }
    }
}

TEST(KhronosSamples, RendersShowTheModel) {
    // Each model framed by a camera on +z looking at its bounding box's centre (the file's own
    // camera, if any, applies first and is replaced here), 64 × 64: the model covers pixels,
    // and stays inside the frame (no covered pixel on the border).
    for (const auto& [name, entry] : models().items()) {
        const auto file = khronos() / name;
        const auto mesh = io::read_gltf(file);
        const auto s = io::summarize_gltf(file);
        auto sc = io::read_gltf_scene(file);
        sc.image.width = sc.image.height = 64;
        sc.image.background = {0, 0, 0};
        sc.cull = scene::Cull::none;
        sc.two_sided = true;
        sc.material.ka = {0.3, 0.3, 0.3};
        sc.material.ke = {0.2, 0.2, 0.2};  // every covered pixel is lit, whatever the light
        const glm::dvec3 lo(s.min[0], s.min[1], s.min[2]), hi(s.max[0], s.max[1], s.max[2]);
        const glm::dvec3 centre = (lo + hi) / 2.0;
        const double radius = glm::length(hi - lo) / 2.0;
        sc.camera.target = centre;
        sc.camera.up = {0, 1, 0};
        sc.camera.fovy = 45;
        sc.camera.aspect = std::nullopt;
        sc.camera.eye = centre + glm::dvec3(0, 0, 1.3 * radius / std::tan(glm::radians(22.5)));
        sc.camera.near = 0.01 * radius;
        sc.camera.far = 10 * radius + 10;
        const auto image = raster::render(mesh, sc, {.threads = 1});
        std::size_t covered = 0, border = 0;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                const auto* p = &image.rgb[static_cast<std::size_t>(3 * (y * 64 + x))];
                if (p[0] || p[1] || p[2]) {
                    ++covered;
                    if (x == 0 || y == 0 || x == 63 || y == 63) ++border;
                }
            }
        RecordProperty(name + "_covered_pixels", static_cast<int>(covered));
        EXPECT_GE(covered, 200u) << name;
        EXPECT_EQ(border, 0u) << name;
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
    io::write_gltf(dir / "square.gltf", square, {.material = scene::Material{}, .embed_buffers = true});
    auto doc = nlohmann::json::parse(test::slurp(dir / "square.gltf"));
    doc["cameras"] = {{{"type", "perspective"},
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
                    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
                }
        return static_cast<double>(x1 - x0 + 1) / (y1 - y0 + 1);
    };
    auto fitted = base;
    fitted.image.width = fitted.image.height = 64;
    const auto note = io::fit_gltf_camera_aspect(fitted, base.camera.aspect);
    ASSERT_TRUE(note.has_value());
    EXPECT_NE(note->find("aspectRatio 1.5 differs from the image's 64x64"), std::string::npos) << *note;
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
            auto a = m.indices[3 * t + static_cast<std::size_t>(k)], b = m.indices[3 * t + static_cast<std::size_t>((k + 1) % 3)];
            ++uses[{std::min(a, b), std::max(a, b)}];
        }
    return static_cast<std::size_t>(std::count_if(uses.begin(), uses.end(), [](const auto& u) { return u.second == 1; }));
}

}  // namespace

TEST(SubdivideCli, BoxStaysClosedWithFourToTheNTriangles) {
    const auto dir = test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT) / "subdivide");
    const auto box = (khronos() / "Box.gltf").string();
    for (int levels : {1, 2, 3}) {
        const auto out = "box" + std::to_string(levels) + ".glb";
        const auto r = test::run(SUBDIVKIT_EXE, {"subdivide", box, "--levels", std::to_string(levels), "-o", out}, dir, dir);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("closed"), std::string::npos) << r.out;
        const auto got = io::read_gltf(dir / out);
        EXPECT_EQ(got.triangle_count(), 12u << (2 * levels));
        EXPECT_EQ(boundary_edges(got), 0u);  // welded: the 24 split corners are one surface
        EXPECT_TRUE(got.has_normals());
    }
    // Projected onto a sphere of radius 0.8: every vertex on it (to float rounding).
    auto r = test::run(SUBDIVKIT_EXE, {"subdivide", box, "--levels", "3", "--project", "sphere:0,0,0,0.8", "-o", "ball.gltf"}, dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto ball = io::read_gltf(dir / "ball.gltf");
    for (std::size_t v = 0; v < ball.vertex_count(); ++v) {
        const double x = ball.positions[3 * v], y = ball.positions[3 * v + 1], z = ball.positions[3 * v + 2];
        const double len = std::sqrt(x * x + y * y + z * z);
        // The box's corners (radius √3/2 ≈ 0.866) are old vertices and never move.
        if (std::abs(len - std::sqrt(0.75)) > 1e-6) {
            EXPECT_NEAR(len, 0.8, 1e-6) << v;
        }
    }
    // 1→3 and √3: 3^N.
    for (const char* scheme : {"centroid", "incenter", "sqrt3"}) {
        r = test::run(SUBDIVKIT_EXE, {"subdivide", box, "--scheme", scheme, "--levels", "2", "-o", std::string(scheme) + ".glb"}, dir, dir);
        ASSERT_EQ(r.status, 0) << r.err;
        const auto got = io::read_gltf(dir / (std::string(scheme) + ".glb"));
        EXPECT_EQ(got.triangle_count(), 12u * 9u) << scheme;
        EXPECT_EQ(boundary_edges(got), 0u) << scheme;
    }
    // Negative control of the closedness check: an open model stays open.
    r = test::run(SUBDIVKIT_EXE, {"subdivide", (khronos() / "TriangleWithoutIndices.gltf").string(), "-o", "open.glb"}, dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(boundary_edges(io::read_gltf(dir / "open.glb")), 6u);  // 3 sides, each halved
}

TEST(SubdivideCli, BadRequestsExitTwoAndWriteNothing) {
    const auto dir = test::test_dir("subdivide_bad");
    const auto box = (khronos() / "Box.gltf").string();
    const std::vector<std::vector<std::string>> bad = {
        {"--scheme", "loop"}, {"--levels", "-1"}, {"--levels", "30"}, {"--project", "sphere:1,2"},
        {"--project", "cube"}, {"--normals", "magic"}, {"--scene-index", "4"}};
    for (const auto& extra : bad) {
        std::vector<std::string> args{"subdivide", box, "-o", "out.glb"};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = test::run(SUBDIVKIT_EXE, args, dir, dir);
        EXPECT_EQ(r.status, 2) << extra[0] << " " << extra[1] << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_TRUE(test::entries(dir).empty()) << extra[0];
    }
    const auto r = test::run(SUBDIVKIT_EXE, {"subdivide", "missing.glb", "-o", "out.glb"}, dir, dir);
    EXPECT_EQ(r.status, 3) << r.err;
    EXPECT_TRUE(test::entries(dir).empty());
}
