// libFuzzer target: the glTF/GLB importer (read_gltf_mesh and summarize_gltf) on arbitrary bytes.
// Expected rejections are core::IOError / core::InvalidInput; anything else (another exception,
// a sanitizer report, a crash, a hang, unbounded memory) is a finding.
//
// The input is written to a file in a private folder (the importer reads paths), next to a
// copy of the corpus' tetra.bin so that inputs naming it reach the accessor code.

#include "subdivkit/core/error.h"
#include "subdivkit/io/gltf.h"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

fs::path work_dir() {
    static const fs::path dir = [] {
        const char* base = std::getenv("SUBDIVKIT_FUZZ_DIR");
        fs::path d = fs::path(base ? base : fs::temp_directory_path().string()) /
                     ("gltf_fuzz." + std::to_string(getpid()));
        fs::create_directories(d);
        if (const char* bin = std::getenv("SUBDIVKIT_FUZZ_BIN")) {
            std::error_code ec;
            fs::copy_file(bin, d / "tetra.bin", fs::copy_options::overwrite_existing, ec);
        }
        return d;
    }();
    return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fs::path file = work_dir() / "input.gltf";
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    try {
        const auto mesh = subdivkit::io::read_gltf_mesh(file);
        // What was accepted is consistent: every index addresses a vertex.
        for (auto i : mesh.buffers.indices)
            if (i >= mesh.buffers.vertex_count()) std::abort();
        (void)subdivkit::io::summarize_gltf(file);
    } catch (const subdivkit::core::IOError&) {
    } catch (const subdivkit::core::InvalidInput&) {
    }
    return 0;
}
