// The rows file of a sweep: resume parsing, appending whole blocks, the final ordered rewrite.

#include "subdivkit/sweep/journal.h"

#include "subdivkit/core/atomic_file.h"
#include "subdivkit/core/error.h"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include <fcntl.h>
#include <unistd.h>

namespace subdivkit::sweep {

namespace fs = std::filesystem;

namespace {

/// The sweep columns of one line, split off from the right (plan columns may hold quoted
/// commas; the sweep columns never do).
struct Tail {
    std::string_view key;
    std::size_t part = 0, parts = 0;
};

bool parse_tail(std::string_view line, Tail& t) {
    std::size_t end = line.size();
    std::string_view fields[4];  // t_config_ms, worker, part, config
    for (auto& f : fields) {
        const std::size_t comma = line.rfind(',', end == 0 ? 0 : end - 1);
        if (comma == std::string_view::npos || end == 0) return false;
        f = line.substr(comma + 1, end - comma - 1);
        end = comma;
    }
    t.key = fields[3];
    const auto part = fields[2];
    const std::size_t slash = part.find('/');
    if (slash == std::string_view::npos) return false;
    const auto a = part.substr(0, slash), b = part.substr(slash + 1);
    if (std::from_chars(a.data(), a.data() + a.size(), t.part).ec != std::errc{} ||
        std::from_chars(b.data(), b.data() + b.size(), t.parts).ec != std::errc{})
        return false;
    return t.part <= t.parts && (t.part > 0 || t.parts == 0);
}

std::string read_all(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) core::fail<core::IOError>(path.string(), ": cannot read: ", std::strerror(errno));
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

Journal::Journal(const Plan& plan, fs::path path, bool resume)
    : path_(std::move(path)), header_(header(plan)), blocks_(plan.keys.size()),
      done_(plan.keys.size(), false) {
    validate(plan);
    if (path_.empty()) return;
    if (!resume || !fs::exists(path_)) {
        core::write_file_atomically(path_, header_ + '\n');
        open_for_append();
        return;
    }
    const std::string text = read_all(path_);
    std::unordered_map<std::string_view, std::size_t> index;
    for (std::size_t i = 0; i < plan.keys.size(); ++i) index.emplace(plan.keys[i], i);

    std::size_t pos = text.find('\n');
    const std::string_view first(text.data(), pos == std::string::npos ? text.size() : pos);
    if (pos == std::string::npos || first != header_)
        core::fail<core::InvalidInput>(
            path_.string(), ": its header is not this ", plan.kind,
            " sweep's (another command or other columns); resume needs the file this sweep wrote");
    ++pos;
    bool dropped = false;
    std::string current;  // the block being read
    Tail expect;
    std::string_view current_key;
    auto close_block = [&] {
        current.clear();
        current_key = {};
    };
    while (pos < text.size()) {
        const std::size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) {  // torn last line
            dropped = true;
            break;
        }
        const std::string_view line(text.data() + pos, nl - pos);
        pos = nl + 1;
        Tail t;
        if (!parse_tail(line, t)) {
            dropped = true;
            close_block();
            continue;
        }
        const auto it = index.find(t.key);
        if (it == index.end())
            core::fail<core::InvalidInput>(path_.string(), ": configuration '", t.key,
                                           "' is not in this ", plan.kind,
                                           " sweep (the file was written with other options)");
        const bool continues = !current.empty() && t.key == current_key &&
                               t.part == expect.part + 1 && t.parts == expect.parts;
        if (!continues) {
            if (!current.empty()) dropped = true;  // the previous block stopped short
            close_block();
            if (t.part > 1) {
                dropped = true;
                continue;
            }
        }
        current.append(line).push_back('\n');
        current_key = t.key;
        expect = t;
        if (t.part == t.parts) {
            const std::size_t i = it->second;
            if (done_[i]) dropped = true;  // a repeated block: keep the first
            else {
                blocks_[i] = current;
                done_[i] = true;
                ++resumed_;
            }
            close_block();
        }
    }
    if (!current.empty()) dropped = true;
    if (dropped) {
        std::string kept = header_ + '\n';
        // In file order is not needed: plan order is what finish() writes anyway.
        for (const auto& b : blocks_) kept += b;
        core::write_file_atomically(path_, kept);
    }
    open_for_append();
}

Journal::~Journal() {
    if (fd_ >= 0) ::close(fd_);
}

void Journal::open_for_append() {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0)
        core::fail<core::IOError>(path_.string(),
                                  ": cannot open for appending: ", std::strerror(errno));
}

void Journal::append(const std::string& bytes) {
    // One write(2) per block: with O_APPEND the block lands whole at the end of the file.
    std::size_t off = 0;
    while (off < bytes.size()) {
        const ssize_t n = ::write(fd_, bytes.data() + off, bytes.size() - off);
        if (n < 0) {
            if (errno == EINTR) continue;
            core::fail<core::IOError>(path_.string(), ": appending failed: ", std::strerror(errno));
        }
        off += static_cast<std::size_t>(n);
    }
}

std::size_t Journal::n_done() const {
    std::size_t n = 0;
    for (bool d : done_) n += d ? 1 : 0;
    return n;
}

void Journal::record(std::size_t i, std::string block) {
    if (i >= blocks_.size())
        core::fail<core::InvalidInput>("sweep journal: configuration ", i, " of ", blocks_.size(),
                                       " does not exist");
    if (done_[i])
        core::fail<core::InvalidInput>("sweep journal: configuration ", i, " is recorded already");
    if (block.empty() || block.back() != '\n')
        core::fail<core::InvalidInput>("sweep journal: configuration ", i,
                                       ": a block is whole lines");
    if (fd_ >= 0) append(block);
    blocks_[i] = std::move(block);
    done_[i] = true;
}

std::string Journal::text() const {
    std::string out = header_ + '\n';
    for (const auto& b : blocks_) out += b;
    return out;
}

void Journal::finish() {
    if (path_.empty()) return;
    if (fd_ >= 0) {
        ::close(fd_);
        fd_ = -1;
    }
    core::write_file_atomically(path_, text());
}

}  // namespace subdivkit::sweep
