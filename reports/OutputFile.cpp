#include "reports/OutputFile.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/InputError.hpp"
#include "engine/IoError.hpp"

namespace cropline::reports {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, int error) {
  throw IoError(fmt::format("cannot write {}: {}", path, std::strerror(error)));
}

}  // namespace

bool OutputFile::same_file(const std::string& a, const std::string& b) {
  struct stat sa {};
  struct stat sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

bool OutputFile::is_sqlite(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char header[16] = {};
  in.read(header, sizeof header);
  return in.gcount() == 16 && std::memcmp(header, "SQLite format 3", 16) == 0;
}

std::optional<std::string> OutputFile::database_of(const std::string& path) {
  for (const std::string_view suffix : {"-wal", "-shm", "-journal"}) {
    if (!std::string_view(path).ends_with(suffix)) continue;
    std::string db = path.substr(0, path.size() - suffix.size());
    std::error_code ec;
    if (fs::is_regular_file(db, ec) && is_sqlite(db)) return db;
  }
  return std::nullopt;
}

void OutputFile::check(const std::string& path, const std::vector<std::string>& inputs) {
  if (path.empty()) throw InputError("the output file has no name");
  for (const std::string& in : inputs) {
    if (same_file(path, in)) {
      throw InputError(
          fmt::format("{} is also an input of this command: refusing to write over it", path));
    }
  }
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) throw InputError(fmt::format("{} is a folder", path));
  // Reading a pipe's header would wait for a writer, and a rename would replace a device.
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    throw InputError(fmt::format("{} is not a regular file (a device or a pipe?)", path));
  }
  if (fs::exists(st) && is_sqlite(path)) {
    throw InputError(
        fmt::format("{} is a SQLite database (a results store?): refusing to write over it", path));
  }
  if (const auto db = database_of(path)) {
    throw InputError(fmt::format(
        "{} is a file of the SQLite database {} (a results store?): refusing to write it", path,
        *db));
  }
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // A folder that is not there is a mistyped path, not a failing disk.
  if (!fs::is_directory(dir, ec)) {
    throw InputError(fmt::format("cannot write {}: {} {}", path, dir.string(),
                                 fs::exists(dir, ec) ? "is not a folder" : "does not exist"));
  }
}

void OutputFile::write(const std::string& path, std::string_view content,
                       const std::vector<std::string>& inputs) {
  stream(path, inputs, [&](const Writer& put) { put(content); });
}

void OutputFile::stream(const std::string& path, const std::vector<std::string>& inputs,
                        const std::function<void(const Writer&)>& produce) {
  check(path, inputs);
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // fmt, not operator+: GCC 12 reports a false overlap in that concatenation.
  std::string temp = (dir / fmt::format(".{}.XXXXXX", target.filename().string())).string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) fail(path, errno);
  const Writer put = [&](std::string_view content) {
    std::size_t done = 0;
    while (done < content.size()) {
      const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        fail(path, errno);
      }
      done += static_cast<std::size_t>(n);
    }
  };
  try {
    produce(put);
  } catch (...) {
    ::close(fd);
    ::unlink(temp.c_str());
    throw;
  }
  // The content must be on disk before it replaces anything; the file gets the usual mode.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd, 0666 & ~mask) != 0 || ::fsync(fd) != 0 || ::close(fd) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    fail(path, error);
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    fail(path, error);
  }
}

}  // namespace cropline::reports
