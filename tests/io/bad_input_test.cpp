// The malformed-input corpus (tests/data/bad/, made by tools/make_bad_corpus.py) fed to the glTF
// importer, the scene reader and the CLI (`subdivkit info`, `subdivkit render`): every file
// must give a clear error naming the file and its defect, no crash, and no output file.

#include "support/process.h"
#include "support/test_dirs.h"

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"
#include "subdivkit/scene/scene.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#ifndef SUBDIVKIT_EXE
#error "SUBDIVKIT_EXE must name the subdivkit executable"
#endif

using namespace subdivkit;
namespace fs = std::filesystem;

namespace {

fs::path corpus() { return test::source_dir() / "tests" / "data" / "bad"; }

const nlohmann::json& manifest() {
    static const nlohmann::json m = nlohmann::json::parse(test::slurp(corpus() / "expected.json"));
    return m;
}

template <class E, class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const E& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("wrong exception type: ") + e.what();
    }
    return "(no error)";
}

}  // namespace

TEST(BadGltf, CorpusIsLargeAndUpToDate) {
    EXPECT_GE(manifest()["gltf"].size(), 90u);
    EXPECT_GE(manifest()["scene"].size(), 25u);
    for (const auto& [name, expected] : manifest()["gltf"].items())
        EXPECT_TRUE(fs::exists(corpus() / name)) << name;
    RecordProperty("malformed_gltf_files", static_cast<int>(manifest()["gltf"].size()));
    RecordProperty("malformed_scene_files", static_cast<int>(manifest()["scene"].size()));
}

TEST(BadGltf, ValidFilesReadAsTheTetrahedron) {
    // The lecture's tetrahedron, rounded to float: the corpus' base files are correct.
    const double s2 = std::sqrt(2.0), s6 = std::sqrt(6.0);
    const double expected[4][3] = {{0, 0, -1},
                                   {0, 2 * s2 / 3, 1.0 / 3},
                                   {-s6 / 3, -s2 / 3, 1.0 / 3},
                                   {s6 / 3, -s2 / 3, 1.0 / 3}};
    for (const auto& name : manifest()["valid"]) {
        const auto file = corpus() / name.get<std::string>();
        if (file.extension() == ".json") {
            EXPECT_NO_THROW(scene::read_scene(file)) << file;
            continue;
        }
        core::MeshBuffers mesh;
        ASSERT_NO_THROW(mesh = io::read_gltf(file)) << file;
        ASSERT_EQ(mesh.vertex_count(), 4u) << file;
        EXPECT_EQ(mesh.triangle_count(), 4u) << file;
        EXPECT_TRUE(mesh.has_normals());
        for (int v = 0; v < 4; ++v)
            for (int k = 0; k < 3; ++k)
                EXPECT_EQ(mesh.positions[static_cast<std::size_t>(3 * v + k)],
                          static_cast<float>(expected[v][k]));
    }
}

TEST(BadGltf, EveryFileIsRejectedWithItsReason) {
    for (const auto& [name, expected] : manifest()["gltf"].items()) {
        const auto file = corpus() / name;
        const auto want = expected.get<std::string>();
        const auto msg = error_of<core::IOError>([&] { io::read_gltf(file); });
        EXPECT_NE(msg.find(want), std::string::npos)
            << name << ": expected '" << want << "', got: " << msg;
        EXPECT_NE(msg.find(file.filename().string()), std::string::npos) << name << ": " << msg;
        // summarize_gltf reads the file through the same checks; it may describe a well-formed
        // file whose geometry read_gltf cannot take (geometry/), but never crash on it.
        const auto summary = error_of<core::IOError>([&] { io::summarize_gltf(file); });
        if (name.rfind("geometry/", 0) != 0 || summary != "(no error)") {
            EXPECT_NE(summary.find(want), std::string::npos) << name << ": " << summary;
        }
    }
    // The URI "$(touch${IFS}pwned).bin" was opened as a name, never run through a shell.
    EXPECT_FALSE(fs::exists(corpus() / "uri" / "pwned"));
    EXPECT_FALSE(fs::exists(fs::current_path() / "pwned"));
}

