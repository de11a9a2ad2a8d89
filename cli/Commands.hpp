#pragma once

#include <CLI/CLI.hpp>

#include "cli/Cli.hpp"

namespace cropline::cli {

// What every command's registration shares: the process's arguments (an MPI batch needs
// them), the cluster factory, and the exit status the command sets.
struct Context {
  int& argc;
  char**& argv;
  const ClusterFactory& cluster;
  int status = 0;
};

// One registration function per command: each adds its subcommand, options and callback.
void add_validate(CLI::App& app, Context& context);
void add_run(CLI::App& app, Context& context);
void add_analyze(CLI::App& app, Context& context);
void add_schedule(CLI::App& app, Context& context);
void add_calibrate(CLI::App& app, Context& context);
void add_optimize(CLI::App& app, Context& context);
void add_batch(CLI::App& app, Context& context);
void add_merge(CLI::App& app, Context& context);
void add_export(CLI::App& app, Context& context);
void add_report(CLI::App& app, Context& context);

}  // namespace cropline::cli
