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
#include <string_view>

namespace subdivkit::cli {

/// Blocks SIGINT, SIGTERM and SIGHUP in this thread (and so in every thread created after it)
/// and starts the thread that handles them. Call first thing in main. Also arms the test
/// hook below when SUBDIVKIT_TEST_STOP_AT is set.
void install_interrupt_cleanup();

/// Test hook for deterministic interruption tests. With the environment variable
/// SUBDIVKIT_TEST_STOP_AT=<stage>, the command stops when it reaches that stage: it prints
/// "subdivkit: stopped at <stage>" on stderr and waits for a signal, which then ends it through
/// the cleanup above. Stages: "subdividing" and "rendering" (the commands call this before
/// that work), and "writing-glb", "writing-gltf", "writing-bin", "writing-png",
/// "writing-report" (every other file), reached by the writers' before-rename hook
/// (core::before_rename) with the whole temporary file on disk and the target untouched.
/// Without the variable, or for another stage: no effect.
void stage_reached(std::string_view stage);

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
