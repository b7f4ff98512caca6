// End to end: `subdivkit radiosity SCENE -o lit.glb --preview lit.png` and `subdivkit render
// --scene` with method radiosity. The glTF goes to ${SUBDIVKIT_GLTF_OUT}/radiosity, which the
// Khronos validator checks afterwards (tests/io, gltf_validate); here it is read back: COLOR_0
// per vertex, KHR_materials_unlit, and the .glb through three.js's GLTFLoader in Node
// (tools/three_reference.mjs). Bad input is one line on stderr, exit 2, no file written.

#include "subdivkit/io/gltf.h"
#include "subdivkit/raster/image.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/process.h"
#include "support/test_dirs.h"

#ifndef SUBDIVKIT_NODE_EXE
#error "SUBDIVKIT_NODE_EXE must name node"
#endif
#ifndef SUBDIVKIT_EXE
#error "SUBDIVKIT_EXE must name the subdivkit executable"
#endif

namespace fs = std::filesystem;

namespace {

using subdivkit::test::Run;

Run cli(const std::vector<std::string>& args, const fs::path& dir) {
    return subdivkit::test::run(SUBDIVKIT_EXE, args, dir, dir);
}

constexpr const char* furnace = R"({"lights": [], "image": {"width": 24, "height": 24},
    "camera": {"eye": [0, 0, 0.9], "target": [0, 0, 0]},
    "material": {"ke": [0.2, 0.2, 0.2], "kd": [0.5, 0.5, 0.5]},
    "objects": [{"box": {"min": [-1,-1,-1], "max": [1,1,1]}, "inward": true, "subdivisions": 2}]})";

TEST(RadiosityCli, WritesAValidUnlitGltfAndAPreview) {
    const auto dir =
        fs::absolute(subdivkit::test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT) / "radiosity"));
    std::ofstream(dir / "room.json") << furnace;
    const auto r = cli({"radiosity", "room.json", "-o", "lit.gltf", "--preview", "lit.png"}, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("48 patches"), std::string::npos) << r.out;
    std::ifstream in(dir / "lit.gltf");
    const auto doc = nlohmann::json::parse(in);
    const auto& prim = doc.at("meshes").at(std::size_t{0}).at("primitives").at(std::size_t{0});
    ASSERT_TRUE(prim.at("attributes").contains("COLOR_0"));
    const auto& colors = doc.at("accessors").at(prim.at("attributes").at("COLOR_0").get<int>());
    EXPECT_EQ(colors.at("count"),
              doc.at("accessors").at(prim.at("attributes").at("POSITION").get<int>()).at("count"));
    // The furnace: every vertex B = e / (1 − ρ) = 0.4.
    EXPECT_NEAR(colors.at("min").at(std::size_t{0}).get<double>(), 0.4, 1e-4);
    EXPECT_NEAR(colors.at("max").at(std::size_t{0}).get<double>(), 0.4, 1e-4);
    EXPECT_TRUE(
        doc.at("materials").at(std::size_t{0}).at("extensions").contains("KHR_materials_unlit"));
    const auto used = doc.at("extensionsUsed").get<std::vector<std::string>>();
    EXPECT_NE(std::find(used.begin(), used.end(), "KHR_materials_unlit"), used.end());
    EXPECT_EQ(subdivkit::io::read_gltf(dir / "lit.gltf").triangle_count(), 48u);
    const auto png = subdivkit::raster::read_png(dir / "lit.png");
    EXPECT_EQ(png.width, 24);
    for (const auto p : png.rgb) ASSERT_EQ(p, 102);  // round(255 · 0.4)
    // The same image by render --scene with the method overridden.
    const auto r2 =
        cli({"render", "--scene", "room.json", "--method", "radiosity", "-o", "render.png"}, dir);
    ASSERT_EQ(r2.status, 0) << r2.err;
    EXPECT_NE(r2.out.find("method radiosity"), std::string::npos) << r2.out;
    EXPECT_EQ(subdivkit::raster::read_png(dir / "render.png").rgb, png.rgb);
}

