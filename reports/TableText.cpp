#include "reports/TableText.hpp"

#include <cmath>
#include <ostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/IoError.hpp"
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
    text_ += '[';
    return;
  }
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (c) text_ += ',';
    text_ += names[c];
  }
  text_ += '\n';
}

void TableText::row(const ResultStore::Row& values) {
  const std::size_t n = columns_.size();
  if (format_ == Export::Format::csv) {
    for (std::size_t c = 0; c < n; ++c) {
      const nlohmann::json& v = values[c];
      if (c) text_ += ',';
      if (v.is_string()) {
        text_ += CsvWriter::text(v.get<std::string>());
      } else if (v.is_number_float()) {
        text_ += rounded(v.get<double>()).dump();
      } else if (!v.is_null()) {
        text_ += v.dump();
      }
    }
    text_ += '\n';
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
    text_ += any_row_ ? ",\n  " : "\n  ";
    for (const char ch : j.dump(2)) {
      text_ += ch;
      if (ch == '\n') text_ += "  ";
    }
  }
  any_row_ = true;
  drain(false);
}

void TableText::finish() {
  if (format_ == Export::Format::json) text_ += any_row_ ? "\n]\n" : "]\n";
  drain(true);
}

void TableText::drain(bool last) {
  if (text_.size() < kBlock && !last) return;
  out_.write(text_.data(), static_cast<std::streamsize>(text_.size()));
  if (!out_)
    throw IoError(
        "cannot write the exported table: the output took only part of it (a full disk?)");
  text_.clear();
}

}  // namespace cropline::reports
