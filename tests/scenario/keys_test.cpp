// The scenario key listing (scenario/keys.hpp, `ridelab scenario keys`): every key a shipped
// scenario uses is listed under its table and kind; the keys once found only in error messages
// (ramp, sine and csv roads, the actuators, rate_limit_N_per_s) have their unit, default and
// range; every documented bound is one the reader enforces (a value just beyond it, given in a
// shipped scenario that sets the key, is refused at that key). The command: scenario_keys_cli_test.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "ridelab/scenario/keys.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "support/paths.hpp"

namespace ridelab::scenario {
namespace {

namespace fs = std::filesystem;
using ridelab::test::source_path;

const KeyDoc* find(const std::vector<KeyDoc>& keys, const std::string& table,
                   const std::string& kind, const std::string& key) {
  for (const KeyDoc& k : keys)
    if (k.table == table && k.key == key && (k.kind == kind || k.kind.empty())) return &k;
  return nullptr;
}

// The shipped scenario files (those read_scenario accepts: data/ holds other TOML too).
std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(source_path("data"))) {
    if (e.path().extension() != ".toml" ||
        e.path().string().find("/profiles/") != std::string::npos)
      continue;
    try {
      (void)read_scenario(e.path().string());
      files.push_back(e.path().string());
    } catch (const ScenarioError&) {
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// One key a file sets: where it is, the kind in force there, how --vary would name it.
struct Used {
  std::string table, kind, key, dotted;
  double value = NAN;  // a number's value
};

std::vector<Used> used_keys(const std::string& file) {
  const toml::table root = toml::parse_file(file);
  std::vector<Used> out;
  const auto add = [&](const toml::table& t, const std::string& table, const std::string& kind,
                       const std::string& prefix) {
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (table.empty() && (v.is_table() || v.is_array_of_tables())) continue;  // the tables
      Used u{table, kind, key, prefix + key};
      if (auto d = v.value<double>(); d && (v.is_integer() || v.is_floating_point())) u.value = *d;
      out.push_back(u);
    }
  };
  add(root, "", "", "");
  const auto kind_of = [&](const char* table, const char* key, const char* fallback) {
    return root[table][key].value_or(std::string(fallback));
  };
  const std::string model = kind_of("vehicle", "model", "quarter_car");
  for (const char* table : {"simulation", "metrics", "output"})
    if (const toml::table* t = root[table].as_table()) add(*t, table, "", std::string(table) + ".");
  if (const toml::table* t = root["vehicle"].as_table()) {
    add(*t, "vehicle", model, "vehicle.");
    for (const char* sub : {"cargo", "front", "rear"})
      if (const toml::table* s = (*t)[sub].as_table())
        add(*s, std::string("vehicle.") + sub, model, std::string("vehicle.") + sub + ".");
  }
  if (const toml::table* t = root["road"].as_table())
    add(*t, "road", kind_of("road", "kind", "step"), "road.");
  if (const toml::table* t = root["actuator"].as_table())
    add(*t, "actuator", kind_of("actuator", "kind", "ideal"), "actuator.");
  if (const toml::array* a = root["controllers"].as_array())
    for (const auto& c : *a)
      if (const toml::table* t = c.as_table())
        add(*t, "controllers", (*t)["kind"].value_or(std::string()),
            "controllers." + (*t)["name"].value_or(std::string()) + ".");
  return out;
}

TEST(ScenarioKeys, EveryKeyOfEveryShippedScenarioIsListed) {
  const std::vector<KeyDoc> keys = scenario_keys();
  const auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 20u);
  std::set<std::string> kinds_seen;
  for (const std::string& file : files)
    for (const Used& u : used_keys(file)) {
      EXPECT_NE(find(keys, u.table, u.kind, u.key), nullptr)
          << file << ": " << u.dotted << " (kind " << u.kind << ") is not listed";
      kinds_seen.insert(u.kind);
    }
  // the files cover the kinds this test leans on
  for (const char* kind : {"half_car", "quarter_car_cargo", "iso8608", "bump", "piezo", "mr_damper",
                           "semi_active", "fuzzy", "pid", "lqr"})
    EXPECT_TRUE(kinds_seen.count(kind)) << kind;
}

TEST(ScenarioKeys, EveryKeyHasTypeAndDescriptionAndKindsAreComplete) {
  const std::vector<KeyDoc> keys = scenario_keys();
  ASSERT_GT(keys.size(), 150u);
  for (const KeyDoc& k : keys) {
    EXPECT_FALSE(k.type.empty()) << k.table << "." << k.key;
    EXPECT_FALSE(k.description.empty()) << k.table << "." << k.key << " (" << k.kind << ")";
    EXPECT_TRUE(k.required || !k.default_value.empty() || k.type == "table")
        << k.table << "." << k.key << " has neither a default nor is it required";
  }
  // every kind of every registry has its section
  for (const auto& [table_name, names] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"vehicle", {"quarter_car", "quarter_car_cargo", "half_car"}},
           {"road", {"step", "ramp", "bump", "pothole", "sine", "csv", "speed_bump", "iso8608"}},
           {"actuator", {"ideal", "semi_active", "piezo", "mr_damper"}},
           {"controllers", controller_kinds()}})
    for (const std::string& name : names) {
      const std::string table = table_name;
      const auto of = scenario_keys_of(name);
      EXPECT_FALSE(of.empty()) << name;
      EXPECT_TRUE(std::any_of(of.begin(), of.end(),
                              [&](const KeyDoc& k) {
                                return k.table == table && k.kind.empty() &&
                                       (k.key == "kind" || k.key == "model");
                              }))
          << name << " lacks its table's selecting key";
    }
}

