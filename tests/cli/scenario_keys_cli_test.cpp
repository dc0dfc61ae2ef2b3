// `ridelab scenario keys`: the table a person reads fits 100 columns, --kind filters to one
// table or kind (with its table's common keys), --format csv and json for programs, and an
// unknown kind or format is exit 2 with the valid ones.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "nlohmann/json.hpp"
#include "support/run.hpp"

namespace {

using ridelab::test::run;

TEST(ScenarioKeysCli, TableFitsOneHundredColumnsAndFiltersByKind) {
  const auto all = run("scenario keys");
  ASSERT_EQ(all.code, 0) << all.err;
  std::istringstream lines(all.out);
  std::size_t n = 0;
  for (std::string line; std::getline(lines, line); ++n)
    EXPECT_LE(line.size(), 100u) << line;
  EXPECT_GT(n, 300u);
  EXPECT_NE(all.out.find("[actuator] kind = \"ideal\""), std::string::npos);
  EXPECT_NE(all.out.find("rate_limit_N_per_s"), std::string::npos);

  const auto piezo = run("scenario keys --kind piezo");
  ASSERT_EQ(piezo.code, 0) << piezo.err;
  EXPECT_NE(piezo.out.find("[actuator]\n"), std::string::npos) << piezo.out;  // its `kind`
  EXPECT_NE(piezo.out.find("[actuator] kind = \"piezo\""), std::string::npos);
  EXPECT_NE(piezo.out.find("blocked_force_N"), std::string::npos);
  EXPECT_EQ(piezo.out.find("rate_limit_N_per_s"), std::string::npos);
  EXPECT_EQ(piezo.out.find("[road]"), std::string::npos);

  const auto iso = run("scenario keys --kind iso8608 --format csv");
  ASSERT_EQ(iso.code, 0) << iso.err;
  EXPECT_EQ(iso.out.rfind("table,kind_key,kind,key,type,unit,default,range,required,", 0), 0u);
  EXPECT_NE(iso.out.find("road,kind,iso8608,n_max,number,cycle/m,2.83,> n_min,false,,"),
            std::string::npos)
      << iso.out;

  const auto table = run("scenario keys --kind vehicle.front --format json");
  ASSERT_EQ(table.code, 0) << table.err;
  const auto j = nlohmann::json::parse(table.out);
  ASSERT_EQ(j.size(), 6u);
  EXPECT_EQ(j[0]["key"], "axle_to_cg_m");
  EXPECT_EQ(j[0]["unit"], "m");
  EXPECT_EQ(j[0]["required"], true);
}

TEST(ScenarioKeysCli, UnknownKindIsExit2WithTheKinds) {
  const auto r = run("scenario keys --kind nonsense");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("--kind: 'nonsense' is not a table or kind of a scenario; expected one of "
                       "simulation, vehicle, "),
            std::string::npos)
      << r.err;
  for (const char* kind : {"piezo", "iso8608", "half_car", "fuzzy_pid", "vehicle.front"})
    EXPECT_NE(r.err.find(kind), std::string::npos) << kind;
  const auto f = run("scenario keys --format yaml");
  EXPECT_EQ(f.code, 2) << f.err;
}

}  // namespace
