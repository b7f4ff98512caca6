// The sweep rows file: whole blocks kept on resume, torn or short ones dropped, plan order on
// finish, other sweeps' files refused; run_missing runs only what is missing.

#include "subdivkit/sweep/journal.h"
#include "subdivkit/sweep/run.h"

#include "support/test_dirs.h"

#include "subdivkit/core/error.h"

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace subdivkit::sweep {
namespace {

namespace fs = std::filesystem;

/// Configuration "c<i>" has i + 1 rows "c<i>,<k>,"x,y"" (a quoted comma, as stress's failure
/// column has), except "empty", which has none; "bad" throws.
Plan toy_plan(std::atomic<int>* runs = nullptr) {
    Plan p;
    p.kind = "toy";
    p.columns = {"name", "k", "note"};
    p.keys = {"c0", "c1", "empty", "c3", "bad"};
    p.run = [keys = p.keys, runs](std::size_t i) {
        if (runs) ++*runs;
        if (keys.at(i) == "bad") throw std::runtime_error("bad: always fails");
        std::vector<std::string> rows;
        if (keys[i] == "empty") return rows;
        for (std::size_t k = 0; k <= i; ++k)
            rows.push_back(keys[i] + "," + std::to_string(k) + ",\"x,y\"");
        return rows;
    };
    return p;
}

std::string block_of(const Plan& p, std::size_t i) { return block(p, i, p.run(i), "w:1", 1.5); }

std::string read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void append(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary | std::ios::app) << text;
}

fs::path dir() { return test::fresh_test_dir(fs::current_path()); }

TEST(SweepBlock, AppendsKeyPartWorkerAndTime) {
    const auto p = toy_plan();
    EXPECT_EQ(header(p), "name,k,note,config,part,worker,t_config_ms");
    EXPECT_EQ(block_of(p, 1), "c1,0,\"x,y\",c1,1/2,w:1,1.500\nc1,1,\"x,y\",c1,2/2,w:1,1.500\n");
    EXPECT_EQ(block_of(p, 2), ",,,empty,0/0,w:1,1.500\n");
    EXPECT_EQ(block(p, 0, {"a"}, "tcp://1.2.3.4:5,6", 2), "a,c0,1/1,tcp://1.2.3.4:5_6,2.000\n");
}

TEST(SweepJournal, ResumeKeepsWholeBlocksAndDropsATornOne) {
    const auto path = dir() / "rows.csv";
    const auto p = toy_plan();
    {
        Journal j(p, path, false);
        j.record(0, block_of(p, 0));
        j.record(2, block_of(p, 2));
    }
    const std::string whole = read(path);
    const std::string c3 = block_of(p, 3);
    append(path, c3.substr(0, c3.find('\n') + 5));  // one row and a torn one of c3's four
    Journal j(p, path, true);
    EXPECT_TRUE(j.done(0));
    EXPECT_TRUE(j.done(2));
    EXPECT_FALSE(j.done(1));
    EXPECT_FALSE(j.done(3));
    EXPECT_EQ(j.resumed(), 2u);
    EXPECT_EQ(read(path), whole);  // the torn block is gone from the file
}

TEST(SweepJournal, BlockMissingItsLastRowIsDropped) {
    const auto path = dir() / "rows.csv";
    const auto p = toy_plan();
    { Journal j(p, path, false); }
    std::string c3 = block_of(p, 3);
    c3.erase(c3.rfind('\n', c3.size() - 2) + 1);  // 3 of its 4 rows, each whole
    append(path, c3 + block_of(p, 1));
    Journal j(p, path, true);
    EXPECT_FALSE(j.done(3));
    EXPECT_TRUE(j.done(1));
}

TEST(SweepJournal, FinishWritesPlanOrderWhateverTheFinishingOrder) {
    const auto d = dir();
    const auto p = toy_plan();
    Journal a(p, d / "a.csv", false), b(p, d / "b.csv", false);
    for (std::size_t i : {0, 1, 2, 3}) a.record(i, block_of(p, i));
    for (std::size_t i : {3, 0, 2, 1}) b.record(i, block_of(p, i));
    EXPECT_NE(read(d / "a.csv"), read(d / "b.csv"));  // appended as they finished
    a.finish();
    b.finish();
    EXPECT_EQ(read(d / "a.csv"), read(d / "b.csv"));
    EXPECT_EQ(read(d / "a.csv"), a.text());
    EXPECT_THROW(b.record(1, block_of(p, 1)), core::InvalidInput);  // no duplicates
}

TEST(SweepJournal, AnotherSweepsFileIsRefusedAndLeftAlone) {
    const auto d = dir();
    auto other = toy_plan();
    other.columns = {"name", "k", "comment"};
    { Journal j(other, d / "cols.csv", false); }
    EXPECT_THROW(Journal(toy_plan(), d / "cols.csv", true), core::InvalidInput);

    auto renamed = toy_plan();
    renamed.keys[0] = "z0";
    {
        Journal j(renamed, d / "keys.csv", false);
        j.record(0, block_of(renamed, 0));
    }
    const std::string before = read(d / "keys.csv");
    EXPECT_THROW(Journal(toy_plan(), d / "keys.csv", true), core::InvalidInput);
    EXPECT_EQ(read(d / "keys.csv"), before);
}

TEST(SweepRun, RunsOnlyWhatIsMissingAndReportsWhatFailed) {
    const auto path = dir() / "rows.csv";
    std::atomic<int> runs{0};
    const auto p = toy_plan(&runs);
    {
        Journal j(p, path, false);
        j.record(1, block(p, 1, toy_plan().run(1), "w:1", 1.0));
    }
    Journal j(p, path, true);
    std::size_t calls = 0;
    const auto failures = run_missing(p, j, 2, [&](const Progress& pr) {
        ++calls;
        EXPECT_EQ(pr.total, 5u);
        EXPECT_EQ(pr.to_run, 4u);
    });
    EXPECT_EQ(runs.load(), 4);  // not c1 again
    EXPECT_EQ(calls, 4u);
    ASSERT_EQ(failures.size(), 1u);
    EXPECT_EQ(p.keys[failures[0].index], "bad");
    EXPECT_EQ(failures[0].reason, "bad: always fails");
    EXPECT_EQ(j.n_done(), 4u);
    EXPECT_FALSE(j.done(4));
}

TEST(SweepPlan, KeysMustBeUniqueAndPlain) {
    auto p = toy_plan();
    p.keys[1] = "c0";
    EXPECT_THROW(validate(p), core::InvalidInput);
    p.keys[1] = "c,1";
    EXPECT_THROW(validate(p), core::InvalidInput);
    p.keys[1] = "";
    EXPECT_THROW(validate(p), core::InvalidInput);
}

}  // namespace
}  // namespace subdivkit::sweep
