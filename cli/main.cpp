// The cropline command. Everything it reports is computed by the libraries (see cli/Cli.hpp).

#include "cli/Cli.hpp"

int main(int argc, char** argv) {
  return cropline::cli::run(argc, argv, nullptr);
}
