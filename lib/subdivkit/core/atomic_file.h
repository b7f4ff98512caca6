#pragma once

#include <filesystem>
#include <string_view>

namespace subdivkit::core {

/// The temporary file used while writing `target`: ".<name>.tmp<16 hex digits>" in the same
/// folder (so the final rename never crosses a file system). Every writer in the toolkit uses
/// this name, so the CLI's interruption cleanup can find and remove what a run left behind.
std::filesystem::path temporary_sibling(const std::filesystem::path& target);

/// True when `path` exists and is neither a regular file nor a folder: a device such as
/// /dev/null, a FIFO or a socket. Renaming a file over one would replace the device node.
bool is_special_file(const std::filesystem::path& path);

/// Writes `bytes` to `target` so that it is whole or untouched: into `temporary_sibling` and
/// then renamed over `target`. A special file (device, FIFO) is written in place instead.
/// \throw IOError naming the path and the reason; no temporary file is left behind.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

}  // namespace subdivkit::core
