#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/BatchRunner.hpp"
#include "experiments/Sweep.hpp"
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "reports/Export.hpp"
#include "reports/ResultStore.hpp"

namespace cropline::reports {
namespace {

namespace fs = std::filesystem;

// The example sweep (6 points, 4 replications) in a fresh store of this process's own (each
// test runs in a process of its own, in parallel), removed at exit.
class Store {
 public:
  Store()
      : path_((fs::temp_directory_path() / fmt::format("cropline_export_{}.db", ::getpid()))
                  .string()) {
    remove();
    const auto sweep = experiments::Sweep::load_file(CROPLINE_SWEEPS_DIR "/examples.toml");
    ResultStore s(path_);
    s.begin_batch(sweep);
    experiments::BatchRunner(sweep, s, {1, {}, {}, {}}).run();
    s.finish_batch();
  }
  ~Store() { remove(); }
  const std::string& path() const { return path_; }

 private:
  void remove() const {
    for (const char* ext : {"", "-wal", "-shm"}) fs::remove(path_ + ext);
  }
  std::string path_;
};

const std::string& store() {
  static const Store s;
  return s.path();
}

std::string exported(Export::Table table, Export::Format format) {
  std::string out;
  Export::write(store(), table, format, [&](std::string_view text) { out += text; });
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Export, WideHasOneRowPerPointWithSweptValuesAndIntervalsAsColumns) {
  const auto rows = lines(exported(Export::Table::wide, Export::Format::csv));
  ASSERT_EQ(rows.size(), 1u + 6u);
  // Points by study name, as the store orders them; each parameter where it first appears.
  EXPECT_EQ(rows[0].substr(0, 92),
            "study,hash,component.press.breakdowns.time_to_repair.mean,run.horizon,"
            "component.b1.capacity,");
  EXPECT_NE(rows[0].find(",throughput_per_h.mean,throughput_per_h.low,throughput_per_h.high"),
            std::string::npos);
  EXPECT_EQ(rows[1].substr(0, 12), "repair time,");
  EXPECT_EQ(rows[6].substr(0, 22), "three-station buffers,");
}

TEST(Export, WideAgreesWithTheLongTable) {
  const auto wide = nlohmann::json::parse(exported(Export::Table::wide, Export::Format::json));
  const auto long_rows =
      nlohmann::json::parse(exported(Export::Table::points, Export::Format::json));
  ASSERT_EQ(wide.size(), 6u);
  std::size_t checked = 0;
  for (const auto& r : long_rows) {
    for (const auto& w : wide) {
      if (w["hash"] != r["hash"]) continue;
      const std::string k = r["name"].get<std::string>();
      EXPECT_EQ(w[k + ".mean"], r["mean"]) << k;
      EXPECT_EQ(w[k + ".low"], r["ci_low"]) << k;
      EXPECT_EQ(w[k + ".high"], r["ci_high"]) << k;
      ++checked;
    }
  }
  EXPECT_EQ(checked, long_rows.size());
}

// No number carries more than ten significant digits (no 1602.9000000000003).
TEST(Export, NumbersCarryTenSignificantDigitsAtMost) {
  const std::string csv = exported(Export::Table::points, Export::Format::csv);
  const std::regex number(R"([-+]?(\d+)\.(\d+))");
  std::size_t seen = 0;
  for (auto it = std::sregex_iterator(csv.begin(), csv.end(), number); it != std::sregex_iterator();
       ++it) {
    std::string digits = (*it)[1].str() + (*it)[2].str();
    digits.erase(0, digits.find_first_not_of('0'));
    EXPECT_LE(digits.size(), 10u) << it->str();
    ++seen;
  }
  EXPECT_GT(seen, 100u);
}

}  // namespace
}  // namespace cropline::reports
