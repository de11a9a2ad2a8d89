#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace cropline::models {

// A problem in a table at a place: its line and column (both from 1), so that a file the user
// gave can be reported at file:line:column. what() holds the message alone.
class CsvError : public std::invalid_argument {
 public:
  CsvError(std::size_t line, std::size_t column, const std::string& message)
      : std::invalid_argument(message), line_(line), column_(column) {}
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }

 private:
  std::size_t line_, column_;
};

}  // namespace cropline::models
