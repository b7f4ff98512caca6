#pragma once
// Where the CLI's run-time data lives: share/subdivkit beside the bin/ folder holding the
// executable, in the build tree and in an installed prefix alike (no compile-time paths).

#include <filesystem>

namespace subdivkit::cli {

/// <dir of the running executable>/../share/subdivkit, or $SUBDIVKIT_DATA_DIR when set.
/// \throw core::IOError when the executable's own path cannot be read.
std::filesystem::path data_dir();

}  // namespace subdivkit::cli
