#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace subdivkit::core {

/// The caller passed something the function cannot work with (bad mesh, bad option).
struct InvalidInput : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

/// The mesh is not the topology an operation needs (non-triangle face, non-manifold vertex).
struct TopologyError : InvalidInput {
    using InvalidInput::InvalidInput;
};

/// Reading or writing a file failed; the message names the file and the problem.
struct IOError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Throws `E` with the streamed concatenation of `parts` as its message.
template <class E, class... Parts>
[[noreturn]] void fail(Parts&&... parts) {
    std::ostringstream os;
    os.precision(17);
    (os << ... << std::forward<Parts>(parts));
    throw E(os.str());
}

}  // namespace subdivkit::core
