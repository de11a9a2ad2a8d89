#include "reports/Animation.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/InputError.hpp"
#include "engine/IoError.hpp"
#include "engine/Trace.hpp"
#include "models/equipment/MachineState.hpp"
#include "reports/LineLayout.hpp"
#include "reports/OutputFile.hpp"
#include "reports/ReportAssets.hpp"
#include "reports/StateColours.hpp"
#include "scenarios/ReplayWindow.hpp"
#include "scenarios/ScenarioRunner.hpp"

namespace cropline::reports {
namespace {

using nlohmann::json;

void replace_all(std::string& s, std::string_view what, std::string_view with) {
  for (std::size_t at = s.find(what); at != std::string::npos;
       at = s.find(what, at + with.size())) {
    s.replace(at, what.size(), with);
  }
}

}  // namespace

json Animation::line_data(const models::LineSpec& line) {
  const LineLayout layout(line);
  json boxes = json::array();
  for (const LineLayout::Box& b : layout.boxes()) {
    json j = {{"name", b.name}, {"kind", b.kind}, {"role", b.role}, {"x", b.x},
              {"y", b.y},       {"w", b.w},       {"h", b.h},       {"servers", b.servers}};
    if (b.length_m) j["length_m"] = *b.length_m;
    if (b.scrap) j["scrap"] = true;
    if (b.capacity) j["capacity"] = *b.capacity;
    if (b.cell) {
      const models::WorkcellSpec& c = *b.cell;
      json places = json::array();
      for (const auto& p : b.places) places.push_back({{"name", p.name}, {"x", p.x}, {"y", p.y}});
      json ops = json::object();
      for (const auto& op : c.operations) {
        json o = {{"resource", b.name + "/" + c.resources[op.resource]},
                  {"takes", op.takes ? op.items : 0u},
                  {"delivers", op.delivers ? op.items : 0u}};
        o["move"] = op.move ? json::array({(*op.move)[0], (*op.move)[1]}) : json(nullptr);
        ops[op.name] = o;
        if (op.repeat > 1)
          ops[op.name + " shift"] = {{"resource", o["resource"]}, {"move", nullptr}};
      }
      json resources = json::array();
      for (std::size_t r = 0; r < c.resources.size(); ++r) {
        bool moves = r < c.kinematics.size() && c.kinematics[r].has_value();
        json home = nullptr;
        for (const auto& op : c.operations) {
          if (op.resource != r || !op.move) continue;
          moves = true;
          if (home.is_null()) home = (*op.move)[0];
        }
        resources.push_back(
            {{"name", b.name + "/" + c.resources[r]}, {"mover", moves}, {"home", home}});
      }
      j["places"] = places;
      j["ops"] = ops;
      j["resources"] = resources;
    }
    boxes.push_back(std::move(j));
  }
  json links = json::array();
  for (const auto& l : layout.links()) links.push_back({l[0], l[1]});
  json colours = json::object();
  for (std::size_t k = 0; k < models::kMachineStateNames.size(); ++k) {
    colours[models::kMachineStateNames[k]] = StateColours::kColours[k];
  }
  return {{"boxes", boxes},
          {"links", links},
          {"width", layout.width()},
          {"height", layout.height()},
          {"states", models::kMachineStateNames},
          {"colours", colours}};
}

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

void Animation::write(const scenarios::Scenario& scenario, const Options& o,
                      const std::string& path, const std::vector<std::string>& inputs) {
  engine::Time to = o.to.value_or(o.from + engine::Time::seconds(kDefaultWindowS));
  if (!o.to && scenario.run.horizon && *scenario.run.horizon < to) to = *scenario.run.horizon;
  if (!(to > o.from)) {
    throw InputError(fmt::format("the replay's window is empty: it runs from {:.3f} s to {:.3f} s",
                                 o.from.to_seconds(), to.to_seconds()));
  }
  if (o.replication >= scenario.run.replications) {
    throw InputError(fmt::format("--replication {}: the scenario runs replications 0 to {}",
                                 o.replication, scenario.run.replications - 1));
  }
  OutputFile::check(path, inputs);  // before the run, not after it
  std::unique_ptr<std::FILE, FileCloser> file(std::tmpfile());
  if (!file) throw IoError(fmt::format("cannot make a temporary file: {}", std::strerror(errno)));
  std::map<std::string, std::size_t> names, activities;
  const auto intern = [](std::map<std::string, std::size_t>& table, const std::string& s) {
    return table.emplace(s, table.size()).first->second;
  };
  const auto emit = [&](const engine::TraceRecord& r) {
    if (std::fprintf(file.get(), "[%.6f,%.6f,%zu,%zu,%llu]\n", r.start.to_seconds(),
                     r.end.to_seconds(), intern(names, r.resource), intern(activities, r.activity),
                     static_cast<unsigned long long>(r.item)) < 0) {
      throw IoError(fmt::format("cannot write the replay's trace: {}", std::strerror(errno)));
    }
  };
  // Before the window only what still shows in it (ReplayWindow).
  scenarios::ReplayWindow window(scenario.line, o.from, to);
  engine::Trace trace([&](const engine::TraceRecord& r) {
    if (window.take(r)) emit(r);
  });
  scenarios::Scenario s = scenario;
  s.run.warmup = engine::Time::zero();
  s.run.items.reset();
  s.run.horizon = to;
  (void)scenarios::ScenarioRunner::run_replication(s, o.replication, &trace);
  for (const auto& r : window.before()) emit(r);

  json head = line_data(scenario.line);
  head["title"] = scenario.name;
  head["from"] = o.from.to_seconds();
  head["to"] = to.to_seconds();
  head["replication"] = o.replication;
  json names_json = json::array(), activities_json = json::array();
  names_json.get_ref<json::array_t&>().resize(names.size());
  activities_json.get_ref<json::array_t&>().resize(activities.size());
  for (const auto& [n, k] : names) names_json[k] = n;
  for (const auto& [a, k] : activities) activities_json[k] = a;
  head["names"] = names_json;
  head["activities"] = activities_json;
  std::string data = head.dump();
  data.pop_back();  // the records follow
  data += ",\"records\":[";
  // Inside a script element nothing may close it.
  replace_all(data, "</", "<\\/");

  std::string page(ReportAssets::replay_page());
  const auto text = [](const std::string& t) {
    std::string e;
    for (const char c : t) {
      e += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
    }
    return e;
  };
  replace_all(page, "{{title}}", text(scenario.name));
  replace_all(page, "{{note}}",
              text(fmt::format("Replication {} from {:.3f} s to {:.3f} s of simulated time. "
                               "Between the trace's events, positions are interpolated "
                               "linearly.",
                               o.replication, o.from.to_seconds(), to.to_seconds())));
  replace_all(page, "{{style}}", ReportAssets::replay_style());
  replace_all(page, "{{script}}", ReportAssets::replay_script());
  const std::size_t at = page.find("{{data}}");
  std::rewind(file.get());
  OutputFile::stream(path, inputs, [&](const OutputFile::Writer& put) {
    put(std::string_view(page).substr(0, at));
    put(data);
    char line[256];
    bool first = true;
    while (std::fgets(line, sizeof line, file.get()) != nullptr) {
      std::string_view l(line);
      if (!l.empty() && l.back() == '\n') l.remove_suffix(1);
      if (!first) put(",");
      put(l);
      first = false;
    }
    if (std::ferror(file.get())) {
      throw IoError(fmt::format("cannot read the replay's trace: {}", std::strerror(errno)));
    }
    put("]}");
    put(std::string_view(page).substr(at + 8));
  });
}

}  // namespace cropline::reports
