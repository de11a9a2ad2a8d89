#pragma once

#include <string>

#include <fmt/format.h>

namespace cropline::scenarios::testing {

// A line of `stations` exponential stations with a buffer of one between each two, fed by a
// saturated source into a sink: 2 x stations + 1 components, the most a line may have at 499.
// For the limits that grow with the number of components.
inline std::string long_line(int stations, int replications) {
  std::string out = fmt::format(
      "[scenario]\nname = \"long line\"\n[run]\nhorizon = \"1 s\"\nreplications = {}\n"
      "seed = 1\n[[component]]\ntype = \"source\"\nname = \"feed\"\nsaturated = true\n",
      replications);
  std::string transfers, previous = "feed";
  for (int i = 0; i < stations; ++i) {
    out += fmt::format(
        "[[component]]\ntype = \"station\"\nname = \"s{}\"\n"
        "process_time = {{ distribution = \"exponential\", mean = \"1 s\" }}\n",
        i);
    transfers += fmt::format("[[transfer]]\nfrom = \"{}\"\nto = \"s{}\"\n", previous, i);
    previous = fmt::format("s{}", i);
    if (i + 1 < stations) {
      out += fmt::format("[[component]]\ntype = \"buffer\"\nname = \"b{}\"\ncapacity = 1\n", i);
      transfers += fmt::format("[[transfer]]\nfrom = \"{}\"\nto = \"b{}\"\n", previous, i);
      previous = fmt::format("b{}", i);
    }
  }
  out += "[[component]]\ntype = \"sink\"\nname = \"out\"\n";
  transfers += fmt::format("[[transfer]]\nfrom = \"{}\"\nto = \"out\"\n", previous);
  return out + transfers;
}

}  // namespace cropline::scenarios::testing
