// `ridelab metrics list`: every metric of a run, from the one catalog (evaluation/catalog.hpp).
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ridelab/cli/commands.hpp"
#include "ridelab/evaluation/catalog.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/text.hpp"

namespace ridelab::cli {
namespace {

struct ListArgs {
  std::string scenario;
  std::string format = "table";
};

// A markdown table cell: a '|' of the text escaped, so that it does not end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

void markdown(std::ostream& o, const std::vector<evaluation::Metric>& list) {
  o << "| metric | unit | group | needs | meaning |\n|---|---|---|---|---|\n";
  for (const auto& m : list)
    o << "| `" << m.name << "` | " << cell(m.unit) << " | " << cell(m.group) << " | "
      << (m.needs.empty() ? "every run" : cell(m.needs)) << " | " << cell(m.description) << " |\n";
  o << "\nRenamed (the old name still works in tune's `--objective` and `--constraint`, with "
       "a warning; sweep.csv's header has the new names):\n\n| old name | name |\n|---|---|\n";
  for (const auto& r : evaluation::renames())
    o << "| `" << r.old_name << "` | `" << r.name << "` |\n";
  o << "\nShort names (tune's `--objective` and `--constraint` take them too):\n\n"
       "| short name | name |\n|---|---|\n";
  for (const auto& a : evaluation::aliases())
    o << "| `" << a.alias << "` | `" << a.name << "` |\n";
}

// The metric's short names (aliases()) and old names (renames()), which tune also takes.
struct OtherNames {
  std::vector<std::string> short_names, old_names;
};
OtherNames other_names(const std::string& name) {
  OtherNames o;
  for (const auto& al : evaluation::aliases())
    if (name == al.name) o.short_names.emplace_back(al.alias);
  for (const auto& r : evaluation::renames())
    if (name == r.name) o.old_names.emplace_back(r.old_name);
  return o;
}
std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v)
    s += (s.empty() ? "" : sep) + x;
  return s;
}

int list_metrics(const ListArgs& a) {
  const std::vector<evaluation::Metric> list =
      a.scenario.empty()
          ? evaluation::full_catalog()
          : evaluation::catalog(*model::make_plant(scenario::read_scenario(a.scenario).vehicle));
  if (a.format == "markdown") {
    markdown(std::cout, list);
  } else if (a.format == "csv") {
    std::cout << "name,unit,type,group,needs,description,short_names,old_names\n";
    for (const auto& m : list) {
      const OtherNames o = other_names(m.name);
      std::cout << m.name << "," << csv_field(m.unit) << "," << m.type << "," << m.group << ","
                << csv_field(m.needs) << "," << csv_field(m.description) << ","
                << joined(o.short_names, ";") << "," << joined(o.old_names, ";") << "\n";
    }
  } else if (a.format == "json") {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& m : list) {
      const OtherNames o = other_names(m.name);
      j.push_back({{"name", m.name},
                   {"unit", m.unit},
                   {"type", m.type},
                   {"group", m.group},
                   {"needs", m.needs},
                   {"description", m.description},
                   {"short_names", o.short_names},
                   {"old_names", o.old_names}});
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::size_t width = 0;
    for (const auto& m : list)
      width = std::max(width, m.name.size());
    for (const auto& m : list) {
      std::string line = m.name + std::string(width + 2 - m.name.size(), ' ') + "[" + m.unit +
                         "] " + m.description;
      if (!m.needs.empty()) line += " (" + m.needs + ")";
      const OtherNames o = other_names(m.name);
      if (!o.short_names.empty()) line += "; short name " + joined(o.short_names, ", ");
      if (!o.old_names.empty()) line += "; was " + joined(o.old_names, ", ");
      std::cout << line << "\n";
    }
  }
  return kExitOk;
}

}  // namespace

void add_metrics_commands(CLI::App& app, std::function<int()>& run) {
  CLI::App* mc = app.add_subcommand(
      "metrics", "About a run's metrics: `metrics list` gives every name, unit and meaning");
  mc->require_subcommand(1);
  auto args = std::make_shared<ListArgs>();
  CLI::App* list = mc->add_subcommand(
      "list",
      "Every metric a run reports, in the order metrics.json, sweep's columns and tune's "
      "objectives use, from the one catalog (docs/metrics.md holds the markdown form)");
  list->add_option("scenario", args->scenario,
                   "Only the metrics of this scenario's vehicle (default: every vehicle's)");
  list->add_option("--format", args->format, "table (for a person), markdown, csv or json")
      ->check(CLI::IsMember({"table", "markdown", "csv", "json"}))
      ->capture_default_str();
  list->callback([&run, args] { run = [args] { return list_metrics(*args); }; });
}

}  // namespace ridelab::cli
