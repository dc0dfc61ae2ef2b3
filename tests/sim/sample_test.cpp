// Random sampling for sweeps (sweep/sample.hpp) and the summary of a sweep table: each sample
// a function of the seed and its index alone (not of N, the order or the threads), the Latin
// hypercube's one sample per stratum, each distribution's range and moments, the parser's
// messages; the summary against numpy on a table ridelab wrote (tests/golden/sweep_summary.py);
// the CLI's sampled sweep: the same table on 1 and 2 threads, summary.csv and the figures, and
// a resume refused when the sampling differs.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "ridelab/sweep/sample.hpp"
#include "ridelab/sweep/sweep.hpp"
#include "ridelab/text.hpp"
#include "support/paths.hpp"
#include "support/run.hpp"

namespace ridelab::sweep {
namespace {

Sampling sampling(std::vector<std::string> keys, std::size_t n, std::uint64_t seed,
                  Design d = Design::random) {
  Sampling s;
  for (const auto& k : keys)
    s.keys.push_back(parse_sample(k));
  s.samples = n;
  s.seed = seed;
  s.design = d;
  return s;
}

TEST(Sample, EachSampleDependsOnTheSeedAndItsIndexAlone) {
  const Sampler a(sampling({"x=uniform(0,1)", "y=normal(0,1)"}, 10, 42));
  const Sampler b(sampling({"x=uniform(0,1)", "y=normal(0,1)"}, 1000, 42));
  const Sampler c(sampling({"x=uniform(0,1)", "y=normal(0,1)"}, 10, 43));
  for (std::size_t s = 0; s < 10; ++s)
    for (std::size_t j = 0; j < 2; ++j) {
      EXPECT_EQ(a.value(s, j), b.value(s, j));  // not on N
      EXPECT_EQ(a.value(s, j), a.value(s, j));  // nor on the order asked
      EXPECT_NE(a.value(s, j), c.value(s, j));  // on the seed
    }
  EXPECT_NE(a.value(0, 0), a.value(1, 0));
  EXPECT_NE(a.uniform(0, 0), a.uniform(0, 1));  // keys are independent streams
}

TEST(Sample, LatinHypercubePutsOneSampleInEachStratum) {
  const std::size_t n = 257;
  const Sampler s(sampling({"a=uniform(0,1)", "b=uniform(0,1)", "c=int(1,3)"}, n, 5, Design::lhs));
  for (std::size_t j = 0; j < 3; ++j) {
    std::vector<int> hits(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = s.uniform(i, j);
      ASSERT_GT(u, 0);
      ASSERT_LT(u, 1);
      ++hits[static_cast<std::size_t>(u * static_cast<double>(n))];
    }
    EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) << j;
  }
  // the keys' permutations differ
  std::size_t same = 0;
  for (std::size_t i = 0; i < n; ++i)
    same += static_cast<std::size_t>(s.uniform(i, 0) * n) ==
            static_cast<std::size_t>(s.uniform(i, 1) * n);
  EXPECT_LT(same, 10u);
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
double sd(const std::vector<double>& v) {
  const double m = mean(v);
  double ss = 0;
  for (double x : v)
    ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

TEST(Sample, EachDistributionHasItsRangeAndMoments) {
  const std::size_t n = 20000;  // fixed seed: the same numbers every run
  const Sampler s(sampling({"u=uniform(2,5)", "n=normal(10,2)", "l=lognormal(1,0.5)", "i=int(-2,3)",
                            "c=choice(a, \"b c\" ,d)"},
                           n, 11));
  std::vector<double> u, g, l;
  std::set<std::string> ints, choices;
  std::vector<int> int_count(6, 0);
  for (std::size_t k = 0; k < n; ++k) {
    u.push_back(std::stod(s.value(k, 0)));
    g.push_back(std::stod(s.value(k, 1)));
    l.push_back(std::log(std::stod(s.value(k, 2))));
    const std::string iv = s.value(k, 3);
    ints.insert(iv);
    ++int_count[static_cast<std::size_t>(std::stoi(iv) + 2)];
    choices.insert(s.value(k, 4));
  }
  EXPECT_GE(*std::min_element(u.begin(), u.end()), 2);
  EXPECT_LE(*std::max_element(u.begin(), u.end()), 5);
  EXPECT_NEAR(mean(u), 3.5, 0.03);
  EXPECT_NEAR(sd(u), 3 / std::sqrt(12.0), 0.02);
  EXPECT_NEAR(mean(g), 10, 0.05);
  EXPECT_NEAR(sd(g), 2, 0.04);
  EXPECT_NEAR(mean(l), 1, 0.02);  // mu and sigma of the logarithm
  EXPECT_NEAR(sd(l), 0.5, 0.01);
  EXPECT_EQ(ints, (std::set<std::string>{"-2", "-1", "0", "1", "2", "3"}));  // both ends in
  for (int c : int_count)
    EXPECT_NEAR(c, n / 6.0, 0.05 * n / 6.0);
  EXPECT_EQ(choices, (std::set<std::string>{"a", "\"b c\"", "d"}));
  // numbers read back exactly
  EXPECT_EQ(shortest_number(0.1), "0.1");
  EXPECT_EQ(std::stod(s.value(3, 1)), std::stod(shortest_number(std::stod(s.value(3, 1)))));
  // what a check reads before the runs
  EXPECT_EQ(s.check_values(0), (std::vector<std::string>{"2", "5"}));
  EXPECT_EQ(s.check_values(3), (std::vector<std::string>{"-2", "3"}));
  EXPECT_EQ(s.check_values(4).size(), 3u);
}

TEST(Sample, BadDistributionsAreNamed) {
  const std::pair<const char*, const char*> bad[] = {
      {"x", "expected KEY=DIST(...)"},
      {"=uniform(0,1)", "the key is empty"},
      {"x=uniform(1,0)", "needs lo < hi"},
      {"x=uniform(0)", "takes 2 numbers"},
      {"x=uniform(0,a)", "'a' is not a finite number"},
      {"x=normal(0,0)", "needs sigma > 0"},
      {"x=lognormal(0,-1)", "needs sigma > 0"},
      {"x=lognormal(700,1)", "overflows"},
      {"x=int(0.5,3)", "takes whole numbers"},
      {"x=int(3,1)", "needs lo <= hi"},
      {"x=choice()", "needs values"},
      {"x=gauss(0,1)", "'gauss' is not a distribution; expected uniform(lo,hi)"},
      {"x=uniform", "is not a distribution"},
  };
  for (const auto& [text, needle] : bad) {
    try {
      parse_sample(text);
      ADD_FAILURE() << text << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << text << ": " << e.what();
    }
  }
  EXPECT_THROW(Sampler(sampling({"x=uniform(0,1)"}, 0, 1)), std::invalid_argument);
}

TEST(Sweep, SummaryMatchesNumpy) {
  const auto rows = summarize(test::source_path("tests/golden/sweep/sampled_sweep.csv"), 3);
  std::ifstream golden(test::source_path("tests/golden/sweep/summary_numpy.csv"));
  std::string line;
  std::getline(golden, line);
  std::size_t k = 0, compared = 0;
  while (std::getline(golden, line)) {
    std::stringstream ls(line);
    std::vector<std::string> f;
    for (std::string x; std::getline(ls, x, ',');)
      f.push_back(x);
    ASSERT_LT(k, rows.size());
    const SummaryRow& r = rows[k++];
    ASSERT_EQ(r.controller, f[0]);
    ASSERT_EQ(r.metric, f[1]);
    EXPECT_EQ(r.stats.n, std::stoul(f[2])) << r.controller << " " << r.metric;
    EXPECT_EQ(r.stats.missing, std::stoul(f[3])) << r.controller << " " << r.metric;
    const double mine[] = {r.stats.mean, r.stats.std, r.stats.p5,  r.stats.p50,
                           r.stats.p95,  r.stats.p99, r.stats.min, r.stats.max};
    for (std::size_t i = 0; i < 8; ++i) {
      const double want = f[4 + i] == "nan" ? NAN : std::stod(f[4 + i]);
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(mine[i])) << r.metric;
        continue;
      }
      EXPECT_NEAR(mine[i], want, 1e-12 * std::max(1.0, std::fabs(want)))
          << r.controller << " " << r.metric << " statistic " << i;
      ++compared;
    }
  }
  EXPECT_EQ(k, rows.size());
  EXPECT_GT(compared, 1000u);
  // the failed row is left out: pid has 39 runs
  for (const SummaryRow& r : rows)
    if (r.controller == "pid" && r.metric == "iso2631_aw_m_s2") EXPECT_EQ(r.stats.n, 39u);
  // percentile as numpy's linear rule, by hand
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 50), 2.5);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 99), 3.97);
  EXPECT_DOUBLE_EQ(percentile({7}, 5), 7);
}

