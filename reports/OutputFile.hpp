#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cropline::reports {

// Every file a command writes (a report, a trace, a Gantt chart) goes through here: written
// to a temporary file in the target's folder and renamed into place, so that a failed write
// (a full disk) leaves what was there before and never a half-written file. Refused, as bad
// input, before anything is written: an output that is one of the command's inputs, a folder,
// a pipe or a device, one in a folder that is not there, or an existing SQLite database or
// one of its companion files (-wal, -shm, -journal): a results store is never overwritten by
// an output.
class OutputFile {
 public:
  static void write(const std::string& path, std::string_view content,
                    const std::vector<std::string>& inputs);
  // The same, for content produced piece by piece: `produce` hands each piece to the writer
  // it is given, so that a large output is never whole in memory. If it throws, nothing is
  // written.
  using Writer = std::function<void(std::string_view)>;
  static void stream(const std::string& path, const std::vector<std::string>& inputs,
                     const std::function<void(const Writer&)>& produce);
  // The refusals above, for a command to make before its long work rather than after it.
  static void check(const std::string& path, const std::vector<std::string>& inputs);
  // Whether two paths name the same existing file (by device and inode).
  static bool same_file(const std::string& a, const std::string& b);
  // Whether a file starts with SQLite's header.
  static bool is_sqlite(const std::string& path);
  // The SQLite database whose write-ahead log, index of it or journal `path` names (there or
  // not: SQLite would read a file of that name as one), if it is one.
  static std::optional<std::string> database_of(const std::string& path);
};

}  // namespace cropline::reports
