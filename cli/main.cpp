#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/QueueDemo.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "cropline: discrete-event simulation and cycle scheduling of vegetable-handling lines"};
  app.require_subcommand(1);

  cropline::cli::QueueDemoOptions demo;
  CLI::App* mm1 = app.add_subcommand("mm1", "Run the kernel's M/M/1 check against exact theory");
  mm1->add_option("--lambda", demo.lambda, "arrival rate per second")->capture_default_str();
  mm1->add_option("--mu", demo.mu, "service rate per second")->capture_default_str();
  mm1->add_option("--replications", demo.replications, "independent replications")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  mm1->add_option("--seed", demo.seed, "master seed")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (mm1->parsed()) fmt::print("{}", cropline::cli::run_queue_demo(demo));
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "cropline: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "cropline: internal error: {}\n", e.what());
    return 1;
  }
  return 0;
}