std::string slurp(const std::filesystem::path& p) {
  std::stringstream s;
  s << std::ifstream(p, std::ios::binary).rdbuf();
  return s.str();
}

TEST(SweepCli, SampledSweepIsTheSameOnAnyThreadsAndWritesItsSummary) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_sample_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const std::string common =
      "sweep data/paper.toml --vary simulation.duration_s=1,2 --sample "
      "'vehicle.body_mass_kg=uniform(400,600)' --sample 'controllers.pid.kp=int(500,5000)' "
      "--samples 6 --seed 9 --design lhs";
  const auto one = test::run(common + " --threads 1 --no-figures --out " + (dir / "a").string());
  ASSERT_EQ(one.code, 0) << one.err;
  const auto two = test::run(common + " --threads 2 --out " + (dir / "b").string());
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(slurp(dir / "a" / "sweep.csv"), slurp(dir / "b" / "sweep.csv"));
  EXPECT_EQ(slurp(dir / "a" / "summary.csv"), slurp(dir / "b" / "summary.csv"));
  const std::string table = slurp(dir / "a" / "sweep.csv");
  EXPECT_EQ(
      table.substr(0, table.find('\n')).substr(0, 85),
      "case,simulation.duration_s,vehicle.body_mass_kg,controllers.pid.kp,controller,status,");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 1 + 2 * 6 * 3);  // 12 cases x 3
  // the terminal summary and the figures
  EXPECT_NE(two.out.find("Summary over 12 cases (2 grid points x 6 samples)"), std::string::npos)
      << two.out;
  EXPECT_NE(two.out.find("floor_peak_g"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "b" / "figures" / "distribution_iso2631_aw_m_s2.gp"));
  EXPECT_FALSE(std::filesystem::exists(dir / "a" / "figures"));
  // a resume with another seed is another sweep
  const auto other = test::run(
      "sweep data/paper.toml --vary simulation.duration_s=1,2 --sample "
      "'vehicle.body_mass_kg=uniform(400,600)' --sample "
      "'controllers.pid.kp=int(500,5000)' --samples 6 --seed 10 --design lhs --resume "
      "--out " +
      (dir / "a").string());
  EXPECT_EQ(other.code, 2) << other.err;
  EXPECT_NE(other.err.find("holds another sweep: it sampled 6 samples, seed 9"), std::string::npos)
      << other.out << other.err;
  std::filesystem::remove_all(dir);
}