// The baked .glb as three.js loads it: every triangle, a colour on every vertex equal to the
// furnace's B = e / (1 − ρ) = 0.4 (three.js reads COLOR_0 as linear, as written), and the
// material turned into MeshBasicMaterial by KHR_materials_unlit. Control: the same room
// exported lit (render --export-gltf), which three.js must read with neither.
TEST(RadiosityCli, ThreeJsLoadsTheBakedGlbUnlitWithItsColours) {
    const auto dir = fs::absolute(subdivkit::test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT) /
                                                                  "radiosity_glb"));
    std::ofstream(dir / "room.json") << furnace;
    const auto r = cli({"radiosity", "room.json", "-o", "lit.glb"}, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto lit =
        cli({"render", "--scene", "room.json", "-o", "lit.png", "--export-gltf", "plain.glb"}, dir);
    ASSERT_EQ(lit.status, 0) << lit.err;
    const auto three = subdivkit::test::run(
        SUBDIVKIT_NODE_EXE,
        {(subdivkit::test::source_dir() / "tools" / "three_reference.mjs").string(), "lit.glb",
         "plain.glb"},
        dir, dir);
    ASSERT_EQ(three.status, 0)
        << "three_reference.mjs failed (tools/setup.sh --tests installs three): " << three.err;
    std::istringstream lines(three.out);
    std::string line;
    ASSERT_TRUE(std::getline(lines, line));
    const auto baked = nlohmann::json::parse(line);
    EXPECT_EQ(baked.at("triangles"), 48);
    EXPECT_GT(baked.at("vertices").get<int>(), 0);
    EXPECT_EQ(baked.at("colored_vertices"), baked.at("vertices"));
    for (std::size_t c = 0; c < 3; ++c) {
        EXPECT_NEAR(baked.at("color_min").at(c).get<double>(), 0.4, 1e-4) << c;
        EXPECT_NEAR(baked.at("color_max").at(c).get<double>(), 0.4, 1e-4) << c;
    }
    EXPECT_EQ(baked.at("unlit_meshes"), 1);
    ASSERT_TRUE(std::getline(lines, line));
    const auto plain = nlohmann::json::parse(line);
    EXPECT_EQ(plain.at("triangles"), 48);
    EXPECT_EQ(plain.at("colored_vertices"), 0);
    EXPECT_EQ(plain.at("unlit_meshes"), 0);
}

TEST(RadiosityCli, BadInputIsOneLineWithExitTwoAndNoOutput) {
    const auto dir = fs::absolute(subdivkit::test::fresh_test_dir(fs::current_path() / "work" /
                                                                  "radiosity_cli"));
    struct Case {
        const char* json;
        std::vector<std::string> extra;
        const char* message;
    };
    const Case cases[] = {
        {R"({"objects": [{"sphere": {}, "material": {"kd": [1.5, 0, 0]}}]})",
         {},
         "objects[0].material.kd"},
        {R"({"objects": [{"sphere": {"level": 8}}]})",
         {"--memory-budget", "16"},
         "memory budget of 16 MiB"},
        {R"({"radiosity": {"rays": 0}, "objects": [{"sphere": {}}]})", {}, "radiosity.rays"},
        {R"({"radiosity": {"max_iterations": 3}, "lights": [], "objects": [{"box": {}, "inward": true,
            "material": {"kd": [1, 1, 1], "ke": [1, 1, 1]}}]})",
         {},
         "residual is still"},
        {R"({"lights": []})", {}, "nothing to solve"},
        {R"({"objects": [{"sphere": {}}]})", {"--memory-budget", "-1"}, "--memory-budget"},
    };
    int i = 0;
    for (const auto& c : cases) {
        const std::string scene = "bad" + std::to_string(i++) + ".json";
        std::ofstream(dir / scene) << c.json;
        std::vector<std::string> args{"radiosity", scene, "-o", "out.glb", "--preview", "out.png"};
        args.insert(args.end(), c.extra.begin(), c.extra.end());
        const auto r = cli(args, dir);
        EXPECT_EQ(r.status, 2) << c.json << "\n" << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.json << "\n" << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.json;
        EXPECT_FALSE(fs::exists(dir / "out.png")) << c.json;
    }
}

TEST(RadiosityCli, TheExampleRoomRenders) {
    const auto dir = fs::absolute(subdivkit::test::fresh_test_dir(fs::current_path() / "work" /
                                                                  "radiosity_room"));
    const fs::path scene = subdivkit::test::source_dir() /
                           "data/scenes/objects/radiosity_room.json";
    // Smaller than the gallery's: the same room at a quarter of the patches and a small image.
    std::ifstream scene_file(scene);
    auto doc = nlohmann::json::parse(scene_file);
    doc["image"] = {{"width", 48}, {"height", 48}};
    doc["objects"][std::size_t{0}]["subdivisions"] = 4;
    doc["objects"][2]["subdivisions"] = 4;
    doc["objects"][3]["sphere"]["level"] = 2;
    std::ofstream(dir / "room.json") << doc.dump();
    const auto r = cli({"render", "--scene", "room.json", "-o", "room.png"}, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto png = subdivkit::raster::read_png(dir / "room.png");
    // Colour bleeding: the left half (the red wall) is redder than the right half.
    double left_r = 0, left_g = 0, right_r = 0, right_g = 0;
    for (int y = 0; y < png.height; ++y)
        for (int x = 0; x < png.width; ++x) {
            const std::size_t p = 3 * (static_cast<std::size_t>(y) * png.width + x);
            (x < png.width / 2 ? left_r : right_r) += png.rgb[p];
            (x < png.width / 2 ? left_g : right_g) += png.rgb[p + 1];
        }
    EXPECT_GT(left_r / left_g, 1.5 * right_r / right_g);
    EXPECT_GT(right_g, 0.0);
}

}  // namespace
