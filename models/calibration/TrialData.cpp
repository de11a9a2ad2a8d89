#include "models/calibration/TrialData.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "models/calibration/CsvTable.hpp"
#include "models/calibration/EmbeddedData.hpp"
#include "models/calibration/TrialSchema.hpp"

namespace cropline::models {

void TrialData::replace(std::string table, std::string source, std::string text) {
  if (!TrialSchema::replaceable(table)) {
    throw std::invalid_argument(fmt::format("table '{}' cannot be replaced", table));
  }
  TrialSchema::check(table, CsvTable(text, source));
  for (Table& t : replaced_) {
    if (t.name == table) {
      t = {std::move(table), std::move(source), std::move(text)};
      return;
    }
  }
  replaced_.push_back({std::move(table), std::move(source), std::move(text)});
}

std::string_view TrialData::text(std::string_view table) const {
  for (const Table& t : replaced_) {
    if (t.name == table) return t.text;
  }
  return EmbeddedData::file(std::string(table) + ".csv");
}

bool TrialData::replaces(std::string_view table) const {
  for (const Table& t : replaced_) {
    if (t.name == table) return true;
  }
  return false;
}

bool TrialData::replaces_any(std::string_view prefix) const {
  for (const Table& t : replaced_) {
    if (std::string_view(t.name).starts_with(prefix)) return true;
  }
  return false;
}

std::string TrialData::fingerprint() const {
  std::string out;
  for (const Table& t : replaced_) out += fmt::format("[{}]\n{}\n", t.name, t.text);
  return out;
}

}  // namespace cropline::models