void expect_key(const std::string& kind, const std::string& key, const std::string& unit,
                const std::string& shown_default, const std::string& range) {
  const auto keys = scenario_keys_of(kind);
  const KeyDoc* k = nullptr;
  for (const KeyDoc& d : keys)
    if (d.key == key && d.kind == kind) k = &d;
  ASSERT_NE(k, nullptr) << kind << ": " << key;
  EXPECT_EQ(k->unit, unit) << kind << ": " << key;
  if (shown_default == "required")
    EXPECT_TRUE(k->required) << kind << ": " << key;
  else
    EXPECT_EQ(k->default_value, shown_default) << kind << ": " << key;
  EXPECT_EQ(k->range, range) << kind << ": " << key;
}

// issue 18: these were found only from error messages
TEST(ScenarioKeys, KeysOnceFoundOnlyInErrorMessagesHaveUnitDefaultAndRange) {
  expect_key("ideal", "rate_limit_N_per_s", "N/s", "inf", "> 0; inf: none");
  expect_key("ideal", "max_force_N", "N", "inf", "> 0; inf: none");
  expect_key("ideal", "time_constant_s", "s", "0", ">= 0");
  expect_key("ramp", "height_m", "m", "-0.1", "");
  expect_key("ramp", "start_s", "s", "0", ">= 0");
  expect_key("ramp", "duration_s", "s", "0.01", "> 0");
  expect_key("ramp", "speed_m_per_s", "m/s", "(none)", "> 0");
  expect_key("sine", "amplitude_m", "m", "0.01", "");
  expect_key("sine", "frequency_hz", "Hz", "1", "> 0");
  expect_key("sine", "phase_rad", "rad", "0", "");
  expect_key("csv", "file", "", "required", "");
  expect_key("csv", "speed_m_per_s", "m/s", "10", "> 0");
  expect_key("iso8608", "seed", "", "1", "whole, [0, 9007199254740992]");
  expect_key("iso8608", "class", "", "\"C\"",
             "one of \"A\", \"B\", \"C\", \"D\", \"E\", \"F\", \"G\", \"H\"");
  expect_key("semi_active", "damping_max_N_s_per_m", "N s/m", "required", "> 0");
  expect_key("piezo", "blocked_force_N", "N", "required", "> 0");
  expect_key("piezo", "capacitance_F", "F", "required", "> 0");
  expect_key("piezo", "max_current_A", "A", "required", "> 0");
  expect_key("piezo", "amplification", "", "1", "> 0");
  expect_key("piezo", "mounting", "", "\"parallel\"", "one of \"parallel\", \"series_spring\"");
  expect_key("piezo", "spring_rate_N_per_m", "N/m", "0", "> 0");
  expect_key("mr_damper", "c0a_N_s_per_m", "N s/m", "2100", ">= 0; c0a + c1a > 0");
  expect_key("mr_damper", "c0b_N_s_per_m_V", "N s/(m V)", "350", ">= 0");
  expect_key("mr_damper", "eta_per_s", "1/s", "190", "(0, 100000]");
  expect_key("mr_damper", "n", "", "2", "[1, 10]");
  expect_key("mr_damper", "tracking", "", "\"clipped_optimal\"", "one of \"clipped_optimal\"");
  expect_key("fuzzy", "points", "", "101", "whole, [2, 10000000]");
  expect_key("half_car", "pitch_inertia_kg_m2", "kg m^2", "required", "> 0");
  // a key required only in some cases says which
  for (const KeyDoc& k : scenario_keys_of("piezo"))
    if (k.key == "spring_rate_N_per_m") EXPECT_EQ(k.required_when, "mounting = \"series_spring\"");
  // the estimator's keys of an lqr are listed though they are read only with measure = estimated
  const auto lqr = scenario_keys_of("lqr");
  EXPECT_NE(find(lqr, "controllers", "lqr", "deflection_noise_m"), nullptr);
}

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Every bound the listing documents is enforced when a file is read: in a shipped scenario that
// sets the key, a value just beyond the bound (or half-way between two whole numbers) is refused
// at that key, and the file's own value is accepted (it reads).
TEST(ScenarioKeys, EveryDocumentedBoundIsEnforcedAtItsKey) {
  const std::vector<KeyDoc> keys = scenario_keys();
  std::set<std::string> probed;
  for (const std::string& file : shipped_scenarios())
    for (const Used& u : used_keys(file)) {
      if (std::isnan(u.value)) continue;
      const KeyDoc* k = find(keys, u.table, u.kind, u.key);
      if (!k || k->type == "number[]") continue;
      const std::string id = u.table + "/" + k->kind + "/" + u.key;
      if (probed.count(id)) continue;
      std::vector<double> bad;
      if (std::isfinite(k->min))
        bad.push_back(k->min_open ? k->min : k->min - (1 + std::fabs(k->min)) * 1e-3);
      if (std::isfinite(k->max))
        bad.push_back(k->max_open ? k->max : k->max + (1 + std::fabs(k->max)) * 1e-3);
      if (k->whole) bad.push_back(std::floor(u.value) + 0.5);
      if (bad.empty()) continue;
      probed.insert(id);
      for (double v : bad) {
        try {
          (void)read_scenario(file, {{u.dotted, number_text(v)}});
          ADD_FAILURE() << file << ": " << u.dotted << " = " << number_text(v)
                        << " was accepted, but the listing says " << k->range;
        } catch (const ScenarioError& e) {
          const std::string& f = e.field();
          EXPECT_TRUE(f.size() >= u.key.size() &&
                      f.compare(f.size() - u.key.size(), u.key.size(), u.key) == 0)
              << file << ": " << u.dotted << " = " << number_text(v) << " refused at " << f << ": "
              << e.what();
        }
      }
    }
  // the shipped files set enough of the bounded keys for this to mean something
  std::printf("probed the bounds of %zu keys\n", probed.size());
  EXPECT_GE(probed.size(), 40u);
}

}  // namespace
}  // namespace ridelab::scenario