TEST(BadScene, EveryFileIsRejectedWithItsKeyPath) {
    for (const auto& [name, expected] : manifest()["scene"].items()) {
        const auto file = corpus() / name;
        const auto want = expected.get<std::string>();
        const auto msg = error_of<core::InvalidInput>([&] { scene::read_scene(file); });
        EXPECT_NE(msg.find(want), std::string::npos)
            << name << ": expected '" << want << "', got: " << msg;
        EXPECT_NE(msg.find(file.filename().string()), std::string::npos) << name << ": " << msg;
    }
}

// The CLI's handling of a reader error (exit 3, the reader's message, no output file) on the
// first and last file of every corpus folder (uri, bounds, glb, geometry, json, refs): 24
// launches instead of 198, which took 55 s under ASan. Every file goes through both readers
// the CLI calls (read_gltf for `render`, summarize_gltf for `info`) in-process in
// BadGltf.EveryFileIsRejectedWithItsReason, and a crash there fails that test alike.
namespace {
std::vector<std::string> cli_sample() {
    std::map<std::string, std::vector<std::string>> by_folder;
    for (const auto& [name, expected] : manifest()["gltf"].items())
        by_folder[name.substr(0, name.find('/'))].push_back(name);
    std::vector<std::string> sample;
    for (const auto& [folder, names] : by_folder) {
        sample.push_back(names.front());
        if (names.size() > 1) sample.push_back(names.back());
    }
    return sample;
}
}  // namespace

TEST(BadInputCli, InfoAndRenderRejectEveryKindOfGltfCleanly) {
    const auto dir = test::test_dir("bad_input");
    const auto sample = cli_sample();
    EXPECT_GE(sample.size(), 12u);  // two of each of the six folders
    for (const auto& name : sample) {
        const auto& expected = manifest()["gltf"][name];
        const auto file = (corpus() / name).string();
        const auto want = expected.get<std::string>();
        const auto info = test::run(SUBDIVKIT_EXE, {"info", file}, dir, dir);
        EXPECT_EQ(info.signal, 0) << name << " crashed `subdivkit info`";
        // `info` may describe a well-formed file whose geometry cannot be read (geometry/).
        if (name.rfind("geometry/", 0) != 0 || info.status != 0) {
            EXPECT_EQ(info.status, 3) << name << ": " << info.err;
            EXPECT_NE(info.err.find(want), std::string::npos) << name << ": " << info.err;
        }
        const auto render = test::run(SUBDIVKIT_EXE, {"render", file, "-o", "out.png"}, dir, dir);
        EXPECT_EQ(render.signal, 0) << name << " crashed `subdivkit render`";
        EXPECT_EQ(render.status, 3) << name << ": " << render.err;
        EXPECT_NE(render.err.find(want), std::string::npos) << name << ": " << render.err;
        EXPECT_TRUE(test::entries(dir).empty()) << name << " left a file behind";
    }
}

TEST(BadInputCli, RenderRejectsEveryBadSceneCleanly) {
    const auto dir = test::test_dir("bad_input");
    const auto model = (corpus() / "valid" / "tetra.glb").string();
    for (const auto& [name, expected] : manifest()["scene"].items()) {
        const auto want = expected.get<std::string>();
        const auto r = test::run(
            SUBDIVKIT_EXE,
            {"render", model, "--scene", (corpus() / name).string(), "-o", "out.png"}, dir, dir);
        EXPECT_EQ(r.signal, 0) << name << " crashed `subdivkit render`";
        EXPECT_EQ(r.status, 2) << name << ": " << r.err;
        EXPECT_NE(r.err.find(want), std::string::npos) << name << ": " << r.err;
        EXPECT_TRUE(test::entries(dir).empty()) << name << " left a file behind";
    }
    // The valid scene renders: the rejections above are the defects, not the command.
    const auto ok = test::run(SUBDIVKIT_EXE,
                              {"render", model, "--scene",
                               (corpus() / "valid" / "scene.json").string(), "-o", "out.png"},
                              dir, dir);
    EXPECT_EQ(ok.status, 0) << ok.err;
    EXPECT_TRUE(fs::exists(dir / "out.png"));
}

