// The Khronos sample models of tests/data/khronos/ (see its README.md and models.json): each is
// read by subdivkit and by an independent reader, three.js's GLTFLoader in Node
// (tools/three_reference.mjs), whose triangle counts, vertex counts and bounding boxes after
// morph targets and node transforms must agree; each gives exactly the warnings models.json
// lists; and each renders to an image where the model covers pixels.

#include "support/process.h"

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

fs::path source_dir() {
    const char* src = std::getenv("SUBDIVKIT_SOURCE_DIR");
    return fs::path(src ? src : ".");
}

fs::path khronos() { return source_dir() / "tests" / "data" / "khronos"; }

const nlohmann::json& models() {
    static const nlohmann::json m =
        nlohmann::json::parse(test::slurp(khronos() / "models.json"))["models"];
    return m;
}

/// three.js's reading of `files`, by file path.
std::map<std::string, nlohmann::json> three_read(const std::vector<std::string>& files) {
    const auto dir = test::test_dir("khronos");
    std::vector<std::string> args{(source_dir() / "tools" / "three_reference.mjs").string()};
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
