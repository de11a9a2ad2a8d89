#include "cli/Console.hpp"

#include <cstdio>

#include <unistd.h>

namespace cropline::cli {

void Console::error(std::string_view text) noexcept {
  if (std::fwrite(text.data(), 1, text.size(), stderr) != text.size()) std::clearerr(stderr);
  if (std::fflush(stderr) != 0) std::clearerr(stderr);
}

bool Console::stderr_is_terminal() noexcept {
  return ::isatty(STDERR_FILENO) != 0;
}

}  // namespace cropline::cli
