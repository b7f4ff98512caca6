// `subdivkit stress` end to end, and interruption of a long run: SIGINT/SIGTERM must leave no
// temporary or partial file behind, and an existing output must survive an interrupted
// overwrite.

#include "support/process.h"

#include "subdivkit/io/gltf.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>
#include <tuple>

#ifndef SUBDIVKIT_EXE
#error "SUBDIVKIT_EXE must name the subdivkit executable"
#endif

using namespace subdivkit;
namespace fs = std::filesystem;
using test::entries;

namespace {

std::vector<std::string> one_config(const std::string& max_faces,
                                    const std::string& precisions = "double") {
    return {"stress",
            "--schemes",
            "midpoint",
            "--bases",
            "tetrahedron",
            "--precisions",
            precisions,
            "--radii",
            "1",
            "--centres",
            "origin",
            "--rotations",
            "0",
            "--max-faces",
            max_faces,
            "--threads",
            "1"};
}

bool has_temporary(const fs::path& dir, const std::string& target) {
    for (const auto& name : entries(dir))
        if (name.rfind("." + target + ".tmp", 0) == 0) return true;
    return false;
}

}  // namespace

TEST(StressCommand, JsonReportGivesTheDeepestStableLevel) {
    const auto dir = test::test_dir("stress_cli");
    auto args = one_config("1024");
    for (std::string a : {"--format", "json", "-o", "report.json"}) args.push_back(a);
    const auto r = test::run(SUBDIVKIT_EXE, args, dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(entries(dir), std::vector<std::string>{"report.json"});
    const auto doc = nlohmann::json::parse(test::slurp(dir / "report.json"));
    ASSERT_EQ(doc["configs"].size(), 1u);
    const auto& c = doc["configs"][0];
    // 4 · 4^L faces ≤ 1024 up to L = 4.
    EXPECT_EQ(c["deepest_stable"], 4);
    EXPECT_EQ(c["levels"].size(), 5u);
    EXPECT_EQ(c["levels"][4]["faces"], 1024);
    EXPECT_EQ(c["levels"][4]["euler"], 2);
    EXPECT_NE(c["next_failure"].get<std::string>().find("--max-faces 1024"), std::string::npos);
    EXPECT_EQ(doc["levels_checked"], 5);
}

TEST(StressCommand, CsvHasOneRowPerLevel) {
    const auto dir = test::test_dir("stress_cli");
    auto args = one_config("300", "float,double");
    for (std::string a : {"--format", "csv"}) args.push_back(a);
    const auto r = test::run(SUBDIVKIT_EXE, args, dir, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    std::istringstream in(r.out);
    std::string line;
    std::vector<std::string> lines;
    while (std::getline(in, line)) lines.push_back(line);
    // Header, then levels 0..3 (256 faces) for float and for double.
    ASSERT_EQ(lines.size(), 1u + 2u * 4u) << r.out;
    EXPECT_EQ(lines[0].rfind("scheme,base,precision,", 0), 0u);
    EXPECT_EQ(lines[1].rfind("midpoint,tetrahedron,float,", 0), 0u) << lines[1];
    EXPECT_EQ(lines[5].rfind("midpoint,tetrahedron,double,", 0), 0u) << lines[5];
}

TEST(StressCommand, BadOptionsGiveAClearErrorAndNoFile) {
    const auto dir = test::test_dir("stress_cli");
    struct Case {
        std::vector<std::string> extra;
        std::string message;
    };
    const Case cases[] = {{{"--precisions", "half"}, "unknown precision 'half'"},  // appended
                          {{"--schemes", "loop"}, "unknown scheme 'loop'"},
                          {{"--radii", "-1"}, "radius -1"},
                          {{"--centres", "1:2"}, "--centres: '1:2'"},
                          {{"--format", "xml"}, "--format 'xml'"},
                          {{"--tolerance", "0"}, "radial tolerance 0"},
                          {{}, "--max-faces 2"},
                          {{"-o", "no/such/folder/report.txt"}, "cannot create a file"}};
    for (const auto& c : cases) {
        auto args = one_config(c.message == "--max-faces 2" ? "2" : "64");
        args.insert(args.end(), c.extra.begin(), c.extra.end());
        const auto r = test::run(SUBDIVKIT_EXE, args, dir, dir);
        EXPECT_NE(r.status, 0) << c.message;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
        EXPECT_TRUE(entries(dir).empty());
    }
}

// ---------------------------------------------------------------------------------------------
// Interruption at a named stage. SUBDIVKIT_TEST_STOP_AT=<stage> makes the command stop there
// (apps/subdivkit/interrupt.h: it prints "subdivkit: stopped at <stage>" and waits), so the
// signal always lands at that stage, whatever the machine's speed: no sleeping and hoping.
// ---------------------------------------------------------------------------------------------

/// Sets SUBDIVKIT_TEST_STOP_AT for the children spawned while in scope.
class StopAt {
public:
    explicit StopAt(const std::string& stage) {
        setenv("SUBDIVKIT_TEST_STOP_AT", stage.c_str(), 1);
    }
    ~StopAt() { unsetenv("SUBDIVKIT_TEST_STOP_AT"); }
    StopAt(const StopAt&) = delete;
    StopAt& operator=(const StopAt&) = delete;
};

/// Waits until the child says it stopped at `stage` (true) or ends first (false; then it has
/// been reaped and must not be waited for again).
bool wait_until_stopped(pid_t pid, const fs::path& io_dir, const std::string& stage) {
    const std::string line = "subdivkit: stopped at " + stage + "\n";
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    while (std::chrono::steady_clock::now() < deadline) {
        if (test::slurp(io_dir / ".stderr").find(line) != std::string::npos) return true;
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

struct StopCase {
    const char* name;
    std::vector<std::string> setup;  // a command run first (to completion), or empty
    std::vector<std::string> args;   // the command interrupted
    const char* stage;
    const char* temporary_of;        // the target whose temporary must exist at the stop, or ""
    std::vector<std::string> after;  // what the folder holds after the signal
};

void PrintTo(const StopCase& c, std::ostream* os) { *os << c.name; }

class InterruptAt : public ::testing::TestWithParam<std::tuple<StopCase, int>> {};

TEST_P(InterruptAt, LeavesOnlyWholeFiles) {
    const auto& [c, sig] = GetParam();
    const auto dir = test::test_dir("interrupt");
    if (!c.setup.empty()) {
        ASSERT_EQ(test::run(SUBDIVKIT_EXE, c.setup, dir, dir).status, 0);
    }
    pid_t pid = 0;
    {
        const StopAt stop(c.stage);
        pid = test::spawn(SUBDIVKIT_EXE, c.args, dir, dir);
    }
    ASSERT_TRUE(wait_until_stopped(pid, dir, c.stage))
        << "never reached " << c.stage << ": " << test::slurp(dir / ".stderr");
    if (*c.temporary_of != '\0') {
        EXPECT_TRUE(has_temporary(dir, c.temporary_of)) << "no temporary of " << c.temporary_of;
    } else {  // nothing is being written: the folder already holds what it will hold
        EXPECT_EQ(entries(dir), c.after) << "at " << c.stage;
    }
    ASSERT_EQ(kill(pid, sig), 0);
    const auto r = test::wait_for(pid, dir);
    EXPECT_EQ(r.signal, sig) << "status " << r.status << ": " << r.err;
    EXPECT_EQ(entries(dir), c.after);
}

const StopCase stop_cases[] = {
    {"SphereDirectPathSubdividing",
     {},
     {"sphere", "--level", "6", "-o", "out.glb"},
     "subdividing",
     "",
     {}},
    {"SphereWritingGlb",
     {},
     {"sphere", "--level", "3", "-o", "out.glb"},
     "writing-glb",
     "out.glb",
     {}},
    // .gltf + .bin: both temporaries are whole before either is renamed; either stop leaves none.
    {"SphereGltfWritingBin",
     {},
     {"sphere", "--level", "3", "-o", "out.gltf"},
     "writing-bin",
     "out.bin",
     {}},
    {"SphereGltfWritingGltf",
     {},
     {"sphere", "--level", "3", "-o", "out.gltf"},
     "writing-gltf",
     "out.gltf",
     {}},
    {"SphereGenericSubdividing",
     {},
     {"sphere", "--level", "4", "--normals", "area", "-o", "out.glb"},
     "subdividing",
     "",
     {}},
    {"SpherePreviewRendering",
     {},
     {"sphere", "--level", "2", "--normals", "area", "-o", "s.glb", "--preview", "p.png"},
     "rendering",
     "",
     {"s.glb"}},
    {"SpherePreviewWritingPng",
     {},
     {"sphere", "--level", "2", "--normals", "area", "-o", "s.glb", "--preview", "p.png"},
     "writing-png",
     "p.png",
     {"s.glb"}},
    {"RenderRendering",
     {"sphere", "--level", "2", "-o", "m.glb"},
     {"render", "m.glb", "-o", "out.png"},
     "rendering",
     "",
     {"m.glb"}},
    {"RenderWritingPng",
     {"sphere", "--level", "2", "-o", "m.glb"},
     {"render", "m.glb", "-o", "out.png"},
     "writing-png",
     "out.png",
     {"m.glb"}},
    {"SheetRendering",
     {},
     {"sheet", "--rows", "level=1,2", "--cols", "shading=flat,phong", "--tile", "32", "-o",
      "sheet.png"},
     "rendering",
     "",
     {}},
    {"SheetWritingPng",
     {},
     {"sheet", "--rows", "level=1,2", "--cols", "shading=flat,phong", "--tile", "32", "-o",
      "sheet.png"},
     "writing-png",
     "sheet.png",
     {}},
    {"CompareWritingReport",
     {},
     {"compare", "--schemes", "midpoint", "--bases", "tetrahedron", "--levels", "1-2", "--format",
      "csv", "-o", "report.csv"},
     "writing-report",
     "report.csv",
     {}},
    {"BenchWritingReport",
     {},
     {"bench", "--schemes", "midpoint", "--bases", "tetrahedron", "--levels", "1", "--normals",
      "analytic", "--repeats", "1", "--no-export", "-o", "bench.csv"},
     "writing-report",
     "bench.csv",
     {}},
};

INSTANTIATE_TEST_SUITE_P(
    Stages, InterruptAt,
    ::testing::Combine(::testing::ValuesIn(stop_cases), ::testing::Values(SIGINT, SIGTERM)),
    [](const auto& param_info) {
        return std::string(std::get<0>(param_info.param).name) +
               (std::get<1>(param_info.param) == SIGINT ? "_SIGINT" : "_SIGTERM");
    });

// The old file survives an interrupted overwrite byte for byte.
TEST(InterruptAt, ExistingPngSurvivesAnInterruptedOverwrite) {
    const auto dir = test::test_dir("interrupt");
    ASSERT_EQ(test::run(SUBDIVKIT_EXE, {"sphere", "--level", "2", "-o", "m.glb"}, dir, dir).status,
              0);
    ASSERT_EQ(test::run(SUBDIVKIT_EXE, {"render", "m.glb", "-o", "out.png"}, dir, dir).status, 0);
    const std::string before = test::slurp(dir / "out.png");
    pid_t pid = 0;
    {
        const StopAt stop("writing-png");
        pid = test::spawn(SUBDIVKIT_EXE, {"render", "m.glb", "--size", "64x48", "-o", "out.png"},
                          dir, dir);
    }
    ASSERT_TRUE(wait_until_stopped(pid, dir, "writing-png"));
    ASSERT_EQ(kill(pid, SIGTERM), 0);
    const auto r = test::wait_for(pid, dir);
    EXPECT_EQ(r.signal, SIGTERM);
    EXPECT_EQ(test::slurp(dir / "out.png"), before);
}

// Without the variable the hook does nothing: the same command runs to the end.
TEST(InterruptAt, UnsetStopsNowhere) {
    const auto dir = test::test_dir("interrupt");
    const auto r = test::run(SUBDIVKIT_EXE,
                             {"sheet", "--rows", "level=1", "--tile", "32", "-o", "sheet.png"}, dir,
                             dir);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err.find("stopped at"), std::string::npos);
    EXPECT_EQ(entries(dir), std::vector<std::string>{"sheet.png"});
}

// An interrupted overwrite of a .gltf and its .bin leaves both old files as they were.
TEST(InterruptAt, ExistingGltfAndBinSurviveAnInterruptedOverwrite) {
    for (const char* stage : {"writing-bin", "writing-gltf"}) {
        SCOPED_TRACE(stage);
        const auto dir = test::test_dir("interrupt");
        ASSERT_EQ(
            test::run(SUBDIVKIT_EXE, {"sphere", "--level", "1", "-o", "out.gltf"}, dir, dir).status,
            0);
        const std::string gltf = test::slurp(dir / "out.gltf"), bin = test::slurp(dir / "out.bin");
        pid_t pid = 0;
        {
            const StopAt stop(stage);
            pid = test::spawn(SUBDIVKIT_EXE, {"sphere", "--level", "3", "-o", "out.gltf"}, dir,
                              dir);
        }
        ASSERT_TRUE(wait_until_stopped(pid, dir, stage));
        EXPECT_TRUE(has_temporary(dir, "out.gltf"));
        EXPECT_TRUE(has_temporary(dir, "out.bin"));
        ASSERT_EQ(kill(pid, SIGINT), 0);
        const auto r = test::wait_for(pid, dir);
        EXPECT_EQ(r.signal, SIGINT);
        EXPECT_EQ(entries(dir), (std::vector<std::string>{"out.bin", "out.gltf"}));
        EXPECT_EQ(test::slurp(dir / "out.gltf"), gltf);
        EXPECT_EQ(test::slurp(dir / "out.bin"), bin);
        EXPECT_EQ(io::read_gltf(dir / "out.gltf").triangle_count(),
                  16u);  // the old level 1: 4 · 4 faces
    }
}

TEST(InterruptAt, ExistingGlbSurvivesAnInterruptedOverwrite) {
    const auto dir = test::test_dir("interrupt");
    ASSERT_EQ(
        test::run(SUBDIVKIT_EXE, {"sphere", "--level", "1", "-o", "out.glb"}, dir, dir).status, 0);
    const std::string before = test::slurp(dir / "out.glb");
    pid_t pid = 0;
    {
        const StopAt stop("writing-glb");
        pid = test::spawn(SUBDIVKIT_EXE, {"sphere", "--level", "3", "-o", "out.glb"}, dir, dir);
    }
    ASSERT_TRUE(wait_until_stopped(pid, dir, "writing-glb"));
    ASSERT_EQ(kill(pid, SIGTERM), 0);
    const auto r = test::wait_for(pid, dir);
    EXPECT_EQ(r.signal, SIGTERM);
    EXPECT_EQ(entries(dir), std::vector<std::string>{"out.glb"});
    EXPECT_EQ(test::slurp(dir / "out.glb"), before);
}
