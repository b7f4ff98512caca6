// write_gltf of an io::MeshSource: the streamed file is the buffers' file byte for byte, for
// any chunk size and thread count, and fails as the buffers' writer does, leaving nothing.

#include "subdivkit/io/gltf.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/test_dirs.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef SUBDIVKIT_GLTF_OUT
#error "SUBDIVKIT_GLTF_OUT must name the folder for validated glTF output"
#endif

using namespace subdivkit;
namespace fs = std::filesystem;

namespace {

fs::path stream_scratch_dir() {
    return test::fresh_test_dir(fs::path(SUBDIVKIT_GLTF_OUT).parent_path() / "gltf_scratch" /
                                "io_stream");
}

std::string bytes_of(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

/// An n × n grid in the plane z = 0 (two triangles a cell, every vertex used), normals +z.
core::MeshBuffers grid(std::uint32_t n, bool normals) {
    core::MeshBuffers m;
    for (std::uint32_t y = 0; y < n; ++y)
        for (std::uint32_t x = 0; x < n; ++x) {
            m.positions.insert(m.positions.end(), {float(x) * 0.25f - 1.0f, float(y) * 0.5f, 0.0f});
            if (normals) m.normals.insert(m.normals.end(), {0.0f, 0.0f, 1.0f});
        }
    for (std::uint32_t y = 0; y + 1 < n; ++y)
        for (std::uint32_t x = 0; x + 1 < n; ++x) {
            const std::uint32_t a = y * n + x, b = a + 1, c = a + n, d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, c, c, b, d});
        }
    return m;
}

/// Three triangles on five vertices: an odd number of uint16 indices, so the index view
/// is padded.
core::MeshBuffers odd_mesh() {
    core::MeshBuffers m;
    m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 0.5f, 0};
    m.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    m.indices = {0, 1, 2, 2, 1, 3, 1, 4, 3};
    return m;
}

/// `m` as a source that copies its ranges (two triangles a step when the count allows).
io::MeshSource source_of(const core::MeshBuffers& m, std::size_t chunk_bytes) {
    io::MeshSource s;
    s.vertices = m.vertex_count();
    s.triangles = m.triangle_count();
    s.normals = m.has_normals();
    s.triangle_step = s.triangles % 2 == 0 ? 2 : 1;
    s.chunk_bytes = chunk_bytes;
    s.fill_vertices = [&m](std::uint64_t b, std::uint64_t e, float* p, float* n) {
        std::copy(m.positions.begin() + 3 * b, m.positions.begin() + 3 * e, p);
        if (n) std::copy(m.normals.begin() + 3 * b, m.normals.begin() + 3 * e, n);
    };
    s.fill_triangles = [&m](std::uint64_t b, std::uint64_t e, std::uint32_t* t) {
        std::copy(m.indices.begin() + 3 * b, m.indices.begin() + 3 * e, t);
    };
    return s;
}

