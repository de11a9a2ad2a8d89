#pragma once

#include <string>
#include <string_view>

namespace cropline::reports {

// The one CSV writer of every export (points, runs, traces): fields quoted as RFC 4180 says
// (a comma, a quote, a CR or an LF inside a field), and text that a spreadsheet would run as a
// formula (starting with =, +, -, @, a tab or a CR) made inert with a leading apostrophe.
// Numbers are written as the shortest text that reads back exactly.
class CsvWriter {
 public:
  static std::string text(std::string_view field);
  static std::string number(double value);
};

}  // namespace cropline::reports
