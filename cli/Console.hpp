#pragma once

#include <string_view>

namespace cropline::cli {

// Messages for the user on stderr. Writing them never throws and never aborts a run: when
// stderr cannot be written (a full log disk, a closed descriptor) the message is dropped.
class Console {
 public:
  static void error(std::string_view text) noexcept;
  static bool stderr_is_terminal() noexcept;
};

}  // namespace cropline::cli
