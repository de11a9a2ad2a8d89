#include "models/calibration/CsvTable.hpp"

#include <charconv>
#include <stdexcept>

#include <fmt/format.h>

namespace cropline::models {
namespace {

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.emplace_back(line.substr(start, comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

CsvTable::CsvTable(std::string_view text, std::string name) : name_(std::move(name)) {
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
    std::vector<std::string> fields = split(line);
    if (columns_.empty()) {
      columns_ = std::move(fields);
      continue;
    }
    if (fields.size() != columns_.size()) {
      throw std::invalid_argument(fmt::format("{}:{}: expected {} fields, found {}", name_, line_no,
                                              columns_.size(), fields.size()));
    }
    cells_.push_back(std::move(fields));
    line_of_row_.push_back(line_no);
  }
  if (columns_.empty()) throw std::invalid_argument(fmt::format("{}: no header line", name_));
}

std::size_t CsvTable::index(std::string_view column) const {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == column) return i;
  }
  throw std::invalid_argument(fmt::format("{}: no column '{}'", name_, column));
}

const std::string& CsvTable::text(std::size_t row, std::string_view column) const {
  return cells_.at(row).at(index(column));
}

double CsvTable::number(std::size_t row, std::string_view column) const {
  const std::string& s = text(row, column);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) {
    throw std::invalid_argument(fmt::format("{}:{}: column '{}' holds '{}', not a number", name_,
                                            line_of_row_[row], column, s));
  }
  return v;
}

std::vector<double> CsvTable::numbers(std::string_view column) const {
  std::vector<double> out;
  for (std::size_t r = 0; r < rows(); ++r) out.push_back(number(r, column));
  return out;
}

}  // namespace cropline::models
