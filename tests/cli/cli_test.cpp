// End-to-end tests: run the subdivkit executable as a child process, check its exit status,
// its output, and the files it writes (read back with io::read_gltf).

#include "subdivkit/io/gltf.h"

#include <gtest/gtest.h>

#include "support/inscribed_triangle.h"
#include "support/process.h"
#include "support/test_dirs.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#ifndef SUBDIVKIT_EXE
#error "SUBDIVKIT_EXE must name the subdivkit executable"
#endif

using namespace subdivkit;
namespace fs = std::filesystem;

namespace {

/// Validated output: the gltf_validate test checks every file here.
fs::path out_dir() { return test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT) / "cli"); }

fs::path scratch_dir() {
    return test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT).parent_path() / "gltf_scratch" / "cli");
}

using test::entries;
using test::Run;
using test::slurp;

/// Runs `subdivkit args...` in `cwd`, capturing stdout and stderr through files in `io_dir`
/// (support/process.h), which are removed afterwards.
Run run(const std::vector<std::string>& args, const fs::path& io_dir, const fs::path& cwd) {
    Run r = test::run(SUBDIVKIT_EXE, args, io_dir, cwd);
    fs::remove(io_dir / ".stdout");
    fs::remove(io_dir / ".stderr");
    return r;
}

std::size_t base_faces(const std::string& base) {
    return base == "tetrahedron" ? 4 : base == "octahedron" ? 8 : 20;
}

std::size_t power(std::size_t b, int e) {
    std::size_t r = 1;
    while (e-- > 0) r *= b;
    return r;
}

