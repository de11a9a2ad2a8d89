// The commands about a results store: merge, export and report.

#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/Commands.hpp"
#include "reports/Export.hpp"
#include "reports/Report.hpp"
#include "reports/ResultStore.hpp"

namespace cropline::cli {

void add_merge(CLI::App& app, Context& context) {
  struct Options {
    std::string out;
    std::vector<std::string> in;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("merge", "Merge results stores (shards) into one, value for value");
  cmd->add_option("out", o->out, "store to merge into (created if missing)")->required();
  cmd->add_option("in", o->in, "stores to merge from")->required()->check(CLI::ExistingFile);
  cmd->callback([o, &context] {
    reports::ResultStore store(o->out);
    for (const std::string& in : o->in) store.merge_from(in);
    fmt::print("merged {} stores into {}\n", o->in.size(), o->out);
    context.status = 0;
  });
}

void add_export(CLI::App& app, Context& context) {
  struct Options {
    std::string db, format = "csv", table = "points";
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export", "Print a results store's tables as CSV or JSON");
  cmd->add_option("db", o->db, "results store")->required()->check(CLI::ExistingFile);
  cmd->add_option("--format", o->format, "csv or json")
      ->check(CLI::IsMember({"csv", "json"}))
      ->capture_default_str();
  cmd->add_option("--table", o->table, "points (means and intervals) or runs")
      ->check(CLI::IsMember({"points", "runs"}))
      ->capture_default_str();
  cmd->callback([o, &context] {
    fmt::print("{}", reports::Export::write(o->db,
                                            o->table == "runs" ? reports::Export::Table::runs
                                                               : reports::Export::Table::points,
                                            o->format == "json" ? reports::Export::Format::json
                                                                : reports::Export::Format::csv));
    context.status = 0;
  });
}

void add_report(CLI::App& app, Context& context) {
  struct Options {
    std::string db, out;
    std::optional<std::int64_t> batch;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("report", "Write a batch's self-contained HTML report");
  cmd->add_option("db", o->db, "results store")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->out, "HTML file to write")->required();
  cmd->add_option("--batch", o->batch, "batch id (default: the latest)");
  cmd->callback([o, &context] {
    const std::string html = reports::Report::html(o->db, o->batch);
    std::ofstream out(o->out, std::ios::binary);
    out << html;
    if (!out) throw std::runtime_error("cannot write " + o->out);
    fmt::print("report: {} ({} KiB)\n", o->out, html.size() / 1024);
    context.status = 0;
  });
}

}  // namespace cropline::cli
