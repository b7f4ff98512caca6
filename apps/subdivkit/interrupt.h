#pragma once
// Clean interruption: SIGINT, SIGTERM and SIGHUP leave no temporary or partial output behind.
//
// Every file the CLI writes goes to a temporary name beside its target (".<name>.tmp<hex>",
// the io module's and the commands' own convention) and is renamed into place, so the target
// is always whole or absent. What an interruption could leave is the temporary file itself;
// a command registers each target it is about to write with `PendingOutput`, and on a signal
// a dedicated thread (not a signal handler, so it may use the filesystem) removes the
// temporaries of every registered target, then lets the signal end the process as usual.

#include <filesystem>
#include <string>

namespace subdivkit::cli {

/// Blocks SIGINT, SIGTERM and SIGHUP in this thread (and so in every thread created after it)
/// and starts the thread that handles them. Call first thing in main.
void install_interrupt_cleanup();

/// Registers `target` (and its glTF sidecar `<stem>.bin`) for cleanup on interruption while
/// in scope.
class PendingOutput {
public:
    explicit PendingOutput(std::filesystem::path target);
    ~PendingOutput();
    PendingOutput(const PendingOutput&) = delete;
    PendingOutput& operator=(const PendingOutput&) = delete;

private:
    std::filesystem::path target_;
};

/// core::write_file_atomically, with `target` registered with PendingOutput meanwhile.
/// \throw core::IOError naming the path.
void write_file_atomically(const std::filesystem::path& target, const std::string& bytes);

}  // namespace subdivkit::cli
