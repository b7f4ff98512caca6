// End to end: `subdivkit render --scene` with Part 2 scenes. Bad input is one line on stderr
// naming the key path, exit status 2, and no output file; the example scenes of data/scenes/
// objects render by both methods.

#include "subdivkit/raster/image.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "support/test_dirs.h"

#ifndef SUBDIVKIT_EXE
#error "SUBDIVKIT_EXE must name the subdivkit executable"
#endif

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Run {
    int status = -1;
    std::string out, err;
};

Run run(const std::string& args, const fs::path& dir) {
    const std::string cmd = "cd '" + dir.string() + "' && '" + std::string(SUBDIVKIT_EXE) + "' " +
                            args + " > .stdout 2> .stderr";
    const int raw = std::system(cmd.c_str());
    Run r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(dir / ".stdout");
    r.err = slurp(dir / ".stderr");
    return r;
}

TEST(RenderSceneCli, BadPart2InputIsOneLineNamingTheKeyWithExitTwoAndNoOutput) {
    const auto dir = fs::absolute(subdivkit::test::fresh_test_dir("render_cli"));
    struct Case {
        const char* json;
        const char* key;
    };
    const Case cases[] = {
        {R"({"objects": [{"sphere": {}, "shiny": true}]})", "objects[0].shiny"},
        {R"({"objects": [{"sphere": {}, "material": {"kr": [0, 0, 1.2]}}]})",
         "objects[0].material.kr"},
        {R"({"objects": [{"material": {}}]})", "objects[0]: an object needs exactly one"},
        {R"({"objects": [{"sphere": {}, "quad": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]]}]})",
         "objects[0]: an object needs exactly one"},
        {R"({"objects": [{"mesh": "missing.glb"}]})", "objects[0].mesh: "},
        {R"({"objects": [{"sphere": {"level": 20}}]})", "objects[0].sphere.level: "},
        {R"({"method": "radiosity", "objects": [{"sphere": {}, "material": {"kd": [2, 0, 0]}}]})",
         "objects[0].material.kd: "},
        {R"({"radiosity": {"tolerance": -1}, "objects": [{"sphere": {}}]})",
         "radiosity.tolerance: "},
        {R"({"method": "raytrace", "shading": "gouraud", "objects": [{"sphere": {}}]})",
         "shading: \"gouraud\""},
    };
    int i = 0;
    for (const auto& c : cases) {
        const auto scene = dir / ("bad" + std::to_string(i++) + ".json");
        std::ofstream(scene) << c.json;
        const auto r = run("render --scene '" + scene.string() + "' -o out.png", dir);
        EXPECT_EQ(r.status, 2) << c.json << "\n" << r.err;
        EXPECT_NE(r.err.find(c.key), std::string::npos) << c.json << "\n" << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(dir / "out.png")) << c.json;
    }
    // --method is checked the same way.
    std::ofstream(dir / "ok.json")
        << R"({"objects": [{"sphere": {"level": 1}}], "shading": "gouraud"})";
    const auto r = run("render --scene ok.json --method raytrace -o out.png", dir);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("--method raytrace: shading"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png"));
    // The control: the same file rasterized renders.
    EXPECT_EQ(run("render --scene ok.json --size 32x32 -o out.png", dir).status, 0);
    EXPECT_TRUE(fs::exists(dir / "out.png"));
}

TEST(RenderSceneCli, ExampleScenesRenderByBothMethodsAndReportRays) {
    const auto dir = fs::absolute(subdivkit::test::fresh_test_dir("render_cli"));
    for (const char* name : {"shadow_floor", "mirror_spheres", "schemes_spotlight"}) {
        const auto scene = subdivkit::test::source_dir() / "data" / "scenes" / "objects" /
                           (std::string(name) + ".json");
        const auto traced =
            run("render --scene '" + scene.string() + "' --size 96x64 --ssaa 1 -o rt.png", dir);
        ASSERT_EQ(traced.status, 0) << traced.err;
        EXPECT_NE(traced.out.find(" shadow, "), std::string::npos) << traced.out;
        const auto drawn = run("render --scene '" + scene.string() +
                                   "' --size 96x64 --ssaa 1 --method raster -o ra.png",
                               dir);
        ASSERT_EQ(drawn.status, 0) << drawn.err;
        const auto a = subdivkit::raster::read_png(dir / "rt.png"),
                   b = subdivkit::raster::read_png(dir / "ra.png");
        EXPECT_EQ(a.width, 96);
        EXPECT_NE(a, b) << name << ": shadows make the traced image differ";
    }
}

}  // namespace

namespace {

TEST(SceneExportCli, SceneToGlbRendersBackAndBadInputWritesNothing) {
    const auto dir = fs::absolute(subdivkit::test::fresh_test_dir("render_cli"));
    const auto scene = subdivkit::test::source_dir() / "data" / "scenes" / "objects" /
                       "shadow_floor.json";
    const auto exported = run("scene '" + scene.string() + "' -o s.glb", dir);
    ASSERT_EQ(exported.status, 0) << exported.err;
    EXPECT_NE(exported.out.find("wrote s.glb: 2 object(s), 1 light(s)"), std::string::npos)
        << exported.out;
    ASSERT_EQ(run("render s.glb --size 64x48 --ssaa 1 -o back.png", dir).status, 0);
    ASSERT_EQ(run("render --scene '" + scene.string() +
                      "' --size 64x48 --ssaa 1 --export-gltf t.glb -o direct.png",
                  dir)
                  .status,
              0);
    EXPECT_TRUE(fs::exists(dir / "t.glb"));
    // The examples' node matrices are the identity: the image comes back byte for byte.
    EXPECT_EQ(subdivkit::raster::read_png(dir / "back.png"),
              subdivkit::raster::read_png(dir / "direct.png"));

    std::ofstream(dir / "unknown.json") << R"({"objects": [{"sphere": {}}], "shiny": 1})";
    std::ofstream(dir / "missing.json") << R"({"objects": [{"mesh": "missing.glb"}]})";
    struct Case {
        std::string args, key;
    };
    const Case cases[] = {
        {"scene unknown.json -o out.glb", "shiny"},
        {"scene missing.json -o out.glb", "objects[0].mesh"},
        {"scene '" + scene.string() + "' -o out.obj", "unknown extension"},
        {"render --scene unknown.json --export-gltf out.glb -o out.png", "shiny"},
    };
    for (const auto& c : cases) {
        const auto r = run(c.args, dir);
        EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.key), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(dir / "out.glb")) << c.args;
        EXPECT_FALSE(fs::exists(dir / "out.obj")) << c.args;
        EXPECT_FALSE(fs::exists(dir / "out.png")) << c.args;
    }
}

}  // namespace
