#include "subdivkit/core/atomic_file.h"

#include "subdivkit/core/error.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace subdivkit;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const char* name) {
    const auto dir = fs::temp_directory_path() / (std::string("subdivkit_atomic_") + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

std::size_t entries(const fs::path& dir) {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir),
                                                  fs::directory_iterator()));
}

}  // namespace

TEST(AtomicFile, ReplacesAnExistingFileWholeAndLeavesNoTemporary) {
    const auto dir = fresh_dir("replace");
    core::write_file_atomically(dir / "a.txt", "first version, longer");
    core::write_file_atomically(dir / "a.txt", "second");
    EXPECT_EQ(slurp(dir / "a.txt"), "second");
    EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, MissingFolderFailsAndCreatesNothing) {
    const auto dir = fresh_dir("missing");
    EXPECT_THROW(core::write_file_atomically(dir / "no" / "a.txt", "x"), core::IOError);
    EXPECT_EQ(entries(dir), 0u);
}

TEST(AtomicFile, AFolderIsNotOverwritten) {
    const auto dir = fresh_dir("folder");
    fs::create_directory(dir / "sub");
    EXPECT_THROW(core::write_file_atomically(dir / "sub", "x"), core::IOError);
    EXPECT_TRUE(fs::is_directory(dir / "sub"));
}

TEST(AtomicFile, DevicesAreWrittenInPlaceNotReplaced) {
    core::write_file_atomically("/dev/null", "discarded");
    EXPECT_TRUE(fs::is_character_file("/dev/null"));
    EXPECT_TRUE(core::is_special_file("/dev/null"));
    const auto dir = fresh_dir("fifo");
    EXPECT_FALSE(core::is_special_file(dir));
    EXPECT_FALSE(core::is_special_file(dir / "absent"));
}

TEST(AtomicFile, TemporarySiblingFollowsTheCleanupConvention) {
    const auto t = core::temporary_sibling("/some/dir/out.glb");
    EXPECT_EQ(t.parent_path(), fs::path("/some/dir"));
    EXPECT_EQ(t.filename().string().rfind(".out.glb.tmp", 0), 0u);
    EXPECT_NE(core::temporary_sibling("x"), core::temporary_sibling("x"));
}
