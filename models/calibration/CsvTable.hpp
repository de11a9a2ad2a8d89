#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace cropline::models {

// A small comma-separated table as the data files hold them: '#' lines are comments (the
// source and notes), the first other line names the columns. Fields are not quoted.
class CsvTable {
 public:
  // Throws CsvError at the line and column of the problem.
  CsvTable(std::string_view text, std::string name);

  std::size_t rows() const { return cells_.size(); }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::string>& comments() const { return comments_; }
  const std::string& text(std::size_t row, std::string_view column) const;
  double number(std::size_t row, std::string_view column) const;
  std::vector<double> numbers(std::string_view column) const;
  // Where a row, and a field of it, are in the text (from 1).
  std::size_t line_of(std::size_t row) const { return line_of_row_.at(row); }
  std::size_t column_of(std::size_t row, std::string_view column) const;
  std::size_t header_line() const { return header_line_; }
  std::size_t header_column(std::size_t index) const { return header_columns_.at(index); }

 private:
  std::size_t index(std::string_view column) const;
  std::string name_;
  std::vector<std::string> columns_;
  std::vector<std::string> comments_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<std::size_t> line_of_row_;
  std::vector<std::vector<std::size_t>> column_of_field_;
  std::size_t header_line_ = 0;
  std::vector<std::size_t> header_columns_;
};

}  // namespace cropline::models
