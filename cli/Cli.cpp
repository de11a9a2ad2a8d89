#include "cli/Cli.hpp"

#include <exception>

#include <fmt/format.h>

#include "cli/Commands.hpp"
#include "scenarios/ScenarioError.hpp"

namespace cropline::cli {
namespace {

constexpr int kBadInput = 2;
constexpr int kInternal = 1;

}  // namespace

int run(int argc, char** argv, const ClusterFactory& cluster) {
  CLI::App app{
      "cropline: discrete-event simulation and cycle scheduling of vegetable-handling "
      "lines"};
  app.require_subcommand(1);
  Context context{argc, argv, cluster};
  add_validate(app, context);
  add_run(app, context);
  add_analyze(app, context);
  add_schedule(app, context);
  add_optimize(app, context);
  add_batch(app, context);
  add_merge(app, context);
  add_export(app, context);
  add_report(app, context);
  add_calibrate(app, context);
  // The one place where what escapes a command becomes an exit status.
  try {
    app.parse(argc, argv);
    return context.status;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  } catch (const scenarios::ScenarioError& e) {
    // Its diagnostics name the file, line and column themselves.
    fmt::print(stderr, "{}\n", e.what());
    return kBadInput;
  } catch (const InputError& e) {
    fmt::print(stderr, "cropline: {}\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "cropline: internal error: {}\n", e.what());
    return kInternal;
  }
}

}  // namespace cropline::cli
