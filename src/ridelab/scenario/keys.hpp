#pragma once
// Every key a scenario file can hold, documented by the readers themselves: the scenario reader
// runs each table's reader, and each kind's, in a describe mode in which every typed read
// records its key (type, unit, default, allowed range or choices, whether it is required, a
// one-line description) instead of reading it. `ridelab scenario keys` prints the result and
// docs/scenario.md is its markdown form, so that the listing cannot drift from what is read.
#include <limits>
#include <string>
#include <vector>

namespace ridelab::scenario {

struct KeyDoc {
  /// The table's dotted name as written in a file: "" (the top), "simulation", "vehicle.front",
  /// "controllers" (each [[controllers]] entry).
  std::string table;
  /// The kind (or vehicle model) the key belongs to, "" when it is every kind's key of the table.
  std::string kind;
  /// The key that selects `kind` in `table` ("kind", or "model" for [vehicle]), "" for none.
  std::string kind_key;
  std::string key;
  /// "number", "integer" (a number that must be whole), "string", "boolean", "number[]" and
  /// "string[]" (arrays), "table".
  std::string type;
  /// "m", "N s/m", ...; "" when the value has none.
  std::string unit;
  /// The default as TOML would write it, or a sentence (`(the file's stem)`); "" when required.
  std::string default_value;
  /// "> 0", "[0, 1]", "one of \"rk4\", \"exact\"", ...; "" when any value of the type goes.
  std::string range;
  /// The numeric bounds of `range` (infinite: none), for a program that probes them.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false, whole = false;
  bool required = false;
  /// When the key is required only in some cases: "mounting = \"series_spring\"".
  std::string required_when;
  std::string description;
};

/// Every key of every table and kind, in the readers' order (top level, [simulation], [vehicle],
/// [road], [actuator], [metrics], [output], [[controllers]]).
std::vector<KeyDoc> scenario_keys();

/// The names `--kind` accepts: the tables ("simulation", "vehicle.front", ...) and every kind
/// or model ("piezo", "iso8608", "half_car", ...), in scenario_keys()'s order.
std::vector<std::string> scenario_key_kinds();

/// The keys for one of scenario_key_kinds(): a table's keys, or a kind's keys with the common
/// keys of its table (the one that selects it among them). Empty for an unknown name.
std::vector<KeyDoc> scenario_keys_of(const std::string& kind);

}  // namespace ridelab::scenario
