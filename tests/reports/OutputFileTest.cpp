#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "engine/InputError.hpp"
#include "reports/OutputFile.hpp"

namespace cropline::reports {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A folder of the test's own, empty.
fs::path empty_folder(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(OutputFile, WritesWholeAndLeavesNoTemporaryFile) {
  const fs::path dir = empty_folder("cropline_output_file");
  const fs::path out = dir / "report.html";
  OutputFile::write(out.string(), "first", {});
  OutputFile::write(out.string(), "second", {});
  EXPECT_EQ(read(out), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(OutputFile, RefusesItsInputsStoresAndFolders) {
  const fs::path dir = empty_folder("cropline_output_refusals");
  const fs::path in = dir / "in.toml";
  std::ofstream(in) << "[scenario]\n";
  // The same file by another name is the same file.
  const fs::path alias = dir / "alias.toml";
  fs::create_hard_link(in, alias);
  try {
    OutputFile::write(alias.string(), "x", {in.string()});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              alias.string() + " is also an input of this command: refusing to write over it");
  }
  EXPECT_EQ(read(in), "[scenario]\n");
  const fs::path store = dir / "results.db";
  std::ofstream(store, std::ios::binary) << std::string("SQLite format 3\0 and pages", 26);
  EXPECT_THROW(OutputFile::write(store.string(), "x", {}), InputError);
  EXPECT_THROW(OutputFile::write(dir.string(), "x", {}), InputError);
  EXPECT_THROW(OutputFile::write("", "x", {}), InputError);
}

// A store's log, its index and its journal are the store too, whether they are there or not;
// the same names beside a file that is no store are plain outputs.
TEST(OutputFile, RefusesTheFilesOfAStore) {
  const fs::path dir = empty_folder("cropline_output_store_files");
  const fs::path store = dir / "results.db";
  std::ofstream(store, std::ios::binary) << std::string("SQLite format 3\0 and pages", 26);
  std::ofstream(dir / "results.db-wal") << "log";
  for (const char* suffix : {"-wal", "-shm", "-journal"}) {
    const std::string path = store.string() + suffix;
    try {
      OutputFile::write(path, "x", {});
      FAIL() << path;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), path + " is a file of the SQLite database " +
                                           store.string() +
                                           " (a results store?): refusing to write it");
    }
  }
  EXPECT_EQ(read(dir / "results.db-wal"), "log");
  std::ofstream(dir / "notes.txt") << "plain";
  OutputFile::write((dir / "notes.txt-wal").string(), "x", {});
  EXPECT_EQ(read(dir / "notes.txt-wal"), "x");
  OutputFile::write((dir / "gone.db-shm").string(), "y", {});
  EXPECT_EQ(read(dir / "gone.db-shm"), "y");
}

TEST(OutputFile, RefusesAFileInAFolderThatIsNotThere) {
  const fs::path dir = empty_folder("cropline_output_no_folder");
  const fs::path missing = dir / "missing" / "chart.svg";
  try {
    OutputFile::check(missing.string(), {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + missing.string() + ": " +
                                         (dir / "missing").string() + " does not exist");
  }
  const fs::path file = dir / "file.toml";
  std::ofstream(file) << "x";
  const fs::path under_a_file = file / "chart.svg";
  try {
    OutputFile::write(under_a_file.string(), "x", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write " + under_a_file.string() + ": " + file.string() + " is not a folder");
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(OutputFile, RefusesAPipeOrADeviceWithoutOpeningIt) {
  // Reading a pipe's first bytes, to see whether it is a store, waited for a writer forever.
  const fs::path dir = empty_folder("cropline_output_pipe");
  const fs::path pipe = dir / "pipe";
  ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
  try {
    OutputFile::write(pipe.string(), "x", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              pipe.string() + " is not a regular file (a device or a pipe?)");
  }
  EXPECT_TRUE(fs::is_fifo(pipe));
  EXPECT_THROW(OutputFile::check("/dev/null", {}), InputError);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cropline::reports