TEST(BadGltf, FuzzFindingsStayFixed) {
    // Inputs that crashed or fooled a reader once (tests/data/bad/fuzz/): each must give its
    // recorded error, or be read without error when the manifest says "". Past findings are
    // recorded there, so an empty list means the regression corpus went missing.
    ASSERT_FALSE(manifest()["fuzz"].empty()) << "no findings in expected.json's fuzz section";
    for (const auto& [name, expected] : manifest()["fuzz"].items()) {
        const auto file = corpus() / name;
        const auto want = expected.get<std::string>();
        const bool scene_file = file.extension() == ".json";
        if (want.empty()) {
            if (scene_file) {
                EXPECT_NO_THROW(scene::read_scene(file)) << name;
            } else {
                EXPECT_NO_THROW(io::read_gltf(file)) << name;
            }
            continue;
        }
        const auto msg = scene_file ? error_of<core::InvalidInput>([&] { scene::read_scene(file); })
                                    : error_of<core::IOError>([&] { io::read_gltf(file); });
        EXPECT_NE(msg.find(want), std::string::npos) << name << ": " << msg;
    }
}

// ---------------------------------------------------------------------------------------------
// Readable files with defects: warnings naming the accessor and the figures (expected.json's
// "warn" section, written by tools/make_bad_corpus.py), errors with strict.
// ---------------------------------------------------------------------------------------------

namespace {

std::vector<std::string> codes_of(const std::vector<io::GltfWarning>& warnings) {
    std::vector<std::string> out;
    for (const auto& w : warnings) out.push_back(w.code);
    return out;
}

std::vector<std::string> expected_codes(const nlohmann::json& entry) {
    return entry["codes"].get<std::vector<std::string>>();
}

}  // namespace

TEST(GltfWarnings, EachCorpusFileGivesExactlyItsWarnings) {
    ASSERT_GE(manifest()["warn"].size(), 7u);
    for (const auto& [name, expected] : manifest()["warn"].items()) {
        const auto file = corpus() / name;
        const auto want = expected["message"].get<std::string>();
        io::GltfMesh mesh;
        ASSERT_NO_THROW(mesh = io::read_gltf_mesh(file)) << name;
        EXPECT_EQ(codes_of(mesh.warnings), expected_codes(expected)) << name;
        ASSERT_FALSE(mesh.warnings.empty()) << name;
        EXPECT_NE(mesh.warnings[0].message.find(want), std::string::npos)
            << name << ": expected '" << want << "', got: " << mesh.warnings[0].message;
        EXPECT_EQ(mesh.buffers.triangle_count(), 4u) << name;
        // summarize_gltf reports the same warnings.
        EXPECT_EQ(codes_of(io::summarize_gltf(file).warnings), expected_codes(expected)) << name;
        // With strict, the first warning is the error, naming the file.
        const auto msg =
            error_of<core::IOError>([&] { io::read_gltf(file, {.strict = true, .scene = {}}); });
        EXPECT_NE(msg.find(want), std::string::npos) << name << ": " << msg;
        EXPECT_NE(msg.find(file.filename().string()), std::string::npos) << name << ": " << msg;
        EXPECT_NE(msg.find("strict"), std::string::npos) << name << ": " << msg;
    }
}

TEST(GltfWarnings, ValidFilesGiveNone) {
    // The negative control of the test above: a correct file raises no warning, strict or not.
    for (const auto& name : manifest()["valid"]) {
        const auto file = corpus() / name.get<std::string>();
        if (file.extension() == ".json") continue;
        EXPECT_TRUE(io::read_gltf_mesh(file).warnings.empty()) << file;
        EXPECT_NO_THROW(io::read_gltf(file, {.strict = true, .scene = {}})) << file;
    }
}

