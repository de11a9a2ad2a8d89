#include <algorithm>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/IoError.hpp"
#include "reports/TableText.hpp"

namespace cropline::reports {
namespace {

// Keeps what it is given, write by write, up to `capacity` bytes; refuses the rest.
class WriteLog : public std::streambuf {
 public:
  explicit WriteLog(std::size_t capacity = std::string::npos) : capacity_(capacity) {}
  std::vector<std::size_t> writes;
  std::string text;

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    const std::size_t room = capacity_ - text.size();
    const std::size_t taken = std::min(room, static_cast<std::size_t>(n));
    writes.push_back(static_cast<std::size_t>(n));
    text.append(s, taken);
    return static_cast<std::streamsize>(taken);
  }

 private:
  std::size_t capacity_;
};

std::string table(Export::Format format, const ResultStore::Columns& columns,
                  const std::vector<ResultStore::Row>& rows) {
  std::ostringstream out;
  TableText text(format, out);
  text.columns(columns);
  for (const auto& r : rows) text.row(r);
  text.finish();
  return out.str();
}

const ResultStore::Columns kColumns = {"study", "swept_values", "n", "mean"};
const std::vector<ResultStore::Row> kRows = {
    {"a, \"quoted\"", R"({"run.horizon":"8 h"})", 12, 1602.9000000000003},
    {"=formula", "{}", nullptr, 0.1 + 0.2},
};

TEST(TableText, CsvQuotesTextAndRoundsReals) {
  EXPECT_EQ(table(Export::Format::csv, kColumns, kRows),
            "study,swept_values,n,mean\n"
            "\"a, \"\"quoted\"\"\",\"{\"\"run.horizon\"\":\"\"8 h\"\"}\",12,1602.9\n"
            "'=formula,{},,0.3\n");
}

// The array is written an object at a time, and reads as nlohmann::json would have written it
// whole.
TEST(TableText, JsonIsWhatTheWholeArrayWouldDumpAs) {
  const std::string text = table(Export::Format::json, kColumns, kRows);
  EXPECT_EQ(text, nlohmann::json::parse(text).dump(2) + "\n");
  EXPECT_EQ(text,
            "[\n"
            "  {\n"
            "    \"mean\": 1602.9,\n"
            "    \"n\": 12,\n"
            "    \"study\": \"a, \\\"quoted\\\"\",\n"
            "    \"swept_values\": {\n"
            "      \"run.horizon\": \"8 h\"\n"
            "    }\n"
            "  },\n"
            "  {\n"
            "    \"mean\": 0.3,\n"
            "    \"n\": null,\n"
            "    \"study\": \"=formula\",\n"
            "    \"swept_values\": {}\n"
            "  }\n"
            "]\n");
}

TEST(TableText, AnEmptyTableIsItsHeader) {
  EXPECT_EQ(table(Export::Format::csv, kColumns, {}), "study,swept_values,n,mean\n");
  EXPECT_EQ(table(Export::Format::json, kColumns, {}), "[]\n");
}

// However long the table, the text is held a block at a time.
TEST(TableText, WritesInBlocksAsTheRowsCome) {
  WriteLog log;
  std::ostream out(&log);
  TableText text(Export::Format::csv, out);
  text.columns({"text"});
  const ResultStore::Row row = {std::string(1000, 'x')};
  const std::size_t rows = 3 * TableText::kBlock / 1001 + 10;
  for (std::size_t i = 0; i < rows; ++i) text.row(row);
  EXPECT_EQ(log.writes.size(), 3u);  // before finishing: three full blocks
  text.finish();
  ASSERT_EQ(log.writes.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GE(log.writes[i], TableText::kBlock);
    EXPECT_LT(log.writes[i], TableText::kBlock + 1001);
  }
  EXPECT_EQ(log.text.size(), 5 + rows * 1001);
}

TEST(TableText, AnOutputThatTakesOnlyPartIsAnIoError) {
  WriteLog log(100);
  std::ostream out(&log);
  TableText text(Export::Format::csv, out);
  text.columns({"text"});
  text.row({std::string(200, 'x')});
  try {
    text.finish();
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(),
                 "cannot write the exported table: the output took only part of it (a full "
                 "disk?)");
  }
}

}  // namespace
}  // namespace cropline::reports
