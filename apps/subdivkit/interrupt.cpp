#include "interrupt.h"

#include "subdivkit/core/atomic_file.h"
#include "subdivkit/core/error.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace subdivkit::cli {

namespace fs = std::filesystem;

namespace {

std::mutex registry_mutex;
std::vector<fs::path>& registry() {
    static std::vector<fs::path> targets;
    return targets;
}

sigset_t handled_signals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    return set;
}

// Removes ".<name>.tmp*" beside `target`.
void remove_temporaries(const fs::path& target) {
    std::string prefix(1, '.');  // (not "." + name: GCC 12 warns falsely, -Wrestrict)
    prefix += target.filename().string();
    prefix += ".tmp";
    const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.compare(0, prefix.size(), prefix) == 0) {
            std::error_code rm;
            fs::remove(it->path(), rm);
        }
    }
}

[[noreturn]] void handle_signals() {
    const sigset_t set = handled_signals();
    int sig = 0;
    while (sigwait(&set, &sig) != 0) {
    }
    {
        // Held until the process ends, so no target is (un)registered meanwhile.
        registry_mutex.lock();
        for (const auto& t : registry()) {
            remove_temporaries(t);
            remove_temporaries(fs::path(t).replace_extension(".bin"));
        }
    }
    // End the way the signal would have: default action, delivered to this thread.
    signal(sig, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, sig);
    pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    raise(sig);
    std::_Exit(128 + sig);
}

const char* requested_stop() {
    const char* stage = std::getenv("SUBDIVKIT_TEST_STOP_AT");
    return stage != nullptr && *stage != '\0' ? stage : nullptr;
}

/// The stage a write of `target` is: by its extension.
std::string_view writing_stage(const fs::path& target) {
    const std::string ext = target.extension().string();
    if (ext == ".glb") return "writing-glb";
    if (ext == ".gltf") return "writing-gltf";
    if (ext == ".bin") return "writing-bin";
    if (ext == ".png") return "writing-png";
    return "writing-report";
}

void stop_before_rename(const fs::path& /*temporary*/, const fs::path& target) {
    stage_reached(writing_stage(target));
}

}  // namespace

void install_interrupt_cleanup() {
    const sigset_t set = handled_signals();
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread(handle_signals).detach();
    if (requested_stop() != nullptr) core::set_before_rename_hook(stop_before_rename);
}

void stage_reached(std::string_view stage) {
    const char* requested = requested_stop();
    if (requested == nullptr || stage != requested) return;
    std::fprintf(stderr, "subdivkit: stopped at %s\n", requested);
    std::fflush(stderr);
    // The handled signals are blocked in every thread but the cleanup thread, so this thread
    // sleeps until that thread ends the process.
    for (;;) pause();
}

PendingOutput::PendingOutput(fs::path target) : target_(std::move(target)) {
    std::lock_guard lock(registry_mutex);
    registry().push_back(target_);
}

PendingOutput::~PendingOutput() {
    std::lock_guard lock(registry_mutex);
    auto& r = registry();
    for (auto it = r.begin(); it != r.end(); ++it)
        if (*it == target_) {
            r.erase(it);
            break;
        }
}

void write_file_atomically(const fs::path& target, const std::string& bytes) {
    const PendingOutput pending(target);
    core::write_file_atomically(target, bytes);
}

}  // namespace subdivkit::cli
