// A mutation fuzzer for the scenario loader and the sweep parser, with the property that
// whatever validates also runs: every shipped scenario and sweep is mutated (bytes flipped,
// lines dropped or doubled, values replaced by hostile ones, quantities' numbers made extreme
// in their own units), loaded, and when it loads, run
// for one short replication. Bad input must come back as an InputError; anything else thrown,
// a crash (the sanitizers abort) or an input that takes too long is a failure, written to
// fuzz-failure.toml for the regression corpus.
//
// Usage: scenario_fuzz SECONDS SEED FILE...   (exit 0 when nothing failed)

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/Sweep.hpp"
#include <unistd.h>

#include "engine/InputError.hpp"
#include "engine/RandomStream.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "tests/scenarios/HostileInput.hpp"

namespace {

using namespace cropline;

// The input under test, kept where the alarm handler can write it out.
std::string g_current;

void write_failure(const char* why) {
  std::ofstream out("fuzz-failure.toml", std::ios::binary);
  out << "# " << why << "\n" << g_current;
}

extern "C" void on_alarm(int) {
  write_failure("took longer than the time limit");
  const char msg[] = "FAIL: an input took longer than the time limit (fuzz-failure.toml)\n";
  (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
  ::_exit(3);
}

const std::vector<std::string> kHostile = {
    "\"nan s\"",
    "\"inf s\"",
    "\"-inf m\"",
    "\"1e300 m/s\"",
    "\"1e-300 s\"",
    "\"4e-10 s\"",
    "\"0 s\"",
    "\"-1 s\"",
    "\"1e12 h\"",
    "\"1e9 h\"",
    "\"0x10 s\"",
    "\"1e308 deg/s\"",
    "4294967297",
    "9223372036854775807",
    "-9223372036854775807",
    "0",
    "-1",
    "1e12",
    "nan",
    "inf",
    "\"\"",
    "\"\\u001b[31mred\"",
    "\"a\\nb\"",
    "[]",
    "{}",
    "[1, 2]",
    "true",
    "{ distribution = \"uniform\", min = \"135 mm\", max = \"300 mm\" }",
    "{ distribution = \"exponential\", mean = \"1e-300 s\" }",
    "{ from = \"nan s\", to = \"10 s\", step = \"1 s\" }",
    "{ from = \"1 s\", to = \"inf s\", step = \"1 s\" }",
    "{ from = \"1 s\", to = \"10 s\", step = \"1e-20 s\" }",
    "\"run\"",
    "\"component\"",
    "\"unbounded\"",
    "\"calibrated\"",
    "\"<!--<script>\""};

std::string mutate(std::string text, engine::RandomStream& rng) {
  auto pick = [&](std::size_t n) {
    return static_cast<std::size_t>(rng.uniform01() * static_cast<double>(n)) % n;
  };
  const std::size_t rounds = 1 + pick(3);
  for (std::size_t k = 0; k < rounds && !text.empty(); ++k) {
    switch (pick(7)) {
      case 0: {  // a value replaced by a hostile one
        std::size_t at = text.find(" = ", pick(text.size()));
        if (at == std::string::npos) at = text.find(" = ");
        if (at == std::string::npos) break;
        const std::size_t end = text.find('\n', at);
        text.replace(at + 3, (end == std::string::npos ? text.size() : end) - at - 3,
                     kHostile[pick(kHostile.size())]);
        break;
      }
      case 1:  // a byte flipped
        text[pick(text.size())] = static_cast<char>(pick(256));
        break;
      case 2: {  // a line dropped
        const std::size_t at = text.find('\n', pick(text.size()));
        const std::size_t end =
            at == std::string::npos ? std::string::npos : text.find('\n', at + 1);
        if (at != std::string::npos && end != std::string::npos) text.erase(at, end - at);
        break;
      }
      case 3: {  // a line doubled
        const std::size_t at = text.find('\n', pick(text.size()));
        const std::size_t end =
            at == std::string::npos ? std::string::npos : text.find('\n', at + 1);
        if (at != std::string::npos && end != std::string::npos) {
          text.insert(end, text.substr(at, end - at));
        }
        break;
      }
      case 5: {  // a quantity's number made extreme, its unit kept
        auto q = testing::quantity_at(text, pick(text.size()));
        if (!q) q = testing::quantity_at(text, 0);
        if (!q) break;
        text.replace(q->at, q->length,
                     testing::kExtremeNumbers[pick(testing::kExtremeNumbers.size())]);
        break;
      }
      case 4: {  // a very long name
        const std::size_t at = text.find("name = \"");
        if (at != std::string::npos) text.insert(at + 8, std::string(20000 + pick(20000), 'x'));
        break;
      }
      default:  // a byte inserted
        text.insert(text.begin() + static_cast<std::ptrdiff_t>(pick(text.size())),
                    static_cast<char>(pick(128)));
        break;
    }
  }
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: scenario_fuzz SECONDS SEED FILE...\n");
    return 2;
  }
  const double seconds = std::atof(argv[1]);
  engine::RandomStream rng(std::strtoull(argv[2], nullptr, 10), 0, "fuzz");
  struct Seed {
    std::string path, text;
  };
  std::vector<Seed> corpus;
  for (int i = 3; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    corpus.push_back({argv[i], s.str()});
  }
  std::signal(SIGALRM, on_alarm);
  const auto start = std::chrono::steady_clock::now();
  std::size_t inputs = 0, loaded = 0, ran = 0;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
         seconds) {
    const Seed& seed =
        corpus[static_cast<std::size_t>(rng.uniform01() * static_cast<double>(corpus.size()))];
    g_current = mutate(seed.text, rng);
    ++inputs;
    ::alarm(20);
    try {
      const std::string dir = std::filesystem::path(seed.path).parent_path().string();
      if (g_current.find("[sweep]") != std::string::npos) {
        (void)experiments::Sweep::load_string(g_current, "fuzz.toml", dir);
        ++loaded;
      } else {
        const scenarios::Scenario s =
            scenarios::ScenarioLoader::load_string(g_current, "fuzz.toml");
        ++loaded;
        testing::run_briefly(s);
        ++ran;
      }
    } catch (const InputError&) {
      // Bad input, said so: what must happen.
    } catch (const std::exception& e) {
      write_failure(e.what());
      std::fprintf(stderr, "FAIL: not an input error: %s (fuzz-failure.toml)\n", e.what());
      return 1;
    }
    ::alarm(0);
  }
  std::printf("PASS: %zu inputs, %zu loaded, %zu ran\n", inputs, loaded, ran);
  return 0;
}
