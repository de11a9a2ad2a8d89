#include "scenarios/InputFile.hpp"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "scenarios/ScenarioError.hpp"

namespace cropline::scenarios {

std::string InputFile::read(const std::string& path) {
  namespace fs = std::filesystem;
  auto refuse = [&](std::string why) { throw ScenarioError({Diagnostic{path, 1, 1, why}}); };
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) refuse("cannot open the file");
  if (fs::is_directory(st)) refuse("this is a folder, not a file");
  if (!fs::is_regular_file(st)) refuse("this is not a regular file (a device or a pipe?)");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxBytes) {
    refuse(fmt::format("the file has {} bytes; cropline reads files of at most {} (1 MiB)", size,
                       kMaxBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) refuse("cannot open the file");
  std::string text;
  text.resize(kMaxBytes + 1);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxBytes) refuse("the file grew past 1 MiB while it was read");
  return text;
}

}  // namespace cropline::scenarios
