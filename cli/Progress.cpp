#include "cli/Progress.hpp"

#include <chrono>
#include <cstdio>
#include <memory>

#include <fmt/format.h>
#include <unistd.h>

namespace cropline::cli {

std::function<void(std::uint64_t, std::uint64_t)> progress_printer(const char* what) {
  const bool tty = isatty(STDERR_FILENO) != 0;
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
      fmt::print(stderr, "\r[{:=<{}}{:<{}}] {}/{} runs, {:.1f} runs/s, {:.0f} s left ", "", fill,
                 "", width - fill, done, total, rate, left);
      if (done == total) fmt::print(stderr, "\n");
    } else if (total && (done * 10 / total > *last_tenth || done == total)) {
      *last_tenth = done * 10 / total;
      fmt::print(stderr, "{}: {}/{} runs, {:.1f} runs/s, {:.0f} s left\n", what, done, total, rate,
                 left);
    }
  };
}

}  // namespace cropline::cli
