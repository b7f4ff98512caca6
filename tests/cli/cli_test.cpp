// End-to-end tests: run the subdivkit executable as a child process, check its exit status,
// its output, and the files it writes (read back with io::read_gltf).

#include "subdivkit/io/gltf.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/sphere/direct.h"

#include <gtest/gtest.h>

#include "progress.h"
#include "support/agreement.h"
#include "support/inscribed_triangle.h"
#include "support/process.h"
#include "support/test_dirs.h"

#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <regex>
#include <string>
#include <tuple>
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
    return test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT).parent_path() / "gltf_scratch" /
                                "cli");
}

using test::entries;
using test::Run;
using test::slurp;

/// Runs `subdivkit args...` in `cwd`, capturing stdout and stderr through files in `io_dir`
/// (support/process.h), which are removed afterwards.
Run run_command(const std::string& exe, const std::vector<std::string>& args,
                const fs::path& io_dir, const fs::path& cwd);
Run run(const std::vector<std::string>& args, const fs::path& io_dir, const fs::path& cwd) {
    return run_command(SUBDIVKIT_EXE, args, io_dir, cwd);
}

/// Runs `exe args...` (the executable `run` runs, or another).
Run run_command(const std::string& exe, const std::vector<std::string>& args,
                const fs::path& io_dir, const fs::path& cwd) {
    Run r = test::run(exe, args, io_dir, cwd);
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
    const std::string file = c.scheme + "_" + c.base + "_" + std::to_string(c.level) + "_" +
                             c.normals + ".glb";
    const auto r = run({"sphere", "--scheme", c.scheme, "--base", c.base, "--level",
                        std::to_string(c.level), "--normals", c.normals, "--radius", "2.5", "-o",
                        file},
                       dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_EQ(entries(dir), std::vector<std::string>{file});

    // F = F0·4^L (1→4) or F0·3^L (1→3); closed surface of genus 0: V = 2 + F/2.
    const std::size_t faces = base_faces(c.base) * power(c.scheme == "midpoint" ? 4 : 3, c.level);
    const bool flat = c.normals == "flat";
    const auto mesh = io::read_gltf(dir / file);
    EXPECT_EQ(mesh.triangle_count(), faces);
    EXPECT_EQ(mesh.vertex_count(), flat ? 3 * faces : 2 + faces / 2);
    ASSERT_TRUE(mesh.has_normals());
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const float* p = &mesh.positions[3 * v];
        const double len = std::sqrt(double{p[0]} * p[0] + double{p[1]} * p[1] +
                                     double{p[2]} * p[2]);
        ASSERT_NEAR(len, radius, 1e-6) << "vertex " << v;
        if (c.normals == "analytic") {
            // The true sphere normal is p / r (to float rounding).
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(mesh.normals[3 * v + static_cast<std::size_t>(k)], p[k] / radius, 1e-6);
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
                                    std::to_string(param_info.param.level) + "_" +
                                    param_info.param.normals;
                         });

// The direct path streams its file (io::MeshSource), on one thread or two: byte for byte the
// file of its buffers written whole, .glb and .gltf + .bin.
TEST(CliSphere, StreamedFileEqualsTheBuffersFile) {
    const auto dir = scratch_dir();
    struct Case {
        const char* base;
        shapes::Base b;
        int level;
        const char* normals;
    };
    for (const Case c : {Case{"tetrahedron", shapes::Base::tetrahedron, 0, "analytic"},
                         Case{"octahedron", shapes::Base::octahedron, 3, "none"},
                         Case{"icosahedron", shapes::Base::icosahedron, 6, "analytic"},
                         Case{"tetrahedron", shapes::Base::tetrahedron, 8, "analytic"},
                         Case{"octahedron", shapes::Base::octahedron, 8, "analytic"}})
        for (const char* threads : {"1", "2"})
            for (const char* ext : {".glb", ".gltf"}) {
                SCOPED_TRACE(std::string(c.base) + " level " + std::to_string(c.level) + " " +
                             c.normals + ", threads " + threads + ext);
                const std::string name = std::string("s") + ext;
                const auto r = run({"sphere", "--base", c.base, "--level", std::to_string(c.level),
                                    "--normals", c.normals, "--radius", "2.5", "--threads", threads,
                                    "-o", name},
                                   dir, dir);
                ASSERT_EQ(r.status, 0) << r.err;
                EXPECT_NE(r.out.find("streamed"), std::string::npos) << r.out;
                const auto buffers =
                    sphere::direct_sphere({.base = c.b,
                                           .level = c.level,
                                           .sphere = {{0.0, 0.0, 0.0}, 2.5},
                                           .normals = std::string(c.normals) == "analytic"});
                io::write_gltf(dir / (std::string("b") + ext), buffers);
                if (std::string(ext) == ".glb") {
                    EXPECT_EQ(slurp(dir / "s.glb"), slurp(dir / "b.glb"));
                } else {
                    EXPECT_EQ(slurp(dir / "s.bin"), slurp(dir / "b.bin"));
                    std::string text = slurp(dir / "s.gltf");
                    const auto at = text.find("\"s.bin\"");
                    ASSERT_NE(at, std::string::npos);
                    text.replace(at, 7, "\"b.bin\"");
                    EXPECT_EQ(text, slurp(dir / "b.gltf"));
                }
            }
}

// A face average needs every face around a vertex, so it does not stream: on two threads the
// command writes the same file, normals included, as on one (the merge of the streaming writer
// and the direct-path face averages first streamed these without normals). The analytic case
// is the control: it streams, and its file differs from the uniform one.
TEST(CliSphere, FaceAveragesDoNotStreamAndKeepTheirNormals) {
    const auto dir = scratch_dir();
    const auto sphere_file = [&](const char* normals, const char* threads) {
        const auto r = run({"sphere", "--base", "octahedron", "--level", "6", "--normals", normals,
                            "--threads", threads, "-o", "s.glb"},
                           dir, dir);
        EXPECT_EQ(r.status, 0) << r.err;
        const bool local = std::string(normals) == "analytic";
        EXPECT_EQ(r.out.find("streamed") != std::string::npos, local) << r.out;
        return slurp(dir / "s.glb");
    };
    const std::string analytic = sphere_file("analytic", "2");
    for (const char* normals : {"uniform", "area", "angle", "max"}) {
        SCOPED_TRACE(normals);
        const std::string one = sphere_file(normals, "1");
        EXPECT_EQ(sphere_file(normals, "2"), one);
        EXPECT_EQ(one.size(), analytic.size());  // normals present: the same layout
        EXPECT_NE(one, analytic);
    }
}

// A write that fails mid-stream (here at the file-size limit, as at a full disk: EFBIG after the
// first 4 MiB of the 25 MB level-9 file) exits with one line and leaves the previous file as it
// was and no temporary file; the same command under a limit it fits in writes.
TEST(CliSphere, FailureMidStreamLeavesThePreviousFile) {
    const auto dir = scratch_dir();
    std::ofstream(dir / "s.glb") << "previous";
    const auto limited = [&](const char* blocks, const char* options) {
        // ulimit -f counts 512-byte blocks in dash (1 KiB in bash); SIGXFSZ ignored, so that
        // write() fails instead of the signal ending the process.
        return run_command("/bin/sh",
                           {"-c",
                            std::string("ulimit -f ") + blocks + "; trap '' XFSZ; exec \"$0\" " +
                                "sphere --level 9 " + options + " -o s.glb",
                            SUBDIVKIT_EXE},
                           dir, dir);
    };
    // The streaming writer on one and two threads, then the buffers' (face averages).
    for (const char* options : {"--threads 1", "--threads 2", "--normals uniform"}) {
        const auto r = limited("8192", options);  // 4 MiB of the 25 MB file
        expect_one_line_error(r, "s.glb");
        EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
        EXPECT_EQ(slurp(dir / "s.glb"), "previous");
        EXPECT_EQ(entries(dir), std::vector<std::string>{"s.glb"});
    }
    const auto ok = limited("1000000", "--threads 2");  // control: room for it
    EXPECT_EQ(ok.status, 0) << ok.err;
    EXPECT_EQ(entries(dir), std::vector<std::string>{"s.glb"});
    EXPECT_GT(fs::file_size(dir / "s.glb"), 25'000'000u);
}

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
              std::string::npos)
        << info.out;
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
                p[k][static_cast<std::size_t>(c)] =
                    mesh.positions[3 * v + static_cast<std::size_t>(c)];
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
                   {"--max-error", "2e-4", "--base", "octahedron", "--scheme", "midpoint"},
                   2.5,
                   2e-4,
                   none},
        // --pixels: under half a pixel on a sphere this many pixels across, i.e. radial < r / px
        // whatever the radius.
        TargetCase{"pixels_1080_radius_1", {"--pixels", "1080"}, 1.0, 1.0 / 1080, none},
        TargetCase{"pixels_1080_radius_7", {"--pixels", "1080"}, 7.0, 7.0 / 1080, none},
        TargetCase{"max_normal_angle_2", {"--max-normal-angle", "2"}, 1.0, none, 2.0},
        TargetCase{"max_normal_angle_2_radius_3", {"--max-normal-angle", "2"}, 3.0, none, 2.0},
        TargetCase{"all_three",
                   {"--max-error", "0.01", "--pixels", "256", "--max-normal-angle", "5"},
                   2.0,
                   std::min(0.01, 2.0 / 256),
                   5.0}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// The radius scales --max-error but not --pixels or --max-normal-angle.
