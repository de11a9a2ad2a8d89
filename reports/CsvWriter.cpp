#include "reports/CsvWriter.hpp"

#include <nlohmann/json.hpp>

namespace cropline::reports {

std::string CsvWriter::text(std::string_view field) {
  std::string s;
  if (!field.empty() &&
      std::string_view("=+-@\t\r").find(field.front()) != std::string_view::npos) {
    s += '\'';
  }
  s += field;
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string CsvWriter::number(double value) {
  return nlohmann::json(value).dump();
}

}  // namespace cropline::reports
