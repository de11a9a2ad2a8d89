#include "reports/TableText.hpp"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "reports/CsvWriter.hpp"

namespace cropline::reports {

namespace {

// Ten significant digits, as JSON: the shortest text for what the value carries.
nlohmann::json rounded(double x) {
  if (!std::isfinite(x)) return nullptr;
  return nlohmann::json::parse(fmt::format("{:.10g}", x));
}

}  // namespace

void TableText::columns(const ResultStore::Columns& names) {
  columns_ = names;
  if (format_ == Export::Format::json) {
    out_.add("[");
    return;
  }
  line_.clear();
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (c) line_ += ',';
    line_ += names[c];
  }
  line_ += '\n';
  out_.add(line_);
}

void TableText::row(const ResultStore::Row& values) {
  const std::size_t n = columns_.size();
  line_.clear();
  if (format_ == Export::Format::csv) {
    for (std::size_t c = 0; c < n; ++c) {
      const nlohmann::json& v = values[c];
      if (c) line_ += ',';
      if (v.is_string()) {
        line_ += CsvWriter::text(v.get<std::string>());
      } else if (v.is_number_float()) {
        line_ += rounded(v.get<double>()).dump();
      } else if (!v.is_null()) {
        line_ += v.dump();
      }
    }
    line_ += '\n';
  } else {
    nlohmann::json j = nlohmann::json::object();
    for (std::size_t c = 0; c < n; ++c) {
      const nlohmann::json& v = values[c];
      j[columns_[c]] = columns_[c] == "swept_values" ? nlohmann::json::parse(v.get<std::string>())
                       : v.is_number_float()         ? rounded(v.get<double>())
                                                     : v;
    }
    // The object as an element of the array: one level further in. Strings hold no raw line
    // break (JSON escapes it), so every one of them starts a line of the object.
    line_ += any_row_ ? ",\n  " : "\n  ";
    for (const char ch : j.dump(2)) {
      line_ += ch;
      if (ch == '\n') line_ += "  ";
    }
  }
  any_row_ = true;
  out_.add(line_);
}

void TableText::finish() {
  if (format_ == Export::Format::json) out_.add(any_row_ ? "\n]\n" : "]\n");
  out_.flush();
}

}  // namespace cropline::reports
