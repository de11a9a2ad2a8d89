#pragma once

#include <cstdint>
#include <functional>

namespace cropline::cli {

// Progress of a long command on stderr: a bar redrawn in place on a terminal, a line every
// tenth otherwise.
std::function<void(std::uint64_t done, std::uint64_t total)> progress_printer(const char* what);

}  // namespace cropline::cli
