#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace cropline::models {

// A small comma-separated table as the data files hold them: '#' lines are comments (the
// source and notes), the first other line names the columns.
class CsvTable {
 public:
  // Throws std::invalid_argument naming the table, line and problem.
  CsvTable(std::string_view text, std::string name);

  std::size_t rows() const { return cells_.size(); }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::string>& comments() const { return comments_; }
  const std::string& text(std::size_t row, std::string_view column) const;
  double number(std::size_t row, std::string_view column) const;
  std::vector<double> numbers(std::string_view column) const;

 private:
  std::size_t index(std::string_view column) const;
  std::string name_;
  std::vector<std::string> columns_;
  std::vector<std::string> comments_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<std::size_t> line_of_row_;
};

}  // namespace cropline::models
