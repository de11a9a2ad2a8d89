#pragma once

#include <string>

#include "reports/BlockWriter.hpp"
#include "reports/Export.hpp"
#include "reports/OutputFile.hpp"
#include "reports/ResultStore.hpp"

namespace cropline::reports {

// An exported table's text, handed on in blocks as the rows come, so that a table of any
// length is never held whole. CSV: a header, then a line a row. JSON: an array of one object
// a row, keys in order, indented by two, as nlohmann::json's dump(2) writes the whole array.
// Reals carry ten significant digits (see Export); a column named swept_values holds JSON
// text and is written as the object it is.
class TableText {
 public:
  TableText(Export::Format format, OutputFile::Writer put)
      : format_(format), out_(std::move(put)) {}

  void columns(const ResultStore::Columns& names);
  void row(const ResultStore::Row& values);
  // Ends the text (the JSON array's bracket) and hands on what is left.
  void finish();

 private:
  Export::Format format_;
  BlockWriter out_;
  ResultStore::Columns columns_;
  std::string line_;  // the row being written, kept for its capacity
  bool any_row_ = false;
};

}  // namespace cropline::reports
