#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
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

#include "engine/InputError.hpp"
#include "reports/Export.hpp"
#include "reports/ResultStore.hpp"

namespace cropline::reports {
namespace {

namespace fs = std::filesystem;

// Sweeps run one after another into a fresh store of this process's own (each test runs in a
// process of its own, in parallel), removed at exit.
class Store {
 public:
  Store(const char* name, const std::vector<experiments::Sweep>& sweeps)
      : path_((fs::temp_directory_path() / fmt::format("cropline_{}_{}.db", name, ::getpid()))
                  .string()) {
    remove();
    ResultStore s(path_);
    for (const auto& sweep : sweeps) {
      s.begin_batch(sweep);
      experiments::BatchRunner(sweep, s, {1, {}, {}, {}}).run();
      s.finish_batch();
    }
  }
  ~Store() { remove(); }
  const std::string& path() const { return path_; }

 private:
  void remove() const {
    for (const char* ext : {"", "-wal", "-shm"}) fs::remove(path_ + ext);
  }
  std::string path_;
};

experiments::Sweep examples() {
  return experiments::Sweep::load_file(CROPLINE_SWEEPS_DIR "/examples.toml");
}

// The example sweep: 6 points, 4 replications.
const std::string& store() {
  static const Store s("export", {examples()});
  return s.path();
}

// The example sweep, then a batch of two repair times: one a point of the first batch (10 s),
// whose four runs it finds there, and one new (70 s), run twice.
const char* const kSecondSweep =
    "[sweep]\nname = 'second'\nseed = 11\nreplications = 2\n"
    "[[study]]\nname = 'repair time'\nbase = 'unreliable_machine.toml'\nparameter = [\n"
    "{path = 'component.press.breakdowns.time_to_repair.mean', values = ['10 s', '70 s']},\n"
    "{path = 'run.horizon', values = ['10000 s']}]\n";

const std::string& two_batches() {
  static const Store s("export_two",
                       {examples(), experiments::Sweep::load_string(kSecondSweep, "second.toml",
                                                                    CROPLINE_EXAMPLES_DIR)});
  return s.path();
}

std::string exported(Export::Table table, Export::Format format, const std::string& db = store(),
                     std::optional<std::int64_t> batch = {}) {
  std::string out;
  Export::write(
      db, table, format, [&](std::string_view text) { out += text; }, batch);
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

// Each machine of each point, its mean share of every state over the point's four runs: the
// five states of a machine fill its time.
TEST(Export, StatesAreEachMachinesMeanSharesOfAPoint) {
  const auto rows = nlohmann::json::parse(exported(Export::Table::states, Export::Format::json));
  std::map<std::string, std::map<std::string, double>> time;  // by point, by machine
  for (const auto& r : rows) {
    EXPECT_EQ(r["n"], 4);
    const double share = r["share"].get<double>();
    EXPECT_GE(share, 0.0);
    EXPECT_LE(share, 1.0);
    time[r["hash"].get<std::string>()][r["machine"].get<std::string>()] += share;
  }
  // Three points of the three-station line (feed and three stations), three of the
  // unreliable machine (feed and press).
  EXPECT_EQ(rows.size(), (3u * 4u + 3u * 2u) * 5u);
  ASSERT_EQ(time.size(), 6u);
  for (const auto& [point, machines] : time) {
    for (const auto& [machine, total] : machines) {
      // Ten significant digits for each of five shares.
      EXPECT_NEAR(total, 1.0, 5e-10) << point << " " << machine;
    }
  }
  const auto csv = lines(exported(Export::Table::states, Export::Format::csv));
  EXPECT_EQ(csv.front(), "study,hash,swept_values,machine,state,n,share");
  EXPECT_EQ(csv.size(), 1u + rows.size());
}

// A batch's points are those it ran, with every run of them, whichever batch made it.
TEST(Export, ABatchIsThePointsItRan) {
  const auto hashes = [](const nlohmann::json& rows) {
    std::map<std::string, std::size_t> runs;  // by point
    for (const auto& r : rows) ++runs[r["hash"].get<std::string>()];
    return runs;
  };
  const auto runs = [&](std::optional<std::int64_t> batch) {
    return hashes(nlohmann::json::parse(
        exported(Export::Table::runs, Export::Format::json, two_batches(), batch)));
  };
  const auto first = runs(1), second = runs(2), all = runs(std::nullopt);
  ASSERT_EQ(first.size(), 6u);
  ASSERT_EQ(second.size(), 2u);
  EXPECT_EQ(all.size(), 7u);
  std::size_t shared = 0;
  for (const auto& [hash, rows] : second) {
    EXPECT_EQ(rows, all.at(hash));
    if (first.count(hash)) {
      ++shared;
      EXPECT_EQ(rows, first.at(hash));
    }
  }
  EXPECT_EQ(shared, 1u);
  // Of the new point, two runs; of the shared one, the first batch's four.
  std::vector<std::size_t> sizes;
  for (const auto& [hash, rows] : second) sizes.push_back(rows);
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes[1], 2 * sizes[0]);
  const auto wide =
      lines(exported(Export::Table::wide, Export::Format::csv, two_batches(), std::int64_t{2}));
  EXPECT_EQ(wide.size(), 1u + 2u);
  try {
    exported(Export::Table::points, Export::Format::csv, two_batches(), std::int64_t{3});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), two_batches() + " has no batch 3");
  }
}

}  // namespace
}  // namespace cropline::reports
