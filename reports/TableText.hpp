#pragma once

#include <iosfwd>
#include <string>

#include "reports/Export.hpp"
#include "reports/ResultStore.hpp"

namespace cropline::reports {

// An exported table's text, written to its stream in blocks as the rows come, so that a
// table of any length is never held whole. CSV: a header, then a line a row. JSON: an array
// of one object a row, keys in order, indented by two, as nlohmann::json's dump(2) writes the
// whole array. Reals carry ten significant digits (see Export); a column named swept_values
// holds JSON text and is written as the object it is.
class TableText {
 public:
  static constexpr std::size_t kBlock = std::size_t{1} << 20;  // bytes gathered per write

  TableText(Export::Format format, std::ostream& out) : format_(format), out_(out) {}

  void columns(const ResultStore::Columns& names);
  void row(const ResultStore::Row& values);
  // Ends the text (the JSON array's bracket) and writes what is left.
  void finish();

 private:
  void drain(bool last);

  Export::Format format_;
  std::ostream& out_;
  ResultStore::Columns columns_;
  std::string text_;
  bool any_row_ = false;
};

}  // namespace cropline::reports
