#include "cli/Progress.hpp"

#include <chrono>
#include <memory>

#include <fmt/format.h>

#include "cli/Console.hpp"

namespace cropline::cli {

std::function<void(std::uint64_t, std::uint64_t)> progress_printer(const char* what) {
  const bool tty = Console::stderr_is_terminal();
  const auto start = std::chrono::steady_clock::now();
  auto last_tenth = std::make_shared<std::uint64_t>(0);
  return [tty, start, last_tenth, what](std::uint64_t done, std::uint64_t total) {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = s > 0 ? static_cast<double>(done) / s : 0;
    const double left = rate > 0 ? static_cast<double>(total - done) / rate : 0;
    if (tty) {
      const int width = 30;
      const int fill = total ? static_cast<int>(width * done / total) : width;
      Console::error(fmt::format("\r[{:=<{}}{:<{}}] {}/{} runs, {:.1f} runs/s, {:.0f} s left {}",
                                 "", fill, "", width - fill, done, total, rate, left,
                                 done == total ? "\n" : ""));
    } else if (total && (done * 10 / total > *last_tenth || done == total)) {
      *last_tenth = done * 10 / total;
      Console::error(fmt::format("{}: {}/{} runs, {:.1f} runs/s, {:.0f} s left\n", what, done,
                                 total, rate, left));
    }
  };
}

}  // namespace cropline::cli
