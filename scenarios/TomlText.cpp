#include "scenarios/TomlText.hpp"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "scenarios/ScenarioError.hpp"

namespace cropline::scenarios {
namespace {

// A place in the text as toml++ tells it: lines from 1, columns in characters from 1.
struct TomlPlace {
  std::uint32_t line = 1, column = 1;
};

// Reads the text once, keeping its place.
class TomlCursor {
 public:
  explicit TomlCursor(std::string_view text) : text_(text) {}

  bool done() const { return at_ >= text_.size(); }
  char peek(std::size_t ahead = 0) const {
    return at_ + ahead < text_.size() ? text_[at_ + ahead] : '\0';
  }
  TomlPlace place() const { return place_; }
  void next() {
    const char c = text_[at_++];
    if (c == '\n') {
      ++place_.line;
      place_.column = 1;
    } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {
      ++place_.column;  // a UTF-8 continuation byte is part of the character before it
    }
  }
  // Past a comment, up to its line's end.
  void skip_comment() {
    while (!done() && peek() != '\n') next();
  }
  // Past a string (basic or literal, one line or several), from its opening quote. One that
  // does not end is toml++'s to report: this stops at its line's end, or the text's.
  void skip_string() {
    const char q = peek();
    if (peek(1) == q && peek(2) == q) {
      for (int i = 0; i < 3; ++i) next();
      while (!done()) {
        if (q == '"' && peek() == '\\') {
          next();
          if (!done()) next();
        } else if (peek() == q && peek(1) == q && peek(2) == q) {
          for (int i = 0; i < 3; ++i) next();
          // Up to two quotes of the content may stand right before the closing three.
          for (int i = 0; i < 2 && peek() == q; ++i) next();
          return;
        } else {
          next();
        }
      }
      return;
    }
    next();
    while (!done() && peek() != '\n') {
      const char c = peek();
      next();
      if (c == q) return;
      if (q == '"' && c == '\\' && !done() && peek() != '\n') next();
    }
  }

 private:
  std::string_view text_;
  std::size_t at_ = 0;
  TomlPlace place_;
};

// Where the first key or table header of more than `most` parts starts. It follows TOML's grammar
// only as far as telling keys from values: a key starts a line outside any value, follows '[' or
// '[[' there, and follows '{' or ',' in an inline table; strings and comments are skipped.
std::optional<TomlPlace> first_deep_key(std::string_view text, std::size_t most) {
  enum class Mode { line_start, key, value };
  TomlCursor in(text);
  Mode mode = Mode::line_start;
  std::vector<char> nest;  // '[' for each open array, '{' for each open inline table
  bool header = false, begun = false;
  std::size_t parts = 1;
  TomlPlace start;
  const auto key = [&](bool is_header) {
    mode = Mode::key;
    header = is_header;
    begun = false;
    parts = 1;
  };
  while (!in.done()) {
    const char c = in.peek();
    if (mode == Mode::line_start) {
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
        in.next();
      } else if (c == '#') {
        in.skip_comment();
      } else if (c == '[') {
        in.next();
        if (in.peek() == '[') in.next();
        key(true);
      } else {
        key(false);
      }
      continue;
    }
    if (mode == Mode::key) {
      if (c == '\n') {  // a key without its '=' or ']': toml++ reports it
        in.next();
        if (nest.empty()) mode = Mode::line_start;
        continue;
      }
      if (!begun && c != ' ' && c != '\t') {
        begun = true;
        start = in.place();
      }
      if (c == '"' || c == '\'') {
        in.skip_string();
      } else if (c == '.') {
        if (++parts > most) return start;
        in.next();
      } else if (c == '=') {
        in.next();
        mode = Mode::value;
      } else if (c == ']' && header) {
        in.next();
        if (in.peek() == ']') in.next();
        mode = Mode::value;   // what may follow on the line: a comment
      } else if (c == '}') {  // an empty inline table
        if (!nest.empty() && nest.back() == '{') nest.pop_back();
        in.next();
        mode = Mode::value;
      } else if (c == '#') {
        in.skip_comment();
      } else {
        in.next();
      }
      continue;
    }
    if (c == '"' || c == '\'') {
      in.skip_string();
      continue;
    }
    if (c == '#') {
      in.skip_comment();
      continue;
    }
    in.next();
    if (c == '[' || c == '{') {
      nest.push_back(c);
      if (c == '{') key(false);
    } else if ((c == ']' || c == '}') && !nest.empty()) {
      if (nest.back() == (c == ']' ? '[' : '{')) nest.pop_back();
    } else if (c == ',' && !nest.empty() && nest.back() == '{') {
      key(false);
    } else if (c == '\n' && nest.empty()) {
      mode = Mode::line_start;
    }
  }
  return std::nullopt;
}

}  // namespace

toml::table TomlText::parse(std::string_view text, const std::string& path) {
  if (const auto at = text.find('\0'); at != std::string_view::npos) {
    const std::string_view before = text.substr(0, at);
    const auto line =
        static_cast<std::uint32_t>(std::count(before.begin(), before.end(), '\n') + 1);
    const auto nl = before.rfind('\n');
    const auto col =
        static_cast<std::uint32_t>(at - (nl == std::string_view::npos ? 0 : nl + 1) + 1);
    throw ScenarioError({{path, line, col, "this is not a text file: it holds a NUL byte"}});
  }
  if (const auto deep = first_deep_key(text, kMaxKeyParts)) {
    throw ScenarioError(
        {{path, deep->line, deep->column,
          fmt::format("a key or table header of more than {} parts: cropline's files nest "
                      "tables a few deep",
                      kMaxKeyParts)}});
  }
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw ScenarioError({{path, e.source().begin.line, e.source().begin.column,
                          fmt::format("TOML syntax: {}", e.description())}});
  }
}

}  // namespace cropline::scenarios
