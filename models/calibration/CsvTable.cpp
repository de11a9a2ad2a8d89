#include "models/calibration/CsvTable.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "models/calibration/CsvError.hpp"

namespace cropline::models {
namespace {

struct Fields {
  std::vector<std::string> text;
  std::vector<std::size_t> column;  // where each starts, from 1
};

Fields split(std::string_view line) {
  Fields out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.text.emplace_back(line.substr(start, comma - start));
    out.column.push_back(start + 1);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

CsvTable::CsvTable(std::string_view text, std::string name) : name_(std::move(name)) {
  // A byte-order mark is what spreadsheet programs put first; it is not part of a column name.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = text.find('\n', pos);
    std::string_view line = text.substr(pos, end - pos);
    pos = end == std::string_view::npos ? text.size() + 1 : end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    if (line.front() == '#') {
      comments_.emplace_back(line.substr(1));
      continue;
    }
    if (const auto q = line.find('"'); q != std::string_view::npos) {
      throw CsvError(line_no, q + 1,
                     "quoted fields are not read: write each field bare, without commas in it");
    }
    Fields fields = split(line);
    if (columns_.empty()) {
      columns_ = std::move(fields.text);
      header_columns_ = std::move(fields.column);
      header_line_ = line_no;
      continue;
    }
    if (fields.text.size() != columns_.size()) {
      throw CsvError(
          line_no,
          fields.text.size() > columns_.size() ? fields.column[columns_.size()] : line.size() + 1,
          fmt::format("expected {} fields, found {}", columns_.size(), fields.text.size()));
    }
    cells_.push_back(std::move(fields.text));
    column_of_field_.push_back(std::move(fields.column));
    line_of_row_.push_back(line_no);
  }
  if (columns_.empty()) throw CsvError(1, 1, "no header line naming the columns");
}

std::size_t CsvTable::index(std::string_view column) const {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == column) return i;
  }
  throw std::invalid_argument(fmt::format("{}: no column '{}'", name_, column));
}

std::size_t CsvTable::column_of(std::size_t row, std::string_view column) const {
  return column_of_field_.at(row).at(index(column));
}

const std::string& CsvTable::text(std::size_t row, std::string_view column) const {
  return cells_.at(row).at(index(column));
}

double CsvTable::number(std::size_t row, std::string_view column) const {
  const std::string& s = text(row, column);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
    throw CsvError(line_of_row_[row], column_of(row, column),
                   fmt::format("column '{}' holds '{}', not a number", column, s));
  }
  return v;
}

std::vector<double> CsvTable::numbers(std::string_view column) const {
  std::vector<double> out;
  for (std::size_t r = 0; r < rows(); ++r) out.push_back(number(r, column));
  return out;
}

}  // namespace cropline::models