/// What write_gltf(path, m) throws, and that it leaves `dir` as it was.
std::string buffers_error(const core::MeshBuffers& m, const fs::path& path) {
    try {
        io::write_gltf(path, m);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "no error";
}

std::string source_error(const io::MeshSource& s, const fs::path& path, int threads) {
    try {
        io::write_gltf(path, s, {}, threads);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(GltfStream, FileEqualsTheBuffersFileForEveryChunkSizeAndThreadCount) {
    const auto dir = stream_scratch_dir();
    // uint16 (5 × 5, the odd mesh) and uint32 (300 × 300 = 90,000 vertices) indices.
    const core::MeshBuffers meshes[] = {grid(5, true), grid(300, true), grid(300, false),
                                        odd_mesh()};
    int compared = 0;
    for (const auto& m : meshes)
        for (const char* ext : {".glb", ".gltf"}) {
            const fs::path expected = dir / (std::string("buffers") + ext);
            io::write_gltf(expected, m);
            for (const std::size_t chunk :
                 {std::size_t{400}, std::size_t{4096}, std::size_t{1} << 20})
                for (const int threads : {1, 2}) {
                    const fs::path got = dir / (std::string("stream") + ext);
                    io::write_gltf(got, source_of(m, chunk), {}, threads);
                    SCOPED_TRACE(std::to_string(m.vertex_count()) + " vertices, " + ext +
                                 ", chunk " + std::to_string(chunk) + ", threads " +
                                 std::to_string(threads));
                    if (std::string(ext) == ".glb") {
                        EXPECT_EQ(bytes_of(got), bytes_of(expected));
                    } else {
                        EXPECT_EQ(bytes_of(dir / "stream.bin"), bytes_of(dir / "buffers.bin"));
                        std::string text = bytes_of(got);
                        const auto at = text.find("stream.bin");
                        ASSERT_NE(at, std::string::npos);
                        text.replace(at, 6, "buffers");
                        EXPECT_EQ(text, bytes_of(expected));
                    }
                    ++compared;
                }
        }
    EXPECT_EQ(compared, 48);
    // Negative control: one position one float ulp off changes the file.
    auto moved = grid(5, true);
    moved.positions[7] = std::nextafter(moved.positions[7], 2.0f);
    io::write_gltf(dir / "moved.glb", source_of(moved, 40));
    EXPECT_NE(bytes_of(dir / "moved.glb"), bytes_of(dir / "buffers.glb"));
}

TEST(GltfStream, BadMeshesFailAsTheBuffersWriterDoesAndLeaveNothing) {
    const auto dir = stream_scratch_dir();
    const fs::path path = dir / "s.glb";
    auto infinite = grid(40, true);
    infinite.positions[3 * 1000 + 1] = std::numeric_limits<float>::infinity();
    auto long_normal = grid(40, true);
    long_normal.normals[3 * 900 + 2] = 1.5f;
    auto both = long_normal;  // a bad normal before a bad position: the position is named
    both.positions[3 * 1500] = std::numeric_limits<float>::quiet_NaN();
    core::MeshBuffers empty;
    for (const auto* m : {&infinite, &long_normal, &both, &empty})
        for (const int threads : {1, 2}) {
            const std::string expected = buffers_error(*m, path);
            ASSERT_NE(expected, "no error");
            EXPECT_EQ(source_error(source_of(*m, 256), path, threads), expected);
            EXPECT_TRUE(names_in(dir).empty());
        }
    // Indices are made after the vertices are written: the failure still leaves nothing.
    auto out_of_range = grid(40, true);
    out_of_range.indices[5000] = 1600;
    EXPECT_NE(source_error(source_of(out_of_range, 256), path, 2).find("1600"), std::string::npos);
    EXPECT_TRUE(names_in(dir).empty());
    auto unused = grid(40, true);  // the last vertex in no triangle
    std::replace(unused.indices.begin(), unused.indices.end(), 1599u, 1598u);
    EXPECT_NE(source_error(source_of(unused, 256), path, 1).find("last vertex"), std::string::npos);
    EXPECT_TRUE(names_in(dir).empty());
    // Negative control: the same source, intact, writes.
    io::write_gltf(path, source_of(grid(40, true), 256));
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"s.glb"});
}

TEST(GltfStream, FailureMidStreamLeavesTheTargetUntouchedAndNoTemporaryFile) {
    const auto dir = stream_scratch_dir();
    const auto m = grid(200, true);
    for (const char* name : {"s.glb", "s.gltf"}) {
        const fs::path path = dir / name;
        std::ofstream(path) << "previous";
        for (const int threads : {1, 2}) {
            auto source = source_of(m, 4096);
            const auto fill = source.fill_triangles;
            source.fill_triangles = [&](std::uint64_t b, std::uint64_t e, std::uint32_t* t) {
                if (b >= 20000) throw std::runtime_error("disk full, say");
                fill(b, e, t);
            };
            EXPECT_EQ(source_error(source, path, threads), "disk full, say");
            EXPECT_EQ(bytes_of(path), "previous");
            EXPECT_EQ(names_in(dir), std::vector<std::string>{name});
        }
        // Negative control: without the failure the target is replaced.
        io::write_gltf(path, source_of(m, 4096));
        EXPECT_NE(bytes_of(path), "previous");
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
}

TEST(GltfStream, EmbeddedBuffersAreGatheredAndWrittenAsBuffersAre) {
    const auto dir = stream_scratch_dir();
    const auto m = grid(20, true);
    io::GltfWriteOptions opts;
    opts.embed_buffers = true;
    io::write_gltf(dir / "a.gltf", m, opts);
    io::write_gltf(dir / "b.gltf", source_of(m, 64), opts, 2);
    EXPECT_EQ(bytes_of(dir / "a.gltf"), bytes_of(dir / "b.gltf"));
    EXPECT_EQ(names_in(dir), (std::vector<std::string>{"a.gltf", "b.gltf"}));
}

/// The JSON chunk's length (bytes 12..15 of a GLB).
std::uint32_t json_chunk_length(const std::string& glb) {
    std::uint32_t n = 0;
    for (int i = 3; i >= 0; --i) n = n << 8 | static_cast<unsigned char>(glb.at(12 + i));
    return n;
}

TEST(GltfStream, TheGlbJsonLengthDoesNotDependOnTheBounds) {
    // The writer reserves 24 characters a bound, the widest a double prints in: none is wider.
    const std::string widest = nlohmann::json(-std::numeric_limits<double>::min()).dump();
    EXPECT_EQ(widest, "-2.2250738585072014e-308");
    std::mt19937_64 rng(15);
    std::size_t widest_seen = 0;
    for (int i = 0; i < 200000; ++i) {
        const double d = std::bit_cast<double>(rng());
        const float f = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
        for (const double x : {d, double{f}})
            if (std::isfinite(x))
                widest_seen = std::max(widest_seen, nlohmann::json(x).dump().size());
    }
    for (const double x : {std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::max(), -0.1, -1e-5, -0.0001234567890123457,
                           -123456789012345.67, double{-std::numeric_limits<float>::min()},
                           double{-std::numeric_limits<float>::denorm_min()}})
        widest_seen = std::max(widest_seen, nlohmann::json(x).dump().size());
    EXPECT_LE(widest_seen, widest.size());
    EXPECT_GE(widest_seen, widest.size() - 1);  // the sample reaches the widest forms

    // Meshes alike but for their values give GLBs of one length, JSON chunk and all; streamed
    // and from buffers the same bytes. Control: the bounds do differ between them.
    const auto dir = stream_scratch_dir();
    const auto plain = grid(6, true);
    std::size_t length = 0, json_length = 0;
    std::vector<std::string> documents;
    for (int trial = 0; trial < 40; ++trial) {
        auto m = plain;
        if (trial > 0)
            for (float& x : m.positions) {
                float v;
                do v = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
                while (!std::isfinite(v));
                x = trial % 2 ? v : -std::numeric_limits<float>::min() * float(rng() % 1000);
            }
        io::write_gltf(dir / "b.glb", m);
        io::write_gltf(dir / "s.glb", source_of(m, 100), {}, 1 + trial % 2);
        const std::string glb = bytes_of(dir / "b.glb");
        ASSERT_EQ(bytes_of(dir / "s.glb"), glb);
        if (trial == 0) length = glb.size(), json_length = json_chunk_length(glb);
        EXPECT_EQ(glb.size(), length);
        EXPECT_EQ(json_chunk_length(glb), json_length);
        EXPECT_EQ(json_length % 4, 0u);
        const std::string text = glb.substr(20, json_length);
        // Trailing spaces only, and the document whole before them.
        const auto end = text.find_last_not_of(' ');
        EXPECT_EQ(text[end], '}');
        EXPECT_TRUE(nlohmann::json::accept(text));
        documents.push_back(text.substr(0, end + 1));
    }
    std::sort(documents.begin(), documents.end());
    EXPECT_GT(std::unique(documents.begin(), documents.end()) - documents.begin(), 30);
}

TEST(GltfStream, ANanMadeInALateChunkFailsAndLeavesThePreviousFile) {
    const auto dir = stream_scratch_dir();
    const auto m = grid(200, true);  // 40,000 vertices, 4096-byte chunks of 341
    for (const bool normal : {false, true})
        for (const char* name : {"s.glb", "s.gltf"}) {
            const fs::path path = dir / name;
            std::ofstream(path) << "previous";
            // The same mesh as buffers, for the message the writer gives.
            auto bad = m;
            (normal ? bad.normals
                    : bad.positions)[3 * 39000 + 1] = std::numeric_limits<float>::quiet_NaN();
            const std::string expected = buffers_error(bad, dir / name);
            ASSERT_NE(expected.find(normal ? "normal 39000" : "vertex 39000"), std::string::npos)
                << expected;
            EXPECT_EQ(bytes_of(path), "previous");
            for (const int threads : {1, 2}) {
                auto source = source_of(m, 4096);
                const auto fill = source.fill_vertices;
                source.fill_vertices = [&](std::uint64_t b, std::uint64_t e, float* p, float* n) {
                    fill(b, e, p, n);
                    if (b <= 39000 && 39000 < e)
                        (normal ? n
                                : p)[3 * (39000 - b) + 1] = std::numeric_limits<float>::quiet_NaN();
                };
                EXPECT_EQ(source_error(source, path, threads), expected);
                EXPECT_EQ(bytes_of(path), "previous");
                EXPECT_EQ(names_in(dir), std::vector<std::string>{name});
            }
            // Negative control: the source without the NaN replaces the file.
            io::write_gltf(path, source_of(m, 4096), {}, 2);
            EXPECT_NE(bytes_of(path), "previous");
            fs::remove_all(dir);
            fs::create_directories(dir);
        }
}
