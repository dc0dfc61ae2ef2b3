// Golden data from GNU Octave's fuzzy-logic-toolkit with MATLAB's defuzzification
// (tests/golden/generate): the toolkit's examples, fuzzylite's examples that Octave reads, and
// random systems covering every shape, operator, hedge and defuzzifier Octave has.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "support/paths.hpp"

namespace ridelab::fuzzy {
namespace {

struct Golden {
  std::string name;
  std::vector<std::vector<double>> rows;
};

void PrintTo(const Golden& g, std::ostream* os) {
  *os << g.name;
}

std::vector<Golden> load_all() {
  std::vector<Golden> all;
  const auto dir = test::source_path("tests/golden/data");
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".csv") continue;
    Golden g{e.path().stem().string(), {}};
    std::ifstream in(e.path());
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::vector<double> row;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ','))
        row.push_back(std::stod(cell));
      g.rows.push_back(std::move(row));
    }
    all.push_back(std::move(g));
  }
  std::sort(all.begin(), all.end(), [](auto& a, auto& b) { return a.name < b.name; });
  return all;
}

class GoldenTest : public ::testing::TestWithParam<Golden> {};

TEST_P(GoldenTest, MatchesOctaveWithMatlabDefuzzification) {
  const Golden& g = GetParam();
  const Fis fis = read_fis_file(test::source_path("tests/golden/fis/" + g.name + ".fis"));
  const std::size_t n_in = fis.inputs().size(), n_out = fis.outputs().size();
  const std::size_t point_counts[] = {101, 1001};
  ASSERT_FALSE(g.rows.empty());
  for (std::size_t k = 0; k < 2; ++k) {
    EvalOptions opt;
    opt.points = point_counts[k];
    const Engine engine(fis, opt);
    Workspace ws = engine.make_workspace();
    std::vector<double> out(n_out);
    for (std::size_t r = 0; r < g.rows.size(); ++r) {
      const auto& row = g.rows[r];
      ASSERT_EQ(row.size(), n_in + 2 * n_out);
      engine.evaluate(std::span(row).first(n_in), out, ws);
      for (std::size_t j = 0; j < n_out; ++j) {
        const double expected = row[n_in + k * n_out + j];
        const auto& var = fis.outputs()[j];
        // Floating-point agreement: the sample points (linspace) and sums may differ from
        // Octave's in the last bits; scale by the output range.
        const double scale = std::max({1.0, std::fabs(var.min), std::fabs(var.max)});
        const double tol = 1e-11 * scale;
        EXPECT_NEAR(out[j], expected, tol)
            << g.name << " row " << r + 1 << " output " << j + 1 << " points " << opt.points;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Octave, GoldenTest, ::testing::ValuesIn(load_all()),
                         [](const auto& param_info) {
                           std::string n = param_info.param.name;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(Golden, CoversEverySystemKind) {
  const auto all = load_all();
  EXPECT_GE(all.size(), 50u);
  std::set<std::string> seen;
  for (const auto& g : all) {
    const Fis fis = read_fis_file(test::source_path("tests/golden/fis/" + g.name + ".fis"));
    seen.insert(std::string(to_string(fis.defuzz())));
    seen.insert("and:" + std::string(to_string(fis.and_method())));
    seen.insert("or:" + std::string(to_string(fis.or_method())));
    seen.insert("imp:" + std::string(to_string(fis.implication())));
    seen.insert("agg:" + std::string(to_string(fis.aggregation())));
    for (const auto& vs : {fis.inputs(), fis.outputs()})
      for (const auto& v : vs)
        for (const auto& t : v.terms)
          seen.insert("shape:" + std::string(to_string(t.shape)));
    for (const auto& r : fis.rules())
      for (const auto& c : r.antecedents)
        if (c.used() && c.hedge_code) seen.insert("hedge:" + std::to_string(c.hedge_code));
  }
  for (const char* d : {"centroid", "bisector", "mom", "som", "lom", "wtaver", "wtsum"})
    EXPECT_TRUE(seen.count(d)) << d;
  for (const char* s : {"trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf",
                        "psigmf", "pimf", "smf", "zmf", "constant", "linear"})
    EXPECT_TRUE(seen.count(std::string("shape:") + s)) << s;
  for (const char* o : {"min", "prod", "algebraic_product", "bounded_difference",
                        "einstein_product", "hamacher_product", "drastic_product"}) {
    EXPECT_TRUE(seen.count(std::string("and:") + o)) << o;
    EXPECT_TRUE(seen.count(std::string("imp:") + o)) << o;
  }
  for (const char* o : {"max", "sum", "algebraic_sum", "bounded_sum", "einstein_sum",
                        "hamacher_sum", "drastic_sum"}) {
    EXPECT_TRUE(seen.count(std::string("or:") + o)) << o;
    EXPECT_TRUE(seen.count(std::string("agg:") + o)) << o;
  }
  for (int h : {5, 20, 30, 40})
    EXPECT_TRUE(seen.count("hedge:" + std::to_string(h))) << h;
}

}  // namespace
}  // namespace ridelab::fuzzy
