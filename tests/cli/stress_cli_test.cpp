// `subdivkit stress` end to end, and interruption of a long run: SIGINT/SIGTERM must leave no
// temporary or partial file behind, and an existing output must survive an interrupted
// overwrite.

#include "support/process.h"

#include "subdivkit/io/gltf.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <thread>

#ifndef SUBDIVKIT_EXE
#error "SUBDIVKIT_EXE must name the subdivkit executable"
#endif
#ifndef SUBDIVKIT_INTERRUPT_LEVEL
#define SUBDIVKIT_INTERRUPT_LEVEL 11
#endif

using namespace subdivkit;
namespace fs = std::filesystem;
using test::entries;

namespace {

std::vector<std::string> one_config(const std::string& max_faces,
                                    const std::string& precisions = "double") {
    return {"stress", "--schemes", "midpoint", "--bases", "tetrahedron", "--precisions", precisions,
            "--radii", "1", "--centres", "origin", "--rotations", "0", "--max-faces", max_faces,
            "--threads", "1"};
}

bool has_temporary(const fs::path& dir, const std::string& target) {
    for (const auto& name : entries(dir))
        if (name.rfind("." + target + ".tmp", 0) == 0) return true;
    return false;
}

/// Waits until a temporary file of `target` appears in `dir` (the write has begun) or the
/// child ends; true when the temporary was seen.
bool wait_for_temporary(pid_t pid, const fs::path& dir, const std::string& target) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
    while (std::chrono::steady_clock::now() < deadline) {
        if (has_temporary(dir, target)) return true;
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid) return false;  // (reaped: caller must not wait)
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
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

TEST(Interrupt, SigintDuringSubdivisionLeavesNothing) {
    const auto dir = test::test_dir("interrupt");
    const pid_t pid = test::spawn(SUBDIVKIT_EXE,
                                  {"sphere", "--level", std::to_string(SUBDIVKIT_INTERRUPT_LEVEL),
                                   "-o", "out.glb"},
                                  dir, dir);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ASSERT_EQ(kill(pid, SIGINT), 0);
    const auto r = test::wait_for(pid, dir);
    EXPECT_EQ(r.signal, SIGINT) << "status " << r.status << ": " << r.err;
    EXPECT_TRUE(entries(dir).empty());
}

TEST(Interrupt, SigtermWhileWritingRemovesTheTemporaryFile) {
    const auto dir = test::test_dir("interrupt");
    const pid_t pid = test::spawn(SUBDIVKIT_EXE,
                                  {"sphere", "--level", std::to_string(SUBDIVKIT_INTERRUPT_LEVEL),
                                   "-o", "out.glb"},
                                  dir, dir);
    ASSERT_TRUE(wait_for_temporary(pid, dir, "out.glb")) << "the write never started";
    ASSERT_EQ(kill(pid, SIGTERM), 0);
    const auto r = test::wait_for(pid, dir);
    // Either the signal came first (nothing left), or the rename won the race (a whole file).
    if (r.signal == SIGTERM) {
        EXPECT_TRUE(entries(dir).empty());
    } else {
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(entries(dir), std::vector<std::string>{"out.glb"});
        EXPECT_NO_THROW(io::read_gltf(dir / "out.glb"));
    }
}

TEST(Interrupt, ExistingOutputSurvivesAnInterruptedOverwrite) {
    const auto dir = test::test_dir("interrupt");
    ASSERT_EQ(test::run(SUBDIVKIT_EXE, {"sphere", "--level", "1", "-o", "out.glb"}, dir, dir).status, 0);
    const std::string before = test::slurp(dir / "out.glb");
    const pid_t pid = test::spawn(SUBDIVKIT_EXE,
                                  {"sphere", "--level", std::to_string(SUBDIVKIT_INTERRUPT_LEVEL),
                                   "-o", "out.glb"},
                                  dir, dir);
    ASSERT_TRUE(wait_for_temporary(pid, dir, "out.glb")) << "the write never started";
    ASSERT_EQ(kill(pid, SIGTERM), 0);
    const auto r = test::wait_for(pid, dir);
    EXPECT_EQ(entries(dir), std::vector<std::string>{"out.glb"});
    if (r.signal == SIGTERM) {
        EXPECT_EQ(test::slurp(dir / "out.glb"), before);
    } else {
        EXPECT_NO_THROW(io::read_gltf(dir / "out.glb"));
    }
}