TEST(GltfWarnings, NonUnitNormalsAreRenormalisedOnRead) {
    // The corpus file's normals are the unit positions times 2, 0.5, 1.007 and 1.006: the first
    // three come back as the unit positions (to float rounding), the last, inside the
    // validator's tolerance, as it is stored.
    const auto mesh = io::read_gltf(corpus() / "warn" / "normals_not_unit.gltf");
    const auto valid = io::read_gltf(corpus() / "valid" / "tetra.gltf");
    ASSERT_EQ(mesh.normals.size(), 12u);
    for (std::size_t v = 0; v < 3; ++v)
        for (std::size_t k = 0; k < 3; ++k)
            EXPECT_NEAR(mesh.normals[3 * v + k], valid.normals[3 * v + k], 1e-7) << v;
    for (std::size_t k = 0; k < 3; ++k)
        EXPECT_EQ(mesh.normals[9 + k], static_cast<float>(1.006 * valid.normals[9 + k]));
}

TEST(BadInputCli, InfoJsonAndStrictReportTheWarnings) {
    const auto dir = test::test_dir("bad_input");
    for (const auto& [name, expected] : manifest()["warn"].items()) {
        const auto file = (corpus() / name).string();
        const auto want = expected["message"].get<std::string>();
        const auto info = test::run(SUBDIVKIT_EXE, {"info", "--json", file}, dir, dir);
        ASSERT_EQ(info.status, 0) << name << ": " << info.err;
        const auto doc = nlohmann::json::parse(info.out);
        std::vector<std::string> codes;
        for (const auto& w : doc["warnings"]) codes.push_back(w["code"].get<std::string>());
        EXPECT_EQ(codes, expected_codes(expected)) << name;
        EXPECT_NE(doc["warnings"][0]["message"].get<std::string>().find(want), std::string::npos)
            << name;
        EXPECT_EQ(doc["triangles"], 4) << name;

        const auto strict = test::run(SUBDIVKIT_EXE, {"info", "--strict", file}, dir, dir);
        EXPECT_EQ(strict.status, 3) << name << ": " << strict.err;
        EXPECT_NE(strict.err.find(want), std::string::npos) << name << ": " << strict.err;
        EXPECT_EQ(std::count(strict.err.begin(), strict.err.end(), '\n'), 1) << strict.err;

        // render reads the file, saying what is wrong on stderr; with --strict it refuses it
        // and writes nothing.
        const auto render = test::run(SUBDIVKIT_EXE,
                                      {"render", file, "--size", "32x32", "-o", "out.png"}, dir,
                                      dir);
        EXPECT_EQ(render.status, 0) << name << ": " << render.err;
        EXPECT_NE(render.err.find("subdivkit: warning: " + file + ": " + want), std::string::npos)
            << name << ": " << render.err;
        fs::remove(dir / "out.png");
        const auto refused = test::run(SUBDIVKIT_EXE, {"render", "--strict", file, "-o", "out.png"},
                                       dir, dir);
        EXPECT_EQ(refused.status, 3) << name << ": " << refused.err;
        EXPECT_NE(refused.err.find(want), std::string::npos) << name << ": " << refused.err;
        EXPECT_TRUE(test::entries(dir).empty()) << name << " left a file behind";
    }
    // A valid file: no warning in the JSON, none on stderr.
    const auto valid = (corpus() / "valid" / "tetra.glb").string();
    const auto info = test::run(SUBDIVKIT_EXE, {"info", "--json", "--strict", valid}, dir, dir);
    ASSERT_EQ(info.status, 0) << info.err;
    EXPECT_TRUE(nlohmann::json::parse(info.out)["warnings"].empty());
    EXPECT_EQ(info.err, "");
}
