#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "reports/OutputFile.hpp"

namespace cropline::reports {

// Text handed on to a writer a block at a time, so that a long output (an exported table, a
// run's trace) is never whole in memory, nor written a row at a time.
class BlockWriter {
 public:
  static constexpr std::size_t kBlock = std::size_t{1} << 20;  // bytes gathered per write

  explicit BlockWriter(OutputFile::Writer put) : put_(std::move(put)) {}

  void add(std::string_view text) {
    text_ += text;
    if (text_.size() >= kBlock) flush();
  }
  // Hands on what has gathered.
  void flush() {
    if (text_.empty()) return;
    put_(text_);
    text_.clear();
  }

 private:
  OutputFile::Writer put_;
  std::string text_;
};

}  // namespace cropline::reports