TEST(CliSphereTarget, RadiusScalesOnlyTheModelUnitTarget) {
    const auto dir = scratch_dir();
    auto level_for = [&](std::vector<std::string> target, const char* radius) {
        std::vector<std::string> args{"sphere", "--radius",    radius,     "-o",      "t.glb",
                                      "--base", "icosahedron", "--scheme", "midpoint"};
        args.insert(args.end(), target.begin(), target.end());
        const auto r = run(args, dir, dir);
        EXPECT_EQ(r.status, 0) << r.err;
        return chosen(r.out).level;
    };
    // Radial error falls 4× per level: a radius 16× larger needs two levels more.
    EXPECT_EQ(level_for({"--max-error", "1e-3"}, "16"),
              level_for({"--max-error", "1e-3"}, "1") + 2);
    EXPECT_EQ(level_for({"--pixels", "512"}, "16"), level_for({"--pixels", "512"}, "1"));
    EXPECT_EQ(level_for({"--max-normal-angle", "1"}, "16"),
              level_for({"--max-normal-angle", "1"}, "1"));
}

TEST(CliSphereTarget, UnreachableOrBadTargetsExitWith2) {
    const auto dir = scratch_dir();
    const BadTarget cases[] = {
        {{"--max-error", "0.1", "--scheme", "centroid", "--base", "octahedron"},
         "meets the target"},
        {{"--max-error", "-1"}, "max error -1"},
        {{"--pixels", "0"}, "pixel size 0"},
        {{"--max-normal-angle", "1", "--level", "3"}, "level cannot be combined"}};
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
        BadCase{"MidpointLevel14TooLarge",
                {"sphere", "--scheme", "midpoint", "--level", "14", "-o", "s.glb"},
                "14"},
        BadCase{"UnwritableFolder",
                {"sphere", "--level", "1", "-o", "no/such/folder/s.glb"},
                "no/such/folder/s.glb"},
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
                   "s.glb"},
                  dir, dir)
                  .status,
              0);
    const auto r = run({"info", "s.glb"}, dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    // 8·3² = 72 triangles, 2 + 36 = 38 vertices.
    EXPECT_NE(r.out.find("triangles:  72\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("vertices:   38\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("generator:  subdivkit " SUBDIVKIT_VERSION "\n"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("indices:    uint16\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("normals:    yes\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("file size:  " + std::to_string(fs::file_size(dir / "s.glb")) + " bytes"),
              std::string::npos)
        << r.out;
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

// ---------------------------------------------------------------------------------------------
// Images: render, sheet and sphere --preview, checked on the PNG they write (size, and that a
// sphere of the expected size is where the camera puts it), not only on the exit code.
// ---------------------------------------------------------------------------------------------

namespace {

struct Drawn {
    std::size_t pixels = 0;  // not the background colour
    double farthest = 0.0;   // from the image centre, pixels
};

/// Pixels of `image` (or of its tile at (x0, y0), side w × h) that are not `background`, and
/// how far from the tile's centre the farthest one lies.
Drawn drawn_pixels(const raster::Image& image, int x0 = 0, int y0 = 0, int w = -1, int h = -1,
                   std::array<std::uint8_t, 3> background = {0, 0, 0}) {
    if (w < 0) w = image.width;
    if (h < 0) h = image.height;
    Drawn d;
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) {
            const std::uint8_t* p = image.at(x, y);
            if (p[0] == background[0] && p[1] == background[1] && p[2] == background[2]) continue;
            ++d.pixels;
            const double dx = x + 0.5 - (x0 + w / 2.0), dy = y + 0.5 - (y0 + h / 2.0);
            d.farthest = std::max(d.farthest, std::sqrt(dx * dx + dy * dy));
        }
    return d;
}

/// The unit sphere seen from the default camera (eye at distance 3, fovy 45°): its outline is a
/// circle of radius tan(asin(1/3)) / tan(22.5°) · h/2 = 0.8536 · h/2 pixels. A sphere is
/// there when nothing is drawn outside that circle (+1.5 px) and at least 30 % of its disc is
/// (the default light leaves the far half black on black).
void expect_default_sphere(const Drawn& d, int h, const std::string& what) {
    const double r = std::tan(std::asin(1.0 / 3.0)) / std::tan(std::numbers::pi / 8) * h / 2.0;
    EXPECT_LE(d.farthest, r + 1.5) << what;
    EXPECT_GE(static_cast<double>(d.pixels), 0.3 * std::numbers::pi * r * r) << what;
}

fs::path make_model(const fs::path& dir) {
    const auto r = run({"sphere", "--level", "3", "-o", "m.glb"}, dir, dir);
    EXPECT_EQ(r.status, 0) << r.err;
    return dir / "m.glb";
}

std::size_t pixels_differing(const raster::Image& a, const raster::Image& b) {
    std::size_t n = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            if (!std::equal(a.at(x, y), a.at(x, y) + 3, b.at(x, y))) ++n;
    return n;
}

}  // namespace

TEST(CliRender, SizeGivesTheImageAndTheSphereFillsItsView) {
    const auto dir = scratch_dir();
    make_model(dir);
    for (const auto& [size, w, h] :
         {std::tuple{"80x60", 80, 60}, std::tuple{"200x100", 200, 100}}) {
        const auto r = run({"render", "m.glb", "--size", size, "-o", "r.png"}, dir, dir);
        ASSERT_EQ(r.status, 0) << r.err;
        const auto im = raster::read_png(dir / "r.png");
        EXPECT_EQ(im.width, w);
        EXPECT_EQ(im.height, h);
        expect_default_sphere(drawn_pixels(im), h, size);
    }
}

TEST(CliRender, EveryShadingDrawsTheSphereDifferently) {
    const auto dir = scratch_dir();
    make_model(dir);
    std::vector<raster::Image> images;
    for (const char* shading : {"flat", "gouraud", "phong", "blinn-phong"}) {
        const auto r = run({"render", "m.glb", "--size", "96x96", "--shading", shading, "-o",
                            std::string(shading) + ".png"},
                           dir, dir);
        ASSERT_EQ(r.status, 0) << r.err;
        images.push_back(raster::read_png(dir / (std::string(shading) + ".png")));
        expect_default_sphere(drawn_pixels(images.back()), 96, shading);
    }
    for (std::size_t i = 0; i < images.size(); ++i)
        for (std::size_t j = i + 1; j < images.size(); ++j)
            EXPECT_GT(pixels_differing(images[i], images[j]), 50u) << i << " vs " << j;
    const auto bad = run({"render", "m.glb", "--shading", "toon", "-o", "x.png"}, dir, dir);
    EXPECT_EQ(bad.status, 2);
    expect_one_line_error(bad, "toon");
}

// Supersampling changes the outline (mixed pixels), not the inside; the wireframe adds lines in
// its colour (white) over the surface.
TEST(CliRender, SsaaSmoothsTheOutlineAndWireframeAddsLines) {
    const auto dir = scratch_dir();
    make_model(dir);
    ASSERT_EQ(run({"render", "m.glb", "--size", "96x96", "--shading", "gouraud", "-o", "one.png"},
                  dir, dir)
                  .status,
              0);
    ASSERT_EQ(run({"render", "m.glb", "--size", "96x96", "--shading", "gouraud", "--ssaa", "4",
                   "-o", "four.png"},
                  dir, dir)
                  .status,
              0);
    ASSERT_EQ(run({"render", "m.glb", "--size", "96x96", "--shading", "gouraud", "--wireframe",
                   "-o", "wire.png"},
                  dir, dir)
                  .status,
              0);
    const auto one = raster::read_png(dir / "one.png"), four = raster::read_png(dir / "four.png"),
               wire = raster::read_png(dir / "wire.png");
    ASSERT_EQ(four.width, 96);
    ASSERT_EQ(four.height, 96);
    EXPECT_GT(pixels_differing(one, four), 20u);
    for (int y = 44; y < 52; ++y)  // the middle: inside the surface either way
        for (int x = 44; x < 52; ++x)
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(one.at(x, y)[c], four.at(x, y)[c], 3) << x << "," << y;
    auto white = [](const raster::Image& im) {
        std::size_t n = 0;
        for (int y = 0; y < im.height; ++y)
            for (int x = 0; x < im.width; ++x)
                n += im.at(x, y)[0] == 255 && im.at(x, y)[1] == 255 && im.at(x, y)[2] == 255;
        return n;
    };
    // 256 triangles, about half facing the camera, edges ~10 px long: hundreds of line pixels.
    EXPECT_GT(white(wire), white(one) + 200) << white(wire) << " vs " << white(one);
    const auto bad = run({"render", "m.glb", "--ssaa", "9", "-o", "x.png"}, dir, dir);
    EXPECT_EQ(bad.status, 2);
}

TEST(CliSheet, EveryAxisGivesOneTileAValueWithTheSphereInIt) {
    const auto dir = scratch_dir();
    const std::string scenes =
        (test::source_dir(SUBDIVKIT_SOURCE_DIR_FALLBACK) / "data" / "scenes").string();
    const std::vector<std::pair<std::string, std::string>> axes = {
        {"scheme", "midpoint,centroid"},
        {"base", "octahedron,icosahedron"},
        {"level", "1,3"},
        {"normals", "analytic,flat"},
        {"shading", "flat,phong"},
        {"scene", scenes + "/white_point_light.json," + scenes + "/lecture_point_light.json"},
        {"open", "0.5,2"}};
    const int tile = 64;
    for (const auto& [axis, values] : axes) {
        SCOPED_TRACE(axis);
        const auto r = run({"sheet", "--rows", axis + "=" + values, "--tile", std::to_string(tile),
                            "--no-labels", "-o", "s.png"},
                           dir, dir);
        ASSERT_EQ(r.status, 0) << r.err;
        const auto im = raster::read_png(dir / "s.png");
        ASSERT_EQ(im.width, tile);
        ASSERT_EQ(im.height, 2 * tile);
        for (int row = 0; row < 2; ++row) {
            const Drawn d = drawn_pixels(im, 0, row * tile, tile, tile);
            if (axis == "open") {  // a cut sphere: inside the outline, but with a hole
                EXPECT_GT(d.pixels, 0u);
                EXPECT_LE(d.farthest, 0.8536 * tile / 2 + 1.5);
            } else if (axis != "scene") {  // those scenes have their own cameras
                expect_default_sphere(d, tile, axis + " row " + std::to_string(row));
            }
        }
        // The two values draw different tiles.
        std::size_t differ = 0;
        for (int y = 0; y < tile; ++y)
            for (int x = 0; x < tile; ++x)
                differ += !std::equal(im.at(x, y), im.at(x, y) + 3, im.at(x, y + tile));
        EXPECT_GT(differ, 20u);
    }
}

TEST(CliSheet, TileColsAndLabels) {
    const auto dir = scratch_dir();
    ASSERT_EQ(run({"sheet", "--rows", "level=0,1,2", "--cols", "shading=flat,gouraud", "--tile",
                   "48", "-o", "labelled.png"},
                  dir, dir)
                  .status,
              0);
    ASSERT_EQ(run({"sheet", "--rows", "level=0,1,2", "--cols", "shading=flat,gouraud", "--tile",
                   "48", "--no-labels", "-o", "plain.png"},
                  dir, dir)
                  .status,
              0);
    const auto labelled = raster::read_png(dir / "labelled.png"),
               plain = raster::read_png(dir / "plain.png");
    EXPECT_EQ(plain.width, 2 * 48);
    EXPECT_EQ(plain.height, 3 * 48);
    // Labels are drawn at the top left of every tile and nowhere else.
    std::size_t in_labels = 0, elsewhere = 0;
    for (int y = 0; y < plain.height; ++y)
        for (int x = 0; x < plain.width; ++x) {
            const bool differs = !std::equal(plain.at(x, y), plain.at(x, y) + 3, labelled.at(x, y));
            ((y % 48) < 16 ? in_labels : elsewhere) += differs;
        }
    EXPECT_GT(in_labels, 6u * 10u);  // every tile has some label pixels
    EXPECT_EQ(elsewhere, 0u);
    for (const char* bad : {"8", "4096"}) {
        const auto r = run({"sheet", "--rows", "level=1", "--tile", bad, "-o", "x.png"}, dir, dir);
        EXPECT_EQ(r.status, 2) << bad;
        expect_one_line_error(r, "--tile");
    }
    const auto r = run({"sheet", "--rows", "colour=red", "-o", "x.png"}, dir, dir);
    EXPECT_EQ(r.status, 2);
    expect_one_line_error(r, "colour");
}

// --open drops the faces above a height: fewer pixels are drawn, and the tile still holds a
// sphere's worth of surface.
TEST(CliSheet, OpenCutsTheSphere) {
    const auto dir = scratch_dir();
    ASSERT_EQ(run({"sheet", "--rows", "level=3", "--tile", "96", "--no-labels", "-o", "closed.png"},
                  dir, dir)
                  .status,
              0);
    ASSERT_EQ(run({"sheet", "--rows", "level=3", "--tile", "96", "--no-labels", "--open", "0.3",
                   "-o", "open.png"},
                  dir, dir)
                  .status,
              0);
    const auto closed = raster::read_png(dir / "closed.png"),
               open = raster::read_png(dir / "open.png");
    EXPECT_GT(pixels_differing(closed, open), 200u);
}

TEST(CliSpherePreview, DefaultAndSceneFilePreviews) {
    const auto dir = scratch_dir();
    const auto r = run({"sphere", "--level", "5", "-o", "s.glb", "--preview", "p.png"}, dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(entries(dir), (std::vector<std::string>{"p.png", "s.glb"}));
    const auto p = raster::read_png(dir / "p.png");
    EXPECT_EQ(p.width, 512);  // SCENE_FORMAT.md's default image
    EXPECT_EQ(p.height, 512);
    // The preview's slate background (0.3, 0.3, 0.35) → (77, 77, 89): the whole disc, its unlit
    // half too, stands out from it (at least 97 % of the outline's area; the level-5 polygon
    // lies within 0.4 % of the radius, 0.8 % of the area, of its circle).
    const Drawn d = drawn_pixels(p, 0, 0, -1, -1, {77, 77, 89});
    const double radius = std::tan(std::asin(1.0 / 3.0)) / std::tan(std::numbers::pi / 8) * 256.0;
    EXPECT_LE(d.farthest, radius + 1.5);
    EXPECT_GE(static_cast<double>(d.pixels), 0.97 * std::numbers::pi * radius * radius);
    EXPECT_EQ(io::read_gltf(dir / "s.glb").triangle_count(), 4u * 1024u);

    const std::string spot = (test::source_dir(SUBDIVKIT_SOURCE_DIR_FALLBACK) / "data" / "scenes" /
                              "spotlight.json")
                                 .string();
    const auto s = run({"sphere", "--level", "3", "-o", "s2.glb", "--preview", "q.png",
                        "--preview-scene", spot},
                       dir, dir);
    ASSERT_EQ(s.status, 0) << s.err;
    const auto q = raster::read_png(dir / "q.png");
    EXPECT_EQ(q.width, 512);
    EXPECT_GT(pixels_differing(p, q), 1000u);  // another light: another picture
    const auto bad = run({"sphere", "--level", "1", "-o", "s3.glb", "--preview", "x.png",
                          "--preview-scene", "missing.json"},
                         dir, dir);
    EXPECT_NE(bad.status, 0);
    expect_one_line_error(bad, "missing.json");
}

// --generic builds through OpenMesh and gives the direct path's mesh (the same triangles and
// positions, normals within 1 float ulp: support/agreement.h); --threads 2 gives the
// one-thread file (octahedron level 8: 2^19 faces, where the direct path starts using 2).
TEST(CliSphere, GenericAndThreadsGiveTheSameFile) {
    const auto dir = scratch_dir();
    ASSERT_EQ(run({"sphere", "--level", "4", "-o", "direct.glb"}, dir, dir).status, 0);
    ASSERT_EQ(run({"sphere", "--level", "4", "--generic", "-o", "generic.glb"}, dir, dir).status,
              0);
    const auto agree = test::agreement(io::read_gltf(dir / "direct.glb"),
                                       io::read_gltf(dir / "generic.glb"));
    EXPECT_TRUE(agree.ok()) << agree.max_normal_ulps << " ulp, " << agree.normals_differing
                            << " normal components differ";
    const auto one =
        run({"sphere", "--base", "octahedron", "--level", "8", "--threads", "1", "-o", "t1.glb"},
            dir, dir);
    const auto two =
        run({"sphere", "--base", "octahedron", "--level", "8", "--threads", "2", "-o", "t2.glb"},
            dir, dir);
    ASSERT_EQ(one.status, 0) << one.err;
    ASSERT_EQ(two.status, 0) << two.err;
    EXPECT_NE(two.out.find("2 threads"), std::string::npos) << two.out;
    EXPECT_EQ(io::read_gltf(dir / "t2.glb").triangle_count(), 8u << 16);
    EXPECT_EQ(slurp(dir / "t1.glb"), slurp(dir / "t2.glb"));
    const auto bad = run({"sphere", "--threads", "0", "-o", "t0.glb"}, dir, dir);
    EXPECT_EQ(bad.status, 2);
    expect_one_line_error(bad, "threads 0");
}

// A request over a budget exits with exactly 2, says what it needs, and writes nothing: more
// memory than any machine has (sphere direct path 138 GiB; compare and bench), and more elements than OpenMesh's int
// handles hold (generic path), both refused from the closed-form counts.
TEST(CliSphere, OverTheMemoryBudgetExitsWith2) {
    const auto dir = scratch_dir();
    const std::pair<std::vector<std::string>, std::string> cases[] = {
        {{"sphere", "--base", "icosahedron", "--level", "14", "-o", "big.glb"},
         "MiB are available"},
        {{"sphere", "--base", "icosahedron", "--level", "13", "--normals", "area", "--generic",
          "-o", "big.glb"},
         "exceeds OpenMesh's int handles"},
        // compare and bench hold the deepest level's mesh: level 13, 100 GiB.
        {{"compare", "--schemes", "midpoint", "--levels", "0-13", "-o", "big.csv"},
         "MiB are available"},
        {{"bench", "--schemes", "midpoint", "--levels", "0-13", "-o", "big.csv"},
         "MiB are available"}};
    for (const auto& [args, message] : cases) {
        const auto r = run(args, dir, dir);
        EXPECT_EQ(r.status, 2) << r.err;
        expect_one_line_error(r, message);
        EXPECT_TRUE(entries(dir).empty());
    }
}

// ---------------------------------------------------------------------------------------------
// Progress: on a terminal only (stderr), with what, how far and the time left.
// ---------------------------------------------------------------------------------------------

TEST(CliProgress, LineSaysWhatHowFarAndTimeLeft) {
    using cli::Progress;
    EXPECT_EQ(Progress::line("compare", "meshes", 10, 40, 5.0),
              "compare: meshes 10/40, 25 %, about 15 s left");
    EXPECT_EQ(Progress::line("bench", "meshes", 1, 41, 60.0),
              "bench: meshes 1/41, 2 %, about 40 min 0 s left");
    EXPECT_EQ(Progress::line("stress", "configurations", 1, 100, 90.0),
              "stress: configurations 1/100, 1 %, about 2 h 28 min left");
    EXPECT_EQ(Progress::line("sheet", "tiles", 0, 6, 0.0), "sheet: tiles 0/6, 0 %");
    EXPECT_EQ(Progress::line("sheet", "tiles", 6, 6, 2.0), "sheet: tiles 6/6, 100 %");
    // A stage's live detail (after core::progress_detail_separator) comes after the count.
    EXPECT_EQ(Progress::line("radiosity", "solve\titeration 12, residual 3.20e-03", 23, 40, 3.0),
              "radiosity: solve 23/40, 57 %, about 2 s left, iteration 12, residual 3.20e-03");
}

namespace {

/// Runs `subdivkit args...` with stdin, stdout and stderr on a new pseudo-terminal; returns
/// everything it wrote there, and its exit status in `status`.
std::string run_on_terminal(const std::vector<std::string>& args, const fs::path& cwd,
                            int& status) {
    int master = -1;
    const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
    if (pid == 0) {
        if (chdir(cwd.c_str()) != 0) _exit(127);
        std::vector<std::string> copy = args;
        std::string exe = SUBDIVKIT_EXE;
        std::vector<char*> argv{exe.data()};
        for (auto& a : copy) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(exe.c_str(), argv.data());
        _exit(127);
    }
    std::string out;
    char buffer[4096];
    for (;;) {  // until the child closes the terminal (read fails with EIO)
        const ssize_t n = read(master, buffer, sizeof buffer);
        if (n <= 0) break;
        out.append(buffer, static_cast<std::size_t>(n));
    }
    close(master);
    int wstatus = 0;
    waitpid(pid, &wstatus, 0);
    status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
    return out;
}

}  // namespace

// Every long command shows its progress on a terminal: the stage's first (0 of n) and last
// (n of n) reports are always drawn, so each line below must appear however fast the machine
// is. The same command with stderr into a file writes nothing there (the negative control:
// the search strings are absent from its output).
struct TerminalCase {
    const char* name;
    std::vector<std::string> setup;  // run first, piped
    std::vector<std::string> args;
    std::vector<std::string> lines;  // each must appear on the terminal
};

void PrintTo(const TerminalCase& c, std::ostream* os) { *os << c.name; }

class CliProgressOnATerminal : public ::testing::TestWithParam<TerminalCase> {};

TEST_P(CliProgressOnATerminal, ShowsItThereAndNowhereElse) {
    const auto& c = GetParam();
    const auto dir = scratch_dir();
    if (!c.setup.empty()) {
        ASSERT_EQ(run(c.setup, dir, dir).status, 0);
    }
    int status = -1;
    const std::string tty = run_on_terminal(c.args, dir, status);
    EXPECT_EQ(status, 0) << tty;
    for (const auto& line : c.lines) {
        EXPECT_NE(tty.find(line), std::string::npos) << line << " in\n" << tty;
    }
    EXPECT_NE(tty.find("\r\033[K"), std::string::npos);  // redrawn in place, cleared at the end
    const auto piped = run(c.args, dir, dir);
    EXPECT_EQ(piped.status, 0) << piped.err;
    EXPECT_TRUE(piped.err.empty()) << piped.err;
    for (const auto& line : c.lines) {
        EXPECT_EQ(piped.out.find(line), std::string::npos) << line;
    }
}

std::string scene_path(const char* name) {
    return (test::source_dir(SUBDIVKIT_SOURCE_DIR_FALLBACK) / "data" / "scenes" / name).string();
}

INSTANTIATE_TEST_SUITE_P(
    Commands, CliProgressOnATerminal,
    ::testing::Values(
        TerminalCase{"sheet",
                     {},
                     {"sheet", "--rows", "level=0,1", "--cols", "shading=flat,phong", "--tile",
                      "32", "-o", "s.png"},
                     {"sheet: tiles 0/4, 0 %", "sheet: tiles 4/4, 100 %"}},
        TerminalCase{"compare",
                     {},
                     {"compare", "--schemes", "midpoint", "--bases", "tetrahedron", "--levels",
                      "0-2", "--format", "csv", "-o", "c.csv"},
                     {"compare: meshes 0/3, 0 %", "compare: meshes 3/3, 100 %"}},
        TerminalCase{"bench",
                     {},
                     {"bench", "--schemes", "midpoint", "--bases", "tetrahedron", "--levels", "0-1",
                      "--normals", "analytic", "--repeats", "1", "--render-size", "32", "-o",
                      "b.csv"},
                     {"bench: meshes 0/2, 0 %", "bench: meshes 2/2, 100 %"}},
        TerminalCase{"stress",
                     {},
                     {"stress", "--schemes", "midpoint", "--bases", "tetrahedron", "--precisions",
                      "double", "--radii", "1", "--centres", "origin", "--rotations", "0",
                      "--max-faces", "256", "--threads", "1", "-o", "r.txt"},
                     {"stress: configurations 1/1, 100 %",
                      "stress: configurations rerun 1/1, 100 %"}},
        // Tetrahedron level 6: 4·(4 + 16 + … + 4096) = 21840 faces made on either path.
        TerminalCase{"sphere_direct",
                     {},
                     {"sphere", "--level", "6", "-o", "s.glb"},
                     {"sphere: faces made 0/21840, 0 %", "sphere: faces made 21840/21840, 100 %"}},
        TerminalCase{"sphere_generic_and_preview",
                     {},
                     {"sphere", "--level", "6", "--generic", "-o", "s.glb", "--preview", "p.png"},
                     {"sphere: faces made 21840/21840, 100 %",
                      "preview: triangles set up 16384/16384, 100 %",
                      "preview: tiles filled 64/64, 100 %"}},
        // 200 × 100 with ssaa 2: 400 × 200 samples, 7 × 4 tiles of 64.
        TerminalCase{"render_raster",
                     {"sphere", "--level", "3", "-o", "m.glb"},
                     {"render", "m.glb", "--size", "200x100", "--ssaa", "2", "-o", "r.png"},
                     {"render: triangles set up 256/256, 100 %",
                      "render: tiles filled 28/28, 100 %"}},
        // The ray tracer's 32-sample tiles: 192 × 96 gives 6 × 3.
        TerminalCase{"render_raytrace",
                     {"sphere", "--level", "3", "-o", "m.glb"},
                     {"render", "m.glb", "--method", "raytrace", "--size", "192x96", "-o", "r.png"},
                     {"render: tiles traced 0/18, 0 %", "render: tiles traced 18/18, 100 %"}}),
    [](const auto& param_info) { return std::string(param_info.param.name); });
