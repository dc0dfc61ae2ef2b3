// `ridelab scenario keys`: every scenario key, from the scenario reader itself (scenario/keys.hpp).
#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ridelab/cli/commands.hpp"
#include "ridelab/scenario/keys.hpp"
#include "ridelab/scenario/registries.hpp"
#include "ridelab/text.hpp"

namespace ridelab::cli {
namespace {

using scenario::KeyDoc;

constexpr std::size_t kWidth = 100;  // the terminal table fits 100 columns

struct KeysArgs {
  std::string kind;
  std::string format = "table";
};

// "[road] kind = \"ramp\"", "[[controllers]] kind = \"pid\"", "[vehicle.front] (model = ...)"
std::string section_title(const KeyDoc& k) {
  std::string t;
  if (k.table.empty())
    t = "top level";
  else if (k.table == "controllers")
    t = "[[controllers]]";
  else
    t = "[" + k.table + "]";
  if (k.kind.empty()) return t;
  const bool own = k.table == "vehicle" || k.table == "road" || k.table == "actuator" ||
                   k.table == "controllers";
  const std::string sel = k.kind_key + " = \"" + k.kind + "\"";
  return t + (own ? " " + sel : " (" + sel + ")");
}

// The keys in sections of one table and kind each, in the order of their first key (a half
// car's [vehicle] keys together, though its reader reads [vehicle.front] between them).
std::vector<std::vector<KeyDoc>> sections(const std::vector<KeyDoc>& keys) {
  std::vector<std::vector<KeyDoc>> out;
  std::vector<std::string> titles;
  for (const KeyDoc& k : keys) {
    const std::string title = section_title(k);
    const auto at =
        static_cast<std::size_t>(std::find(titles.begin(), titles.end(), title) - titles.begin());
    if (at == titles.size()) {
      titles.push_back(title);
      out.emplace_back();
    }
    out[at].push_back(k);
  }
  return out;
}

std::string shown_default(const KeyDoc& k) {
  return k.required ? "required" : k.default_value;
}
std::string description(const KeyDoc& k) {
  std::string d = k.description;
  if (!k.required_when.empty())
    d += (d.empty() ? "" : " ") + ("Required with " + k.required_when + ".");
  return d;
}

// `text` in lines of at most `width` characters, broken at spaces (a longer word is cut).
std::vector<std::string> wrap(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    while (word.size() > width) {
      if (!line.empty()) lines.push_back(line), line.clear();
      lines.push_back(word.substr(0, width));
      word.erase(0, width);
    }
    if (line.empty())
      line = word;
    else if (line.size() + 1 + word.size() <= width)
      line += " " + word;
    else
      lines.push_back(line), line = word;
  }
  if (!line.empty() || lines.empty()) lines.push_back(line);
  return lines;
}

void print_table(std::ostream& out, const std::vector<KeyDoc>& keys) {
  bool first = true;
  for (const auto& sec : sections(keys)) {
    out << (first ? "" : "\n") << section_title(sec.front()) << "\n";
    first = false;
    // key, type, unit, default, range; the description wraps beneath each row
    const std::vector<std::string> head = {"key", "type", "unit", "default", "range"};
    const std::vector<std::size_t> cap = {28, 8, 12, 22, 60};
    std::vector<std::size_t> w(head.size());
    for (std::size_t c = 0; c < head.size(); ++c)
      w[c] = head[c].size();
    const auto cells = [](const KeyDoc& k) {
      return std::vector<std::string>{k.key, k.type, k.unit, shown_default(k), k.range};
    };
    for (const KeyDoc& k : sec) {
      const auto row = cells(k);
      for (std::size_t c = 0; c < row.size(); ++c)
        w[c] = std::max(w[c], std::min(row[c].size(), cap[c]));
    }
    // the range takes what is left of the line
    std::size_t used = 2;
    for (std::size_t c = 0; c + 1 < w.size(); ++c)
      used += w[c] + 2;
    w.back() = std::max<std::size_t>(12, std::min(w.back(), kWidth - used));
    const auto put_row = [&](const std::vector<std::string>& row) {
      std::vector<std::vector<std::string>> lines;
      std::size_t n = 0;
      for (std::size_t c = 0; c < row.size(); ++c) {
        lines.push_back(wrap(row[c], w[c]));
        n = std::max(n, lines.back().size());
      }
      for (std::size_t i = 0; i < n; ++i) {
        std::string line = "  ";
        for (std::size_t c = 0; c < row.size(); ++c) {
          std::string cell = i < lines[c].size() ? lines[c][i] : "";
          if (c + 1 < row.size()) cell.resize(w[c] + 2, ' ');
          line += cell;
        }
        while (!line.empty() && line.back() == ' ')
          line.pop_back();
        out << line << "\n";
      }
    };
    put_row(head);
    for (const KeyDoc& k : sec) {
      put_row(cells(k));
      if (const std::string d = description(k); !d.empty())
        for (const std::string& line : wrap(d, kWidth - 6))
          out << "      " << line << "\n";
    }
  }
}

std::string md_cell(const std::string& s) {
  std::string out;
  for (const char c : s)
    out += c == '|' ? std::string("\\|") : c == '<' ? std::string("\\<") : std::string(1, c);
  return out;
}

void print_markdown(std::ostream& out, const std::vector<KeyDoc>& keys, bool whole) {
  if (whole)
    out << "# Scenario keys\n\n"
           "Generated by `ridelab scenario keys --format markdown` from the scenario reader "
           "itself: every key\nit reads, with its type, unit, default and allowed range. Do not "
           "edit it: regenerate it with\n`cmake --build build --target scenario-docs` (a test "
           "checks that it is current).\n"
           "A `kind` (or `model`) selects the keys below it; the ranges are enforced when the "
           "file is read.\n`ridelab scenario kinds` lists the kinds of each family.\n";
  for (const auto& sec : sections(keys)) {
    out << "\n## " << md_cell(section_title(sec.front())) << "\n\n";
    out << "| key | type | unit | default | range | description |\n"
           "|---|---|---|---|---|---|\n";
    for (const KeyDoc& k : sec)
      out << "| `" << k.key << "` | " << k.type << " | " << md_cell(k.unit) << " | "
          << md_cell(shown_default(k)) << " | " << md_cell(k.range) << " | "
          << md_cell(description(k)) << " |\n";
  }
}

void print_csv(std::ostream& out, const std::vector<KeyDoc>& keys) {
  out << "table,kind_key,kind,key,type,unit,default,range,required,required_when,description\n";
  for (const KeyDoc& k : keys)
    out << csv_field(k.table) << "," << csv_field(k.kind_key) << "," << csv_field(k.kind) << ","
        << csv_field(k.key) << "," << csv_field(k.type) << "," << csv_field(k.unit) << ","
        << csv_field(k.default_value) << "," << csv_field(k.range) << ","
        << (k.required ? "true" : "false") << "," << csv_field(k.required_when) << ","
        << csv_field(k.description) << "\n";
}

void print_json(std::ostream& out, const std::vector<KeyDoc>& keys) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const KeyDoc& k : keys)
    a.push_back({{"table", k.table},
                 {"kind_key", k.kind_key},
                 {"kind", k.kind},
                 {"key", k.key},
                 {"type", k.type},
                 {"unit", k.unit},
                 {"default", k.default_value},
                 {"range", k.range},
                 {"required", k.required},
                 {"required_when", k.required_when},
                 {"description", k.description}});
  out << a.dump(2) << "\n";
}

