// scenario_keys(): every table's reader and every kind's, run in describe mode (table_reader.hpp).
#include "ridelab/scenario/keys.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "ridelab/control/actuator_spec.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/scenario/kinds.hpp"

namespace ridelab::scenario {
namespace {

using detail::Describe;
using detail::TableReader;

bool same_doc(const KeyDoc& a, const KeyDoc& b) {
  return a.table == b.table && a.key == b.key && a.type == b.type && a.unit == b.unit &&
         a.default_value == b.default_value && a.range == b.range && a.required == b.required &&
         a.required_when == b.required_when && a.description == b.description;
}

// Runs `read` on a table {kind_key = kind} for each of `kinds`, then moves the keys of `table`
// that every kind documents alike to the front, as the table's common keys (kind "").
struct Registry {
  std::vector<KeyDoc> keys;
  std::vector<std::pair<std::string, std::string>> kinds;  // {table, kind}, with or without keys
};

template <class Read>
void describe_kinds(Registry& reg, const std::string& table, const std::string& kind_key,
                    const std::vector<std::string>& kinds, Read read) {
  std::vector<KeyDoc>& out = reg.keys;
  std::vector<std::vector<KeyDoc>> per_kind;
  for (const std::string& kind : kinds) {
    reg.kinds.emplace_back(table, kind);
    toml::table t;
    t.insert(kind_key, kind);
    Describe d;
    d.kind = kind;
    d.kind_key = kind_key;
    TableReader r(t, table, d);
    read(r, kind);
    per_kind.push_back(std::move(d.keys));
  }
  std::vector<KeyDoc> common;
  for (const KeyDoc& k : per_kind.front()) {
    if (k.table != table) continue;
    const bool everywhere = std::all_of(per_kind.begin(), per_kind.end(), [&](const auto& keys) {
      return std::any_of(keys.begin(), keys.end(), [&](const KeyDoc& o) { return same_doc(k, o); });
    });
    if (everywhere) common.push_back(k);
  }
  for (KeyDoc& k : common) {
    k.kind.clear();
    out.push_back(k);
  }
  for (auto& keys : per_kind)
    for (KeyDoc& k : keys) {
      const bool is_common = std::any_of(common.begin(), common.end(),
                                         [&](const KeyDoc& c) { return same_doc(c, k); });
      if (!is_common) out.push_back(std::move(k));
    }
}

template <class Read>
void describe_table(Registry& reg, const std::string& table, Read read) {
  std::vector<KeyDoc>& out = reg.keys;
  const toml::table empty;
  Describe d;
  TableReader r(empty, table, d);
  read(r);
  for (KeyDoc& k : d.keys)
    out.push_back(std::move(k));
}

Registry describe_all() {
  Registry out;
  Scenario s;  // its defaults are what the readers fall back to
  describe_table(out, "", [&](TableReader& r) { detail::read_header(r, s); });
  describe_table(out, "simulation", [&](TableReader& r) { detail::read_simulation(r, s.sim); });
  describe_kinds(out, "vehicle", "model", model::vehicle_kinds(),
                 [](TableReader& r, const std::string&) { detail::read_vehicle(r); });
  describe_kinds(out, "road", "kind", road::profile_kinds(),
                 [](TableReader& r, const std::string&) { detail::read_road(r, {}); });
  describe_kinds(out, "actuator", "kind", control::actuator_kinds(),
                 [](TableReader& r, const std::string&) { detail::read_actuator(r); });
  describe_table(out, "metrics", [&](TableReader& r) { detail::read_metrics(r, s, {}); });
  describe_table(out, "output", [&](TableReader& r) { detail::read_output(r, s); });
  describe_kinds(out, "controllers", "kind", controller_kinds(),
                 [](TableReader& r, const std::string& kind) {
                   detail::read_controller_name(r);
                   detail::read_controller_kind(r);
                   detail::read_controller(r, kind, {});
                 });
  for (const KeyDoc& k : out.keys)
    if (k.type.empty()) {  // an internal invariant: a key read without a typed read
      std::fprintf(stderr, "ridelab: scenario key %s%s%s is read but not documented\n",
                   k.table.c_str(), k.table.empty() ? "" : ".", k.key.c_str());
      std::abort();
    }
  return out;
}

const Registry& registry() {
  static const Registry reg = describe_all();
  return reg;
}

}  // namespace

std::vector<KeyDoc> scenario_keys() {
  return registry().keys;
}

std::vector<std::string> scenario_key_kinds() {
  std::vector<std::string> names;
  for (const KeyDoc& k : registry().keys)
    if (!k.table.empty() && std::find(names.begin(), names.end(), k.table) == names.end())
      names.push_back(k.table);
  for (const auto& [table, kind] : registry().kinds)
    if (std::find(names.begin(), names.end(), kind) == names.end()) names.push_back(kind);
  return names;
}

std::vector<KeyDoc> scenario_keys_of(const std::string& kind) {
  const std::vector<KeyDoc>& all = registry().keys;
  std::vector<KeyDoc> out;
  const bool table = std::any_of(
      all.begin(), all.end(), [&](const KeyDoc& k) { return !k.table.empty() && k.table == kind; });
  if (table) {
    for (const KeyDoc& k : all)
      if (k.table == kind) out.push_back(k);
    return out;
  }
  std::set<std::string> tables;  // the kind's tables: their common keys come too
  for (const auto& [t, name] : registry().kinds)
    if (name == kind) tables.insert(t);
  for (const KeyDoc& k : all)
    if (k.kind == kind) tables.insert(k.table);
  for (const KeyDoc& k : all)
    if (k.kind == kind || (k.kind.empty() && tables.count(k.table))) out.push_back(k);
  return out;
}

}  // namespace ridelab::scenario