/// One line on stderr, starting "subdivkit: error:", and nothing on stdout.
void expect_one_line_error(const Run& r, const std::string& mentions) {
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.status, -1) << "crashed";
    EXPECT_EQ(r.err.rfind("subdivkit: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.back(), '\n');
    EXPECT_NE(r.err.find(mentions), std::string::npos) << r.err;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// sphere: every scheme and base at small levels, counts against the closed forms
// ---------------------------------------------------------------------------------------------

struct SphereCase {
    std::string scheme, base;
    int level;
    std::string normals;
};

class CliSphere : public ::testing::TestWithParam<SphereCase> {};

TEST_P(CliSphere, WritesTheClosedFormCountsOnTheSphere) {
    const auto& c = GetParam();
    const auto dir = out_dir();
    const double radius = 2.5;
    const std::string file = c.scheme + "_" + c.base + "_" + std::to_string(c.level) + "_" + c.normals + ".glb";
    const auto r = run({"sphere", "--scheme", c.scheme, "--base", c.base, "--level",
                        std::to_string(c.level), "--normals", c.normals, "--radius", "2.5", "-o", file},
                       dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_EQ(entries(dir), std::vector<std::string>{file});

    // F = F0·4^L (1→4) or F0·3^L (1→3); closed surface of genus 0: V = 2 + F/2.
    const std::size_t faces =
        base_faces(c.base) * power(c.scheme == "midpoint" ? 4 : 3, c.level);
    const bool flat = c.normals == "flat";
    const auto mesh = io::read_gltf(dir / file);
    EXPECT_EQ(mesh.triangle_count(), faces);
    EXPECT_EQ(mesh.vertex_count(), flat ? 3 * faces : 2 + faces / 2);
    ASSERT_TRUE(mesh.has_normals());
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const float* p = &mesh.positions[3 * v];
        const double len = std::sqrt(double{p[0]} * p[0] + double{p[1]} * p[1] + double{p[2]} * p[2]);
        ASSERT_NEAR(len, radius, 1e-6) << "vertex " << v;
        if (c.normals == "analytic") {
            // The true sphere normal is p / r (to float rounding).
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(mesh.normals[3 * v + static_cast<std::size_t>(k)], p[k] / radius, 1e-6);
        }
    }
    if (!flat) {
        const auto s = io::summarize_gltf(dir / file);
        EXPECT_EQ(s.index_type, "uint16");
    }
    // The summary line on stdout reports the same counts.
    EXPECT_NE(r.out.find(std::to_string(faces) + " triangles"), std::string::npos) << r.out;
}

std::vector<SphereCase> sphere_cases() {
    std::vector<SphereCase> out;
    for (const char* scheme : {"midpoint", "centroid", "incenter"})
        for (const char* base : {"tetrahedron", "octahedron", "icosahedron"})
            for (int level : {0, 1, 3}) out.push_back({scheme, base, level, "analytic"});
    for (const char* normals : {"flat", "max", "angle", "area", "uniform"})
        out.push_back({"midpoint", "icosahedron", 2, normals});
    out.push_back({"incenter", "tetrahedron", 2, "flat"});
    return out;
}

INSTANTIATE_TEST_SUITE_P(SchemesAndBases, CliSphere, ::testing::ValuesIn(sphere_cases()),
                         [](const auto& param_info) {
                             return param_info.param.scheme + "_" + param_info.param.base + "_L" +
                                    std::to_string(param_info.param.level) + "_" + param_info.param.normals;
                         });

TEST(CliSphere, GltfOutputGetsItsSidecar) {
    const auto dir = out_dir();
    const auto r = run({"sphere", "--level", "2", "-o", "s.gltf"}, dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(entries(dir), (std::vector<std::string>{"s.bin", "s.gltf"}));
    EXPECT_EQ(io::read_gltf(dir / "s.gltf").triangle_count(), 4u * 16u);
    const auto info = run({"info", "s.gltf"}, dir, dir);
    EXPECT_EQ(info.status, 0) << info.err;
    EXPECT_NE(info.out.find("file size:  " + std::to_string(fs::file_size(dir / "s.gltf")) +
                            " bytes (+ " + std::to_string(fs::file_size(dir / "s.bin")) +
                            " bytes of external buffers)"),
              std::string::npos) << info.out;
}

// ---------------------------------------------------------------------------------------------
// Error targets: --max-error, --pixels, --max-normal-angle choose base, scheme and level. Each
// chosen file is measured here (nearest point of every facet to the centre, facet angles: the
// closed forms of support/inscribed_triangle.h) and must meet the target, and the level below
// it, from the same base and scheme, must not: the choice is the shallowest that works.
// ---------------------------------------------------------------------------------------------

struct FileError {
    double radial = 0.0;      // max over facets of radius − nearest distance (model units)
    double normal_deg = 0.0;  // max facet angle
};

FileError measure_file(const fs::path& file, double radius) {
    const auto mesh = io::read_gltf(file);
    FileError e;
    double least = radius, least_cos = 1.0;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        test::Point p[3];
        for (int k = 0; k < 3; ++k) {
            const std::size_t v = mesh.indices[3 * t + static_cast<std::size_t>(k)];
            for (int c = 0; c < 3; ++c)
                p[k][static_cast<std::size_t>(c)] = mesh.positions[3 * v + static_cast<std::size_t>(c)];
        }
        least = std::min(least, test::inscribed_nearest_distance(p[0], p[1], p[2]));
        least_cos = std::min(least_cos, test::facet_least_cos(p[0], p[1], p[2]));
    }
    e.radial = radius - least;
    e.normal_deg = std::acos(least_cos) * 180.0 / std::numbers::pi;
    return e;
}

struct Chosen {
    std::string base, scheme;
    int level = -1;
};

/// The "target: chose <base> <scheme> level <n>" line of stdout.
Chosen chosen(const std::string& out) {
    std::smatch m;
    Chosen c;
    if (std::regex_search(out, m, std::regex("target: chose (\\w+) (\\w+) level (\\d+)"))) {
        c.base = m[1];
        c.scheme = m[2];
        c.level = std::stoi(m[3]);
    }
    return c;
}

struct TargetCase {
    const char* name;
    std::vector<std::string> options;  // the target, and --base/--scheme when restricted
    double radius;
    double max_radial;  // model units; infinity: no radial constraint
    double max_angle;   // degrees; infinity: none
};

class CliSphereTarget : public ::testing::TestWithParam<TargetCase> {};

TEST_P(CliSphereTarget, ChoosesTheShallowestLevelThatMeetsIt) {
    const auto& c = GetParam();
    const auto dir = scratch_dir();
    std::vector<std::string> args{"sphere", "--radius", std::to_string(c.radius), "-o", "t.glb"};
    args.insert(args.end(), c.options.begin(), c.options.end());
    const auto r = run(args, dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const Chosen pick = chosen(r.out);
    ASSERT_GE(pick.level, 0) << r.out;
    // Float32 positions: a radial error is measured to ~1e-7 of the radius.
    const double slack = 2e-7 * c.radius;
    const FileError e = measure_file(dir / "t.glb", c.radius);
    EXPECT_LT(e.radial, c.max_radial + slack) << r.out;
    EXPECT_LT(e.normal_deg, c.max_angle + 1e-4) << r.out;
    std::printf("[ target   ] %-28s radius %g: %s %s level %d, radial %.4g, angle %.4g deg\n",
                c.name, c.radius, pick.base.c_str(), pick.scheme.c_str(), pick.level, e.radial,
                e.normal_deg);
    if (pick.level == 0) return;
    const auto below = run({"sphere", "--radius", std::to_string(c.radius), "--base", pick.base,
                            "--scheme", pick.scheme, "--level", std::to_string(pick.level - 1),
                            "-o", "below.glb"},
                           dir, dir);
    ASSERT_EQ(below.status, 0) << below.err;
    const FileError b = measure_file(dir / "below.glb", c.radius);
    EXPECT_TRUE(b.radial >= c.max_radial - slack || b.normal_deg >= c.max_angle - 1e-4)
        << "level " << pick.level - 1 << " already meets the target: radial " << b.radial
        << ", angle " << b.normal_deg;
}

constexpr double none = std::numeric_limits<double>::infinity();

struct BadTarget {
    std::vector<std::string> extra;
    std::string mentions;
};

INSTANTIATE_TEST_SUITE_P(
    Options, CliSphereTarget,
    ::testing::Values(
        // --max-error is in model units: the same 1e-3 needs a level more at radius 4 than at 1.
        TargetCase{"max_error_radius_1", {"--max-error", "1e-3"}, 1.0, 1e-3, none},
        TargetCase{"max_error_radius_4", {"--max-error", "1e-3"}, 4.0, 1e-3, none},
        TargetCase{"max_error_octahedron_midpoint",
                   {"--max-error", "2e-4", "--base", "octahedron", "--scheme", "midpoint"}, 2.5,
                   2e-4, none},
        // --pixels: under half a pixel on a sphere this many pixels across, i.e. radial < r / px
        // whatever the radius.
        TargetCase{"pixels_1080_radius_1", {"--pixels", "1080"}, 1.0, 1.0 / 1080, none},
        TargetCase{"pixels_1080_radius_7", {"--pixels", "1080"}, 7.0, 7.0 / 1080, none},
        TargetCase{"max_normal_angle_2", {"--max-normal-angle", "2"}, 1.0, none, 2.0},
        TargetCase{"max_normal_angle_2_radius_3", {"--max-normal-angle", "2"}, 3.0, none, 2.0},
        TargetCase{"all_three", {"--max-error", "0.01", "--pixels", "256", "--max-normal-angle", "5"},
                   2.0, std::min(0.01, 2.0 / 256), 5.0}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// The radius scales --max-error but not --pixels or --max-normal-angle.
TEST(CliSphereTarget, RadiusScalesOnlyTheModelUnitTarget) {
    const auto dir = scratch_dir();
    auto level_for = [&](std::vector<std::string> target, const char* radius) {
        std::vector<std::string> args{"sphere", "--radius", radius, "-o", "t.glb", "--base",
                                      "icosahedron", "--scheme", "midpoint"};
        args.insert(args.end(), target.begin(), target.end());
        const auto r = run(args, dir, dir);
        EXPECT_EQ(r.status, 0) << r.err;
        return chosen(r.out).level;
    };
    // Radial error falls 4× per level: a radius 16× larger needs two levels more.
    EXPECT_EQ(level_for({"--max-error", "1e-3"}, "16"), level_for({"--max-error", "1e-3"}, "1") + 2);
    EXPECT_EQ(level_for({"--pixels", "512"}, "16"), level_for({"--pixels", "512"}, "1"));
    EXPECT_EQ(level_for({"--max-normal-angle", "1"}, "16"),
              level_for({"--max-normal-angle", "1"}, "1"));
}

TEST(CliSphereTarget, UnreachableOrBadTargetsExitWith2) {
    const auto dir = scratch_dir();
    const BadTarget cases[] = {
        {{"--max-error", "0.1", "--scheme", "centroid", "--base", "octahedron"}, "meets the target"},
        {{"--max-error", "-1"}, "--max-error -1"},
        {{"--pixels", "0"}, "pixel size 0"},
        {{"--max-normal-angle", "1", "--level", "3"}, "--level cannot be combined"}};
    for (const auto& c : cases) {
        std::vector<std::string> args{"sphere", "-o", "t.glb"};
        args.insert(args.end(), c.extra.begin(), c.extra.end());
        const auto r = run(args, dir, dir);
        EXPECT_EQ(r.status, 2) << c.mentions << ": " << r.err;
        expect_one_line_error(r, c.mentions);
        EXPECT_TRUE(entries(dir).empty());
    }
}

// ---------------------------------------------------------------------------------------------
// Bad arguments: one line on stderr, non-zero exit, no file left behind
// ---------------------------------------------------------------------------------------------

struct BadCase {
    const char* name;
    std::vector<std::string> args;
    std::string mentions;
};

class CliSphereRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(CliSphereRejects, WithOneLineAndNoFile) {
    const auto dir = scratch_dir();
    const auto r = run(GetParam().args, dir, dir);
    expect_one_line_error(r, GetParam().mentions);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_TRUE(entries(dir).empty());
}

INSTANTIATE_TEST_SUITE_P(
    BadArguments, CliSphereRejects,
    ::testing::Values(
        BadCase{"UnknownScheme", {"sphere", "--scheme", "loop", "-o", "s.glb"}, "loop"},
        BadCase{"UnknownBase", {"sphere", "--base", "cube", "-o", "s.glb"}, "cube"},
        BadCase{"NegativeLevel", {"sphere", "--level", "-1", "-o", "s.glb"}, "-1"},
        BadCase{"MidpointLevel14TooLarge", {"sphere", "--scheme", "midpoint", "--level", "14", "-o", "s.glb"}, "14"},
        BadCase{"UnwritableFolder", {"sphere", "--level", "1", "-o", "no/such/folder/s.glb"}, "no/such/folder/s.glb"},
        BadCase{"ObjExtension", {"sphere", "--level", "1", "-o", "x.obj"}, "x.obj"},
        BadCase{"ZeroRadius", {"sphere", "--radius", "0", "-o", "s.glb"}, "radius"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// ---------------------------------------------------------------------------------------------
// help, version, info
// ---------------------------------------------------------------------------------------------

TEST(Cli, HelpListsTheCommands) {
    const auto dir = scratch_dir();
    const auto r = run({"--help"}, dir, dir);
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("sphere"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("info"), std::string::npos) << r.out;
    const auto s = run({"sphere", "--help"}, dir, dir);
    EXPECT_EQ(s.status, 0);
    for (const char* opt : {"--scheme", "--level", "--base", "--normals", "--radius", "--output"})
        EXPECT_NE(s.out.find(opt), std::string::npos) << opt;
    const auto i = run({"info", "--help"}, dir, dir);
    EXPECT_EQ(i.status, 0);
    EXPECT_NE(i.out.find("glTF"), std::string::npos) << i.out;
    EXPECT_TRUE(entries(dir).empty());
}

TEST(Cli, VersionNamesTheProjectVersion) {
    const auto dir = scratch_dir();
    const auto r = run({"--version"}, dir, dir);
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("subdivkit " SUBDIVKIT_VERSION), std::string::npos) << r.out;
}

TEST(CliInfo, PrintsTheCountsOfAWrittenFile) {
    const auto dir = out_dir();
    ASSERT_EQ(run({"sphere", "--scheme", "centroid", "--base", "octahedron", "--level", "2", "-o",
                   "s.glb"}, dir, dir).status, 0);
    const auto r = run({"info", "s.glb"}, dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    // 8·3² = 72 triangles, 2 + 36 = 38 vertices.
    EXPECT_NE(r.out.find("triangles:  72\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("vertices:   38\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("generator:  subdivkit " SUBDIVKIT_VERSION "\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("indices:    uint16\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("normals:    yes\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("file size:  " + std::to_string(fs::file_size(dir / "s.glb")) + " bytes"),
              std::string::npos) << r.out;
    EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(CliInfo, FailsCleanlyOnAMissingOrGarbageFile) {
    const auto dir = scratch_dir();
    expect_one_line_error(run({"info", "missing.glb"}, dir, dir), "missing.glb");
    {
        std::ofstream(dir / "garbage.gltf") << "{ this is not json\n";
        std::ofstream(dir / "garbage.glb") << "glTF\x02 nonsense";
    }
    for (const char* f : {"garbage.gltf", "garbage.glb"}) {
        const auto r = run({"info", f}, dir, dir);
        expect_one_line_error(r, f);
        EXPECT_TRUE(r.out.empty()) << r.out;
    }
    const auto r = run({"info"}, dir, dir);  // no file named: CLI11's own message
    EXPECT_NE(r.status, 0);
}