int print_keys(const KeysArgs& a) {
  std::vector<KeyDoc> keys;
  if (a.kind.empty()) {
    keys = scenario::scenario_keys();
  } else {
    keys = scenario::scenario_keys_of(a.kind);
    if (keys.empty()) {
      std::string list;
      for (const std::string& k : scenario::scenario_key_kinds())
        list += (list.empty() ? "" : ", ") + k;
      std::cerr << "ridelab: error: --kind: '" << a.kind
                << "' is not a table or kind of a scenario; expected one of " << list << "\n";
      return kExitBadInput;
    }
  }
  if (a.format == "table")
    print_table(std::cout, keys);
  else if (a.format == "markdown")
    print_markdown(std::cout, keys, a.kind.empty());
  else if (a.format == "csv")
    print_csv(std::cout, keys);
  else
    print_json(std::cout, keys);
  return kExitOk;
}

// `scenario kinds`: the four registries, each kind in its variant's order.
int print_kinds(const std::string& format) {
  if (format == "json") {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const auto& f : scenario::kind_families())
      j[f.family] = *f.kinds;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  for (const auto& f : scenario::kind_families()) {
    std::string list;
    for (const auto& k : *f.kinds)
      list += (list.empty() ? "" : ", ") + k;
    std::cout << f.family << " (" << f.key << "): " << list << "\n";
  }
  return kExitOk;
}

}  // namespace

void add_scenario_commands(CLI::App& app, std::function<int()>& run) {
  CLI::App* sc = app.add_subcommand(
      "scenario",
      "About scenario files: `scenario keys` lists every key with its unit, default and range");
  sc->require_subcommand(1);
  auto args = std::make_shared<KeysArgs>();
  CLI::App* keys = sc->add_subcommand(
      "keys",
      "Every key a scenario file can hold, from the reader itself: type, unit, default, "
      "allowed range and a line on each, table by table and kind by kind (docs/scenario.md is "
      "the markdown form)");
  keys->add_option("--kind", args->kind,
                   "Only this table (simulation, vehicle.front, ...) or kind (piezo, iso8608, "
                   "half_car, pid, ...), with its table's common keys");
  keys->add_option("--format", args->format, "table (for a person), markdown, csv or json")
      ->check(CLI::IsMember({"table", "markdown", "csv", "json"}))
      ->capture_default_str();
  keys->callback([&run, args] { run = [args] { return print_keys(*args); }; });
  auto kinds_format = std::make_shared<std::string>("table");
  CLI::App* kinds = sc->add_subcommand(
      "kinds",
      "Every kind of vehicle, road, controller and actuator a scenario can choose, from the "
      "registries themselves (docs/scenario.md describes each)");
  kinds->add_option("--format", *kinds_format, "table (for a person) or json")
      ->check(CLI::IsMember({"table", "json"}))
      ->capture_default_str();
  kinds->callback(
      [&run, kinds_format] { run = [kinds_format] { return print_kinds(*kinds_format); }; });
}

}  // namespace ridelab::cli
