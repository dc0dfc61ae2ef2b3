// The one metric catalog (evaluation/catalog.hpp) against what a run gives, and the kinds'
// registries against the documentation a user reads.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "ridelab/control/actuator_spec.hpp"
#include "ridelab/evaluation/catalog.hpp"
#include "ridelab/evaluation/evaluation.hpp"
#include "ridelab/model/half_car.hpp"
#include "ridelab/model/quarter_car_cargo.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/scenario/controller_spec.hpp"
#include "ridelab/scenario/registries.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "support/paths.hpp"

namespace ridelab {
namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The unit a name's suffix says (the naming scheme), or "" when the suffix names none.
std::string unit_of_suffix(const std::string& n) {
  const std::pair<const char*, const char*> suffixes[] = {{"_m_s1_75", "m/s^1.75"},
                                                          {"_rad_s2", "rad/s^2"},
                                                          {"_m_s2", "m/s^2"},
                                                          {"_m_s", "m/s"},
                                                          {"_rad", "rad"},
                                                          {"_m", "m"},
                                                          {"_N", "N"},
                                                          {"_W", "W"},
                                                          {"_J", "J"},
                                                          {"_V", "V"},
                                                          {"_A", "A"},
                                                          {"_s", "s"},
                                                          {"_g", "g"},
                                                          {"_share", "1"},
                                                          {"_fraction", "1"},
                                                          {"_factor", "1"}};
  for (const auto& [suffix, unit] : suffixes)
    if (ends_with(n, suffix)) return unit;
  return "";
}

std::vector<std::unique_ptr<const model::Plant>> every_plant() {
  std::vector<std::unique_ptr<const model::Plant>> p;
  p.push_back(model::quarter_car_plant({}));
  const model::CargoParams cargo;
  p.push_back(model::quarter_car_plant({}, &cargo));
  model::HalfCarParams h;
  p.push_back(model::half_car_plant(h));
  h.cargo = model::CargoParams{};
  p.push_back(model::half_car_plant(h));
  return p;
}

TEST(Catalog, EveryNameOnceWithTheUnitItsSuffixSays) {
  for (const auto& plant : every_plant()) {
    std::set<std::string> seen;
    const auto list = evaluation::catalog(*plant);  // throws on a name missing from the table
    ASSERT_GT(list.size(), 40u);
    for (const auto& m : list) {
      EXPECT_TRUE(seen.insert(m.name).second) << m.name << " twice";
      EXPECT_FALSE(m.description.empty()) << m.name;
      const std::string u = unit_of_suffix(m.name);
      if (!u.empty()) EXPECT_EQ(m.unit, u) << m.name;
      if (m.type == "flag") EXPECT_EQ(m.unit, "0/1") << m.name;
      if (m.type == "count") EXPECT_EQ(m.unit, "count") << m.name;
    }
  }
  // every vehicle's, each once
  std::set<std::string> all;
  for (const auto& m : evaluation::full_catalog())
    EXPECT_TRUE(all.insert(m.name).second) << m.name;
  for (const auto& plant : every_plant())
    for (const auto& n : evaluation::metric_names(*plant))
      EXPECT_TRUE(all.count(n)) << n << " is not in full_catalog()";
}

TEST(Catalog, ARunGivesTheCatalogsNamesInItsOrder) {
  for (const char* file : {"data/paper.toml", "data/baselines/halfcar-bump-semi.toml",
                           "data/vehicles/cargo-pallet-corrugated.toml"}) {
    const scenario::Scenario s =
        scenario::read_scenario(test::source_path(file), {{"simulation.duration_s", "0.2"}});
    const evaluation::Evaluation e = evaluation::evaluate(s, s.controllers.front());
    const auto names = evaluation::metric_names(*e.plant);
    const auto values = e.values();
    ASSERT_EQ(values.size(), names.size()) << file;
    for (std::size_t i = 0; i < names.size(); ++i)
      EXPECT_EQ(values[i].first, names[i]) << file;
  }
}

TEST(Catalog, OldNamesAreUnderstood) {
  for (const auto& r : evaluation::renames()) {
    EXPECT_EQ(evaluation::current_name(r.old_name), r.name);
    std::set<std::string> all;
    for (const auto& m : evaluation::full_catalog())
      all.insert(m.name);
    EXPECT_TRUE(all.count(r.name)) << r.name;
  }
  EXPECT_EQ(evaluation::current_name("iso2631_aw_m_s2"), "iso2631_aw_m_s2");
}

// The terminal's and the report's rows and the commands' summaries name only the catalog's
// metrics, and every row of the whole vehicle that is marked per axle has that metric at each
// axle of the half car.
TEST(Catalog, RowsAndSummariesNameCatalogMetrics) {
  std::set<std::string> all;
  for (const auto& m : evaluation::full_catalog())
    all.insert(m.name);
  std::size_t rows = 0;
  for (const auto& row : evaluation::report_rows()) {
    ++rows;
    EXPECT_FALSE(row.names.empty()) << row.label;
    for (const char* n : row.names) {
      EXPECT_TRUE(all.count(n)) << row.label << ": " << n;
      if (row.per_axle) {
        EXPECT_TRUE(all.count(std::string("front_") + n)) << row.label << ": " << n;
        EXPECT_TRUE(all.count(std::string("rear_") + n)) << row.label << ": " << n;
      }
    }
  }
  EXPECT_GE(rows, 50u);
  for (const auto which : {evaluation::Summary::sweep, evaluation::Summary::tune})
    for (const char* n : evaluation::summary_metrics(which))
      EXPECT_TRUE(all.count(n)) << n;
}

// Every kind each registry holds is documented where a user looks for it (docs/scenario.md,
// generated from the readers) and is read by the scenario reader.
TEST(Registries, EveryKindIsInTheScenarioDocs) {
  std::ifstream in(test::source_path("docs/scenario.md"));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const auto& families = scenario::kind_families();
  ASSERT_EQ(families.size(), 4u);
  EXPECT_EQ(*families[0].kinds, model::vehicle_kinds());
  EXPECT_EQ(*families[1].kinds, road::profile_kinds());
  EXPECT_EQ(*families[2].kinds, scenario::controller_kinds());
  EXPECT_EQ(*families[3].kinds, control::actuator_kinds());
  for (const auto& f : families) {
    EXPECT_FALSE(f.kinds->empty()) << f.family;
    for (const auto& k : *f.kinds)
      // docs/scenario.md's generated sections head each kind's keys with its choosing key;
      // a controller kind may be documented as a choice in the list of kinds
      EXPECT_TRUE(doc.find(f.key + " = \"" + k + "\"") != std::string::npos ||
                  (f.family == "controller" && doc.find("\"" + k + "\"") != std::string::npos))
          << f.family << " " << k << " is not in docs/scenario.md";
  }
}

// The registries are the variants': every kind's name once, and the name of a spec is its kind.
TEST(Registries, EachNameOnceAndTheNameOfASpecIsItsKind) {
  for (const auto& f : scenario::kind_families()) {
    std::set<std::string> seen(f.kinds->begin(), f.kinds->end());
    EXPECT_EQ(seen.size(), f.kinds->size()) << f.family;
  }
  EXPECT_EQ(model::kind_name(model::VehicleSpec{model::HalfCarParams{}}), "half_car");
  EXPECT_EQ(road::kind_name(road::Profile{road::Iso8608Road{}}), "iso8608");
}

}  // namespace
}  // namespace ridelab
