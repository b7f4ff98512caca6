// End to end: `subdivkit compare` and `subdivkit bench` run on small levels and write
// well-formed CSV, JSON and PNG files.

#include "subdivkit/raster/image.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef SUBDIVKIT_EXE
#error "SUBDIVKIT_EXE must name the subdivkit executable"
#endif

namespace fs = std::filesystem;

namespace {

fs::path work_dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path dir = fs::current_path() / "compare_cli" / info->name();
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Runs the executable with `args` (already shell-safe), stdout to `out`; returns the status.
int run(const std::string& args, const fs::path& out) {
    const std::string cmd = std::string("'") + SUBDIVKIT_EXE + "' " + args + " > '" + out.string() +
                            "' 2>&1";
    return std::system(cmd.c_str());
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(slurp(p));
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::istringstream l(line);
        std::string c;
        while (std::getline(l, c, ',')) cells.push_back(c);
        rows.push_back(cells);
    }
    return rows;
}

int column(const std::vector<std::string>& header, const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
}

}  // namespace

TEST(CompareCommand, WritesCsvPlotAndSheet) {
    const auto dir = work_dir();
    const int status =
        run("compare --schemes midpoint,sqrt3,cgal-loop --levels 0-2 --format csv -o '" +
                (dir / "rows.csv").string() + "' --plot '" + (dir / "plot.png").string() +
                "' --sheet '" + (dir / "sheet.png").string() + "' --hausdorff-samples 256",
            dir / "log.txt");
    ASSERT_EQ(status, 0) << slurp(dir / "log.txt");
    const auto rows = read_csv(dir / "rows.csv");
    ASSERT_EQ(rows.size(), 1u + 3 * 3);
    for (const auto& r : rows) EXPECT_EQ(r.size(), rows[0].size());
    const int faces = column(rows[0], "faces"), dev = column(rows[0], "max_dev");
    EXPECT_EQ(rows[1][faces], "4");
    EXPECT_DOUBLE_EQ(std::stod(rows[1][dev]), 2.0 / 3.0);
    EXPECT_EQ(rows[3][faces], "64");  // midpoint level 2
    EXPECT_EQ(rows[6][faces], "36");  // sqrt3 level 2
    const auto plot = subdivkit::raster::read_png(dir / "plot.png");
    EXPECT_GT(plot.width, 500);
    // The sheet: 3 rows (schemes) × 3 columns (levels) of 160-pixel cells with 2-pixel gaps.
    const auto sheet = subdivkit::raster::read_png(dir / "sheet.png");
    EXPECT_EQ(sheet.width, 3 * 160 + 4 * 2);
    EXPECT_EQ(sheet.height, 3 * 160 + 4 * 2);
    // The centre of every cell shows the lit sphere, not the background.
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) {
            const auto* px = sheet.at(2 + col * 162 + 80, 2 + row * 162 + 80);
            EXPECT_GT(px[0] + px[1] + px[2], 60) << row << "," << col;
        }
}

TEST(CompareCommand, WritesJsonAndTable) {
    const auto dir = work_dir();
    ASSERT_EQ(
        run("compare --schemes om-butterfly,osd-loop --bases octahedron --levels 1-2 --format json "
            "--normals max,analytic -o '" +
                (dir / "rows.json").string() + "'",
            dir / "log.txt"),
        0)
        << slurp(dir / "log.txt");
    const auto j = nlohmann::json::parse(slurp(dir / "rows.json"));
    ASSERT_EQ(j["rows"].size(), 4u);
    EXPECT_EQ(j["rows"][0]["faces"], 32);
    EXPECT_EQ(j["rows"][0]["normals"].size(), 2u);
    ASSERT_EQ(run("compare --levels 0-1", dir / "table.txt"), 0);
    const auto table = slurp(dir / "table.txt");
    EXPECT_NE(table.find("incenter"), std::string::npos);
    EXPECT_NE(table.find("max dev"), std::string::npos);
}

TEST(CompareCommand, RejectsBadOptionsWithAClearError) {
    const auto dir = work_dir();
    EXPECT_NE(run("compare --schemes nope", dir / "e1.txt"), 0);
    EXPECT_NE(slurp(dir / "e1.txt").find("unknown scheme 'nope'"), std::string::npos);
    EXPECT_NE(run("compare --levels 5-2", dir / "e2.txt"), 0);
    EXPECT_NE(run("compare --levels 0-14 --schemes midpoint --bases icosahedron", dir / "e3.txt"),
              0);
    EXPECT_NE(slurp(dir / "e3.txt").find("faces"), std::string::npos);
}

TEST(BenchCommand, WritesCsvParetoPlotAndAnswer) {
    const auto dir = work_dir();
    const int status =
        run("bench --schemes midpoint,om-loop --levels 0-3 --normals area,analytic --repeats 3 "
            "--render-size 64 --target 0.05 -o '" +
                (dir / "bench.csv").string() + "' --plot '" + (dir / "pareto.png").string() + "'",
            dir / "log.txt");
    const auto log = slurp(dir / "log.txt");
    ASSERT_EQ(status, 0) << log;
    const auto rows = read_csv(dir / "bench.csv");
    ASSERT_EQ(rows.size(), 1u + 2 * 4 * 2);
    for (const auto& r : rows) EXPECT_EQ(r.size(), rows[0].size());
    const int total = column(rows[0], "t_total_ms"), pareto = column(rows[0], "pareto");
    int on_front = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        EXPECT_GT(std::stod(rows[i][total]), 0.0);
        on_front += rows[i][pareto] == "1";
    }
    EXPECT_GE(on_front, 1);
    EXPECT_NE(log.find("Fastest configuration with max_dev <= 0.05"), std::string::npos) << log;
    EXPECT_GT(subdivkit::raster::read_png(dir / "pareto.png").width, 300);
}
