// The CPU one process costs from exec to exit: runs a command repeatedly, alternating with a
// reference command (by default /bin/true, an empty process), and prints the median user + system
// CPU of each, as the kernel accounts them to the child (wait4's rusage). Wall-clock time on a
// shared machine drifts; a child's own CPU does not.
//
// Usage: startup_cost [--runs N] [--reference PATH] -- COMMAND [ARGS...]
// Prints: "command <median> ms (min, max)", the same for the reference, and their difference.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace {

// CPU milliseconds of one run of argv, its output discarded; a negative value if it failed.
double child_cpu_ms(const std::vector<char*>& argv) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1.0;
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return -1.0;
  const auto ms = [](const timeval& t) {
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_usec);
  };
  return ms(usage.ru_utime) + ms(usage.ru_stime);
}

struct Summary {
  double median, min, max;
};

Summary summarise(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}

int usage() {
  std::fprintf(stderr, "usage: startup_cost [--runs N] [--reference PATH] -- COMMAND [ARGS...]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 101;
  std::string reference = "/bin/true";
  int i = 1;
  for (; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--") break;
    if (a == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (a == "--reference" && i + 1 < argc) {
      reference = argv[++i];
    } else {
      return usage();
    }
  }
  if (i + 1 >= argc || runs < 1) return usage();
  std::vector<char*> command(argv + i + 1, argv + argc);
  command.push_back(nullptr);
  std::vector<char*> empty{reference.data(), nullptr};

  std::vector<double> cmd_ms, ref_ms;
  for (int r = 0; r < runs; ++r) {
    const double c = child_cpu_ms(command);
    const double e = child_cpu_ms(empty);
    if (c < 0 || e < 0) {
      std::fprintf(stderr, "startup_cost: %s did not run and exit 0\n",
                   c < 0 ? argv[i + 1] : reference.c_str());
      return 1;
    }
    cmd_ms.push_back(c);
    ref_ms.push_back(e);
  }
  const Summary c = summarise(cmd_ms), e = summarise(ref_ms);
  std::printf("command   median %.2f ms CPU (min %.2f, max %.2f) over %d runs\n", c.median, c.min,
              c.max, runs);
  std::printf("reference median %.2f ms CPU (min %.2f, max %.2f): %s\n", e.median, e.min, e.max,
              reference.c_str());
  return 0;
}
