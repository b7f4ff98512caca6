#pragma once
// Per-test folders: every test that writes files gets a fresh one named after itself.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace subdivkit::test {

/// The source tree: $SUBDIVKIT_SOURCE_DIR (ctest sets it) when set and not empty, else `fallback`.
inline std::filesystem::path source_dir(const char* fallback = ".") {
    const char* env = std::getenv("SUBDIVKIT_SOURCE_DIR");
    return env != nullptr && *env != '\0' ? std::filesystem::path(env)
                                          : std::filesystem::path(fallback);
}

/// "Suite.Name" of the running test, with '/' (parameterised tests) replaced by '_'.
inline std::string current_test_name() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    return name;
}

/// `parent / current_test_name()`, emptied and created.
inline std::filesystem::path fresh_test_dir(const std::filesystem::path& parent) {
    const auto dir = parent / current_test_name();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace subdivkit::test
