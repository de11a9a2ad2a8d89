// The memory `cropline export` needs against the size of the store. Makes two stores of a
// sweep, at its replications and at ten times as many, then exports each one's runs table, as
// CSV and as JSON, in a process of its own (this program again, with --one), so that the peak
// resident set wait4 reports is the export's alone. The text is counted and dropped. Prints
// each export's bytes and peak, and the peak at 10x over that at 1x for each format.
//
// Usage: export_scale SWEEP [REPLICATIONS]   (default: the sweep's replications)

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>

#include "experiments/BatchRunner.hpp"
#include "experiments/Sweep.hpp"
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "reports/Export.hpp"
#include "reports/ResultStore.hpp"

namespace {

using namespace cropline;
namespace fs = std::filesystem;

std::uint64_t make_store(const experiments::Sweep& sweep, const std::string& path) {
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(path + ext);
  reports::ResultStore store(path);
  store.begin_batch(sweep);
  const unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  const std::uint64_t runs = experiments::BatchRunner(sweep, store, {jobs, {}, {}, {}}).run().ran;
  store.finish_batch();
  return runs;
}

struct Exported {
  std::string bytes;  // as the export counted them
  double peak_mib = 0;
};

// Exports `db`'s runs table as `format` in a process of its own, which prints the bytes it
// wrote to the pipe this one reads.
Exported exported(const std::string& db, const char* format) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("no pipe");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    dup2(fds[1], STDOUT_FILENO);
    execl("/proc/self/exe", "export_scale", "--one", db.c_str(), format, nullptr);
    _exit(127);
  }
  close(fds[1]);
  Exported e;
  char buffer[64];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) > 0;) {
    e.bytes.append(buffer, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  rusage usage{};
  if (pid <= 0 || wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0) {
    throw std::runtime_error("the export of " + db + " failed");
  }
  e.peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
  return e;
}

int one(const std::string& db, std::string_view format) {
  std::size_t bytes = 0;
  reports::Export::write(
      db, reports::Export::Table::runs,
      format == "json" ? reports::Export::Format::json : reports::Export::Format::csv,
      [&](std::string_view text) { bytes += text.size(); });
  std::printf("%zu", bytes);
  return 0;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc == 4 && std::string_view(argv[1]) == "--one") return one(argv[2], argv[3]);
  if (argc < 2) {
    std::fprintf(stderr, "usage: export_scale SWEEP [REPLICATIONS]\n");
    return 2;
  }
  experiments::Sweep sweep = experiments::Sweep::load_file(argv[1]);
  if (argc > 2) sweep.replications = std::strtoull(argv[2], nullptr, 10);
  const std::string dir =
      (fs::temp_directory_path() / ("cropline_export_scale_" + std::to_string(::getpid())))
          .string();
  fs::create_directories(dir);
  const std::string small = dir + "/1x.db", large = dir + "/10x.db";
  const std::uint64_t runs = make_store(sweep, small);
  sweep.replications *= 10;
  const std::uint64_t runs10 = make_store(sweep, large);
  std::printf("%s: %llu runs, and %llu at 10x\n", sweep.name.c_str(),
              static_cast<unsigned long long>(runs), static_cast<unsigned long long>(runs10));
  for (const char* format : {"csv", "json"}) {
    const Exported a = exported(small, format), b = exported(large, format);
    std::printf("%-4s 1x: %s bytes, peak RSS %.1f MiB; 10x: %s bytes, peak RSS %.1f MiB\n", format,
                a.bytes.c_str(), a.peak_mib, b.bytes.c_str(), b.peak_mib);
    std::printf("%-4s peak RSS at 10x the runs over 1x: %.3f\n", format, b.peak_mib / a.peak_mib);
  }
  fs::remove_all(dir);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "export_scale: %s\n", e.what());
  return 2;
}
