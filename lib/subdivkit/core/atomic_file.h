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
/// Calls the before-rename hook (below) between the two steps.
/// \throw IOError naming the path and the reason; no temporary file is left behind.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

/// Called by every writer of the toolkit once `temporary` (the whole content of `target`) is
/// written and before it is renamed over `target`: the moment an interruption leaves only a
/// temporary file. The CLI uses it to stop there on request, so its interruption tests need
/// not guess the timing. One hook per process; null (the default) for none.
using BeforeRenameHook = void (*)(const std::filesystem::path& temporary,
                                  const std::filesystem::path& target);
void set_before_rename_hook(BeforeRenameHook hook);

/// Runs the hook, if one is set (for writers that manage their own temporaries).
void before_rename(const std::filesystem::path& temporary, const std::filesystem::path& target);

}  // namespace subdivkit::core
