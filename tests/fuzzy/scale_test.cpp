// scaled_fis (fuzzy/scale.hpp): the folded FIS computes k * F(s * u) for every shape, Mamdani and
// Sugeno, positive and negative scales, up to rounding; and stays a FIS MATLAB's reader takes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/fuzzy/scale.hpp"
#include "support/paths.hpp"

namespace ridelab::fuzzy {
namespace {

// The golden set's systems (every shape and operator of MATLAB's toolbox), each folded with
// scales of both signs, evaluated at random physical inputs against k * F(s * u).
TEST(ScaledFis, ComputesTheScaledSystemForEveryShapeAndSign) {
  std::mt19937_64 rng(7);
  std::size_t systems = 0, points = 0, mirrored_terms = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(test::source_path("tests/golden/fis"))) {
    if (entry.path().extension() != ".fis") continue;
    const Fis f = read_fis_file(entry.path().string());
    // mom, som and lom test sample values for equality with the maximum: on a set with a
    // plateau, rounding in the last bit decides which samples tie, and the answer may jump
    // anywhere on it; they are not compared here.
    // The bisector picks the sample where the area is halved: rounding may move it by one.
    const bool ties =
        f.type() == FisType::mamdani &&
        (f.defuzz() == Defuzz::mom || f.defuzz() == Defuzz::som || f.defuzz() == Defuzz::lom);
    const bool picks = f.type() == FisType::mamdani && f.defuzz() == Defuzz::bisector;
    for (const int sign : {1, -1}) {
      std::vector<double> s, k;
      std::uniform_real_distribution<double> mag(0.01, 100.0);
      for (std::size_t i = 0; i < f.inputs().size(); ++i)
        s.push_back((i % 2 == 0 ? sign : 1) * mag(rng));
      for (std::size_t j = 0; j < f.outputs().size(); ++j)
        k.push_back(sign * mag(rng));
      std::vector<double> b;  // an offset on the negative pass (not on a wtsum Sugeno)
      for (std::size_t j = 0; j < f.outputs().size(); ++j)
        b.push_back(sign < 0 && f.defuzz() != Defuzz::wtsum ? mag(rng) - 50 : 0.0);
      const Fis g = scaled_fis(f, s, k, b);
      if (sign < 0)
        for (std::size_t i = 0; i < f.inputs().size(); i += 2)
          mirrored_terms += f.inputs()[i].terms.size();
      // MATLAB's and Octave's readers take what write_fis writes: ridelab's reads it back equal
      EXPECT_EQ(parse_fis(write_fis(g)), g) << entry.path();
      const Engine ef(f), eg(g);
      Workspace wf = ef.make_workspace(), wg = eg.make_workspace();
      std::vector<double> x(f.inputs().size()), u(x.size()), yf(f.outputs().size()), yg(yf.size());
      for (int n = 0; n < 200; ++n) {
        for (std::size_t i = 0; i < x.size(); ++i) {
          const auto& v = f.inputs()[i];
          x[i] = std::uniform_real_distribution<double>(v.min, v.max)(rng);
          u[i] = x[i] / s[i];
        }
        ef.evaluate(x, yf, wf);
        eg.evaluate(u, yg, wg);
        for (std::size_t j = 0; j < yf.size(); ++j) {
          if (ties) continue;
          const auto& v = f.outputs()[j];
          const double range = std::fabs(k[j]) * (v.max - v.min);
          EXPECT_NEAR(yg[j], k[j] * yf[j] + b[j], (picks ? 1.0 / 100 + 1e-9 : 1e-9) * range)
              << entry.path() << " output " << j << " sign " << sign << " at point " << n;
        }
        ++points;
      }
    }
    ++systems;
  }
  EXPECT_GE(systems, 50u);
  EXPECT_GT(mirrored_terms, 0u);
  RecordProperty("points", static_cast<int>(points));
}

TEST(ScaledFis, RefusesAZeroScaleOrTheWrongCount) {
  const Fis f = read_fis_file(test::source_path("data/paper.fis"));
  const std::vector<double> ones = {1, 1, 1}, one = {1};
  EXPECT_THROW(scaled_fis(f, std::vector<double>{1, 0, 1}, one), FisError);
  EXPECT_THROW(scaled_fis(f, std::vector<double>{1, NAN, 1}, one), FisError);
  EXPECT_THROW(scaled_fis(f, std::vector<double>{1, 1}, one), FisError);
  EXPECT_THROW(scaled_fis(f, ones, std::vector<double>{}), FisError);
  EXPECT_THROW(scaled_fis(f, ones, one, std::vector<double>{1, 2}), FisError);
  EXPECT_EQ(scaled_fis(f, ones, one), f);  // unit scales change nothing, bit for bit
}

}  // namespace
}  // namespace ridelab::fuzzy
