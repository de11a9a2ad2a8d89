#pragma once

#include <cstddef>
#include <string>

namespace cropline::scenarios {

// Reads a scenario or sweep file whole, refusing (as a ScenarioError at the file) what is not
// one: a missing file, a folder, a device or pipe, and anything larger than kMaxBytes.
class InputFile {
 public:
  static constexpr std::size_t kMaxBytes = 1 << 20;  // 1 MiB: a large line is about 50 kB
  static std::string read(const std::string& path);
};

}  // namespace cropline::scenarios
