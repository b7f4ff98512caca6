#include "subdivkit/sweep/plan.h"

#include "subdivkit/core/error.h"

#include <fmt/core.h>

#include <array>
#include <unordered_set>

#include <unistd.h>

namespace subdivkit::sweep {

namespace {

constexpr std::array<std::string_view, 4> kSweepColumns{"config", "part", "worker", "t_config_ms"};

bool printable_key(std::string_view key) {
    for (char c : key)
        if (c == ',' || c == '"' || c == '\n' || c == '\r') return false;
    return !key.empty();
}

/// A label safe in a CSV field without quoting.
std::string plain(std::string_view s) {
    std::string out(s);
    for (char& c : out)
        if (c == ',' || c == '"' || c == '\n' || c == '\r') c = '_';
    return out;
}

}  // namespace

void validate(const Plan& plan) {
    if (plan.keys.empty()) core::fail<core::InvalidInput>(plan.kind, " sweep: no configuration");
    if (!plan.run)
        core::fail<core::InvalidInput>(plan.kind, " sweep: nothing runs the configurations");
    std::unordered_set<std::string_view> seen;
    for (const auto& key : plan.keys) {
        if (!printable_key(key))
            core::fail<core::InvalidInput>(plan.kind, " sweep: configuration key '", key,
                                           "' is empty or holds ',', '\"' or a newline");
        if (!seen.insert(key).second)
            core::fail<core::InvalidInput>(plan.kind, " sweep: configuration '", key,
                                           "' is listed twice");
    }
}

std::span<const std::string_view> sweep_columns() { return kSweepColumns; }

bool is_timing_column(std::string_view name) {
    return name == "worker" || name.substr(0, 2) == "t_";
}

std::string header(const Plan& plan) {
    std::string out;
    for (const auto& c : plan.columns) out += c + ',';
    for (std::size_t i = 0; i < kSweepColumns.size(); ++i)
        (out += i ? "," : "") += kSweepColumns[i];
    return out;
}

std::string block(const Plan& plan, std::size_t i, const std::vector<std::string>& rows,
                  std::string_view worker, double ms) {
    if (i >= plan.keys.size())
        core::fail<core::InvalidInput>(plan.kind, " sweep: configuration ", i, " of ",
                                       plan.keys.size(), " does not exist");
    const std::string tail = plain(worker) + ',' + fmt::format("{:.3f}", ms);
    std::string out;
    if (rows.empty()) {
        out += std::string(plan.columns.size(), ',');
        out += plan.keys[i] + ",0/0," + tail + '\n';
        return out;
    }
    for (std::size_t k = 0; k < rows.size(); ++k) {
        out += rows[k];
        out += ',' + plan.keys[i] + ',' + std::to_string(k + 1) + '/' +
               std::to_string(rows.size()) + ',' + tail + '\n';
    }
    return out;
}

std::string this_worker() {
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
    return plain(std::string(host) + ':' + std::to_string(::getpid()));
}

}  // namespace subdivkit::sweep
