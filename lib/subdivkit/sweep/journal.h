#pragma once
// The rows file of a sweep: a header, then one block of rows per configuration, appended as
// each configuration finishes, in one write(2) per block (O_APPEND), so a crash or an
// interruption leaves whole blocks plus at most one torn one. Resuming keeps the whole blocks
// and drops the rest; finishing rewrites the file (atomically) with the blocks in plan order,
// so an interrupted and resumed sweep ends with the same rows, in the same order, as an
// uninterrupted one.

#include "subdivkit/sweep/plan.h"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace subdivkit::sweep {

class Journal {
public:
    /// `path` empty: rows are kept in memory only. Otherwise, with `resume` false the file is
    /// (re)started with the header; with `resume` true an existing file keeps its complete
    /// blocks (a torn last line or a block missing rows is dropped, and the file rewritten
    /// without it) and a missing file is started.
    /// \throw core::InvalidInput when a resumed file has another header or a configuration
    ///        this plan does not have (it belongs to another sweep); core::IOError naming the
    ///        path when it cannot be read or written.
    Journal(const Plan& plan, std::filesystem::path path, bool resume);
    ~Journal();
    Journal(const Journal&) = delete;
    Journal& operator=(const Journal&) = delete;

    std::size_t size() const { return blocks_.size(); }
    bool done(std::size_t i) const { return done_.at(i); }
    std::size_t n_done() const;
    /// How many configurations the file already held when it was opened.
    std::size_t resumed() const { return resumed_; }

    /// Records configuration i's block (from sweep::block) and appends it to the file.
    /// \throw core::InvalidInput for an index out of range or one already recorded;
    ///        core::IOError when the write fails.
    void record(std::size_t i, std::string block);

    /// The header and every recorded block, in plan order.
    std::string text() const;

    /// Rewrites the file as text(), atomically, and closes it.
    void finish();

private:
    void open_for_append();
    void append(const std::string& bytes);

    std::filesystem::path path_;
    std::string header_;
    std::vector<std::string> blocks_;
    std::vector<bool> done_;
    std::size_t resumed_ = 0;
    int fd_ = -1;
};

}  // namespace subdivkit::sweep
