#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reports/CsvWriter.hpp"
#include "reports/Markup.hpp"

namespace cropline::reports {
namespace {

TEST(CsvWriter, QuotesByRfc4180) {
  EXPECT_EQ(CsvWriter::text("plain"), "plain");
  EXPECT_EQ(CsvWriter::text("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvWriter::text("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvWriter::text("line\rsplit"), "\"line\rsplit\"");
  EXPECT_EQ(CsvWriter::text("line\nsplit"), "\"line\nsplit\"");
}

TEST(CsvWriter, FormulasAreInert) {
  EXPECT_EQ(CsvWriter::text("=cmd|' /C calc'!A0"), "'=cmd|' /C calc'!A0");
  EXPECT_EQ(CsvWriter::text("+1"), "'+1");
  EXPECT_EQ(CsvWriter::text("-1+1"), "'-1+1");
  EXPECT_EQ(CsvWriter::text("@SUM(A1)"), "'@SUM(A1)");
  EXPECT_EQ(CsvWriter::text("=a,b"), "\"'=a,b\"");
  // Numbers are numbers: a negative value keeps its sign.
  EXPECT_EQ(CsvWriter::number(-0.25), "-0.25");
  EXPECT_EQ(CsvWriter::number(1602.9000000000003), "1602.9000000000003");
}

TEST(Markup, EmbeddedJsonCannotLeaveItsScript) {
  const nlohmann::json j = {{"name", "</script><!--<script>&\u2028"}};
  const std::string s = script_json(j);
  EXPECT_EQ(s.find('<'), std::string::npos);
  EXPECT_EQ(s.find('>'), std::string::npos);
  EXPECT_EQ(s.find('&'), std::string::npos);
  EXPECT_EQ(s.find("\u2028"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(s), j);  // and it reads back the same
}

TEST(Markup, ControlCharactersNeverReachMarkup) {
  EXPECT_EQ(escape_markup("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&#39;");
  EXPECT_EQ(escape_markup(std::string("bell\a\x1b")), "bell\xEF\xBF\xBD\xEF\xBF\xBD");
  EXPECT_EQ(escape_markup("tab\tok"), "tab\tok");
}

}  // namespace
}  // namespace cropline::reports