TEST(SweepCli, SamplingErrorsExitTwo) {
  const std::pair<std::string, std::string> bad[] = {
      {"sweep data/paper.toml --samples 5", "needs --vary KEY=V1,V2,... or --sample"},
      {"sweep data/paper.toml --sample 'vehicle.body_mass_kg=uniform(400,600)'",
       "--sample needs --samples N"},
      {"sweep data/paper.toml --sample 'vehicle.body_mass_kg=beta(1,2)' --samples 3",
       "'beta' is not a distribution"},
      {"sweep data/paper.toml --sample 'vehicle.body_mass_kg=uniform(-100,600)' --samples 3",
       "(a value the sampling can give: vehicle.body_mass_kg=-100)"},
      {"sweep data/paper.toml --vary vehicle.body_mass_kg=400 --sample "
       "'vehicle.body_mass_kg=uniform(400,600)' --samples 3",
       "is sampled twice, or both varied and sampled"},
      {"sweep data/paper.toml --sample 'vehicle.body_mass_kg=uniform(400,600)' --samples 3 "
       "--design sobol",
       "--design"},
  };
  for (const auto& [args, needle] : bad) {
    const auto r = test::run(args + " --out /tmp/ridelab_sample_bad_" + std::to_string(::getpid()));
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
  }
}

}  // namespace
}  // namespace ridelab::sweep
