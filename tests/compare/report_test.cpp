#include "subdivkit/compare/report.h"

#include "subdivkit/compare/sweep.h"
#include "subdivkit/core/error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

using namespace subdivkit;

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::string item;
    std::istringstream in(s);
    while (std::getline(in, item, sep)) out.push_back(item);
    return out;
}

std::vector<compare::Row> small_sweep() {
    compare::SweepOptions opts;
    opts.schemes = compare::parse_scheme_list("midpoint,sqrt3,om-butterfly");
    opts.max_level = 2;
    opts.repeats = 3;
    opts.error.hausdorff_samples = 128;
    return compare::run_sweep(opts);
}

}  // namespace

TEST(Sweep, OneRowPerSchemeAndLevelWithConsistentValues) {
    const auto rows = small_sweep();
    ASSERT_EQ(rows.size(), 9u);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto& r = rows[i];
        EXPECT_EQ(r.level, static_cast<int>(i % 3));
        EXPECT_EQ(r.normals.size(), 5u);
        EXPECT_GE(r.error.max_deviation, r.error.max_vertex_deviation);
        EXPECT_GE(r.error.max_deviation, r.error.surface.rms);
        EXPECT_NEAR(r.error.hausdorff.mesh_to_sphere, r.error.max_deviation, 0.0);
        EXPECT_GE(r.error.hausdorff.distance(), r.error.max_deviation);
        EXPECT_LT(r.error.area_volume.volume_error, 0.0);  // inscribed: less volume than the ball
        if (r.level > 0) {
            EXPECT_GE(r.subdivide_ms, rows[i - 1].subdivide_ms);
        }
        // The analytic normal is exact at the vertices (they lie on the sphere).
        EXPECT_LT(r.normals.back().vertex.max, 1e-14);
    }
    // Level 0 of every scheme is the same tetrahedron.
    EXPECT_DOUBLE_EQ(rows[0].error.max_deviation, 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(rows[3].error.max_deviation, 2.0 / 3.0);
}

TEST(Report, CsvHasOneWellFormedLinePerRow) {
    const auto rows = small_sweep();
    const auto text = compare::format_rows(rows, compare::Format::csv);
    const auto lines = split(text, '\n');
    ASSERT_EQ(lines.size(), rows.size() + 1);
    const auto header = split(lines[0], ',');
    std::vector<compare::NormalMethod> methods;
    for (const auto& n : rows[0].normals) methods.push_back(n.method);
    EXPECT_EQ(header, compare::csv_columns(methods));
    for (std::size_t i = 1; i < lines.size(); ++i) {
        const auto cells = split(lines[i], ',');
        ASSERT_EQ(cells.size(), header.size()) << lines[i];
        EXPECT_EQ(cells[0], rows[i - 1].scheme);
        EXPECT_EQ(std::stoul(cells[5]), rows[i - 1].faces);
        EXPECT_DOUBLE_EQ(std::stod(cells[7]), rows[i - 1].error.max_deviation);  // round trip
    }
}

TEST(Report, JsonParsesAndNestsTheSameValues) {
    const auto rows = small_sweep();
    const auto j = nlohmann::json::parse(compare::format_rows(rows, compare::Format::json));
    ASSERT_EQ(j["rows"].size(), rows.size());
    const auto& r = j["rows"][4];
    EXPECT_EQ(r["scheme"], rows[4].scheme);
    EXPECT_EQ(r["faces"], rows[4].faces);
    EXPECT_DOUBLE_EQ(r["deviation"]["max"].get<double>(), rows[4].error.max_deviation);
    EXPECT_NEAR(r["normals"]["max"]["interior"]["max_deg"].get<double>(),
                rows[4].normals[3].interior.max * 180 / std::numbers::pi, 1e-12);
    EXPECT_TRUE(r["quality"]["valence"].is_object());
}

TEST(Report, TableHasAHeaderAndALinePerRow) {
    const auto rows = small_sweep();
    const auto lines = split(compare::format_rows(rows, compare::Format::table), '\n');
    EXPECT_EQ(lines.size(), rows.size() + 1);
    EXPECT_NE(lines[0].find("max dev"), std::string::npos);
    EXPECT_THROW(compare::parse_format("xml"), core::InvalidInput);
}

TEST(WriteTextFile, ReplacesFilesWholeAndWritesDevicesInPlace) {
    const auto dir = std::filesystem::current_path() / "write_text_file";
    std::filesystem::create_directories(dir);
    compare::write_text_file(dir / "a.txt", "first");
    compare::write_text_file(dir / "a.txt", "second");
    std::ifstream in(dir / "a.txt");
    std::string text;
    std::getline(in, text);
    EXPECT_EQ(text, "second");
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);  // no temporaries
    compare::write_text_file("/dev/null", "discarded");
    EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
    EXPECT_THROW(compare::write_text_file(dir / "missing" / "a.txt", "x"), core::IOError);
}

TEST(Sweep, RejectsBadOptions) {
    compare::SweepOptions opts;
    EXPECT_THROW(compare::run_sweep(opts), core::InvalidInput);  // no scheme
    opts.schemes = compare::parse_scheme_list("midpoint");
    opts.min_level = 3;
    opts.max_level = 2;
    EXPECT_THROW(compare::run_sweep(opts), core::InvalidInput);
    opts.min_level = 0;
    opts.repeats = 0;
    EXPECT_THROW(compare::run_sweep(opts), core::InvalidInput);
    EXPECT_THROW(compare::parse_normal_list("uniform,bogus"), core::InvalidInput);
    EXPECT_TRUE(compare::parse_normal_list("none").empty());
}

// Progress: "meshes" 0 … schemes × bases × levels, each reported after its row is measured
// (on_row has seen exactly that many rows by then).
TEST(Sweep, ProgressCountsTheMeshesAfterTheirRows) {
    compare::SweepOptions opts;
    opts.schemes = compare::parse_scheme_list("midpoint,sqrt3");
    opts.bases = compare::parse_base_list("tetrahedron,octahedron");
    opts.min_level = 1;
    opts.max_level = 2;
    opts.normals = {};
    opts.error.hausdorff_samples = 16;
    std::uint64_t rows_seen = 0;
    std::vector<std::uint64_t> done;
    opts.on_row = [&](const compare::Row&, const core::TriMesh&) { ++rows_seen; };
    opts.progress = [&](std::string_view stage, std::uint64_t d, std::uint64_t total) {
        EXPECT_EQ(stage, "meshes");
        EXPECT_EQ(total, 8u);
        EXPECT_EQ(d, rows_seen);
        done.push_back(d);
    };
    EXPECT_EQ(compare::run_sweep(opts).size(), 8u);
    EXPECT_EQ(done, (std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
}
