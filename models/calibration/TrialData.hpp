#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace cropline::models {

// The tables a calibration is fitted from: the papers' (compiled in), each of which a scenario
// may replace by a table of the user's own trials in the same schema (see TrialSchema).
class TrialData {
 public:
  struct Table {
    std::string name;    // the paper's table it replaces, without ".csv"
    std::string source;  // where it came from, for people: the file's path
    std::string text;
  };

  // Replaces the paper's `table` by `text`, which must follow its schema: throws CsvError at
  // the first problem, std::invalid_argument for a table that cannot be replaced.
  void replace(std::string table, std::string source, std::string text);

  // The text of a table: the user's where one replaced it, else the paper's.
  std::string_view text(std::string_view table) const;
  bool replaces(std::string_view table) const;
  // Whether any of the tables named by this prefix ("kale", "broccoli", "seedling") is replaced.
  bool replaces_any(std::string_view prefix) const;
  const std::vector<Table>& replaced() const { return replaced_; }
  bool empty() const { return replaced_.empty(); }
  // What the data are, for a results store's key: the replaced tables' names and texts.
  std::string fingerprint() const;

 private:
  std::vector<Table> replaced_;
};

}  // namespace cropline::models
