#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reports/TableText.hpp"

namespace cropline::reports {
namespace {

std::string table(Export::Format format, const ResultStore::Columns& columns,
                  const std::vector<ResultStore::Row>& rows) {
  std::string out;
  TableText text(format, [&](std::string_view piece) { out += piece; });
  text.columns(columns);
  for (const auto& r : rows) text.row(r);
  text.finish();
  return out;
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

// However long the table, its text is held a block at a time.
TEST(TableText, HandsOnItsTextInBlocksAsTheRowsCome) {
  std::vector<std::size_t> writes;
  std::size_t total = 0;
  TableText text(Export::Format::csv, [&](std::string_view piece) {
    writes.push_back(piece.size());
    total += piece.size();
  });
  text.columns({"text"});
  const ResultStore::Row row = {std::string(1000, 'x')};
  const std::size_t rows = 3 * BlockWriter::kBlock / 1001 + 10;
  for (std::size_t i = 0; i < rows; ++i) text.row(row);
  EXPECT_EQ(writes.size(), 3u);  // before finishing: three full blocks
  text.finish();
  ASSERT_EQ(writes.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GE(writes[i], BlockWriter::kBlock);
    EXPECT_LT(writes[i], BlockWriter::kBlock + 1001);
  }
  EXPECT_EQ(total, 5 + rows * 1001);
}

}  // namespace
}  // namespace cropline::reports
