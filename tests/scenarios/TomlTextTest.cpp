#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "scenarios/ScenarioError.hpp"
#include "scenarios/TomlText.hpp"

namespace cropline::scenarios {
namespace {

// The message a text is refused with; "parsed" if it parses.
std::string refusal(const std::string& text) {
  try {
    (void)TomlText::parse(text, "f.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "parsed";
}

std::string parts(std::size_t n, const char* part = "a") {
  std::string key = part;
  for (std::size_t i = 1; i < n; ++i) key += fmt::format(".{}", part);
  return key;
}

const std::string kTooDeep =
    "error: a key or table header of more than 64 parts: cropline's files nest tables a few deep";

TEST(TomlText, AKeyOfTooManyPartsIsRefusedAtItsStart) {
  EXPECT_EQ(refusal(parts(64) + " = 1\n"), "parsed");
  EXPECT_EQ(refusal(parts(65) + " = 1\n"), "f.toml:1:1: " + kTooDeep);
  EXPECT_EQ(refusal("x = 1\n  " + parts(65, "b") + " = 1\n"), "f.toml:2:3: " + kTooDeep);
  // Spaces around the dots are allowed, and count the same.
  EXPECT_EQ(refusal(parts(65, "a ") + "= 1\n"), "f.toml:1:1: " + kTooDeep);
  // A table header, and a table of an array.
  EXPECT_EQ(refusal("[" + parts(64) + "]\n"), "parsed");
  EXPECT_EQ(refusal("[" + parts(65) + "]\n"), "f.toml:1:2: " + kTooDeep);
  EXPECT_EQ(refusal("[[" + parts(65) + "]]\n"), "f.toml:1:3: " + kTooDeep);
  // In an inline table, first or after a comma, and one in an array.
  EXPECT_EQ(refusal("x = { " + parts(65) + " = 1 }\n"), "f.toml:1:7: " + kTooDeep);
  EXPECT_EQ(refusal("x = [{ y = 2, " + parts(65) + " = 1 }]\n"), "f.toml:1:15: " + kTooDeep);
  // Columns count characters, as toml++'s do: "é" is two bytes.
  EXPECT_EQ(refusal("x = { \"é\" = 1, " + parts(65) + " = 1 }\n"), "f.toml:1:16: " + kTooDeep);
}

TEST(TomlText, DotsInValuesStringsAndCommentsAreNoKeys) {
  const std::string many = parts(100);
  EXPECT_EQ(refusal("x = \"" + many + "\"\n"), "parsed");
  EXPECT_EQ(refusal("x = '" + many + "'\n"), "parsed");
  EXPECT_EQ(refusal("\"" + many + "\" = 1\n"), "parsed");
  EXPECT_EQ(refusal("x = \"\"\"\n" + many + "\n\"\"\"\n"), "parsed");
  EXPECT_EQ(refusal("x = '''\n" + many + " = 1\n'''\n"), "parsed");
  EXPECT_EQ(refusal("x = \"\\\"" + many + "\"\n"), "parsed");  // an escaped quote
  EXPECT_EQ(refusal("# " + many + " = 1\nx = 1 # " + many + "\n"), "parsed");
  // A float array over several lines, and a date.
  std::string floats = "x = [\n";
  for (int i = 0; i < 100; ++i) floats += fmt::format("  {}.5,\n", i);
  EXPECT_EQ(refusal(floats + "]\nd = 1979-05-27T07:32:00.999\n"), "parsed");
  // A string that ends in quotes of its own, then a key.
  EXPECT_EQ(refusal("x = \"\"\"a\"\"\"\"\"\n" + parts(65) + " = 1\n"), "f.toml:2:1: " + kTooDeep);
}

TEST(TomlText, ANulByteAndASyntaxErrorAreToldWhereTheyAre) {
  EXPECT_EQ(refusal(std::string("x = 1\ny = \"a\0b\"\n", 14)),
            "f.toml:2:7: error: this is not a text file: it holds a NUL byte");
  EXPECT_EQ(refusal("x = \n"),
            "f.toml:1:5: error: TOML syntax: Error while parsing key-value pair: "
            "expected value, saw '\\n'");
}

// The key that overflowed the parser's stack: 1 MiB of it is refused in linear time.
TEST(TomlText, AMegabyteOfOneKeyIsRefused) {
  std::string key;
  while (key.size() < (1u << 20) - 8) key += "a.";
  EXPECT_EQ(refusal(key + "b = 1\n"), "f.toml:1:1: " + kTooDeep);
  EXPECT_EQ(refusal("[" + key + "b]\n"), "f.toml:1:2: " + kTooDeep);
}

}  // namespace
}  // namespace cropline::scenarios
