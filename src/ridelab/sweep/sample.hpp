#pragma once
// Random sampling of scenario keys for `ridelab sweep` (--sample KEY=DIST, --samples N, --seed S,
// --design random|lhs): every sample reproducible from the seed and its index alone, whatever
// the number of threads (or processes) that run it.
//
// Sample s of key j takes one number u in (0, 1) from a counter-based generator, a SplitMix64
// hash of (seed, s, j): nothing depends on the order in which samples are drawn. With
// --design lhs (Latin hypercube) each key's N samples fall one in each of N equal strata of u,
// the strata in a permutation of its own (Fisher-Yates on the SplitMix64 stream of (seed, j)),
// and u placed at random within its stratum. u goes through the distribution's quantile:
//   uniform(lo, hi)        lo + u (hi - lo)
//   normal(mu, sigma)      mu + sigma Phi^-1(u)              (Boost.Math's quantile)
//   lognormal(mu, sigma)   exp(mu + sigma Phi^-1(u))         (mu, sigma of the logarithm)
//   int(lo, hi)            lo + floor(u (hi - lo + 1)), every integer in [lo, hi] alike
//   choice(a, b, ...)      the floor(u k)-th of the k values, as written
// Numbers are written as the shortest decimal that reads back the same double.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/sweep/plan_error.hpp"

namespace ridelab::sweep {

enum class Distribution { uniform, normal, lognormal, integer, choice };

/// One sampled key, from "KEY=DIST(ARGS)".
struct SampledKey {
  std::string key;
  std::string text;  ///< the distribution as given after '=', blanks trimmed
  Distribution dist = Distribution::uniform;
  double a = 0, b = 0;               ///< lo/hi or mu/sigma
  std::vector<std::string> choices;  ///< choice only
  bool operator==(const SampledKey&) const = default;
};
/// Throws PlanError (part sampling) naming what is wrong: no '=', an empty key, and about the
/// key (PlanError::about_key): an unknown distribution (the message lists them), a wrong number
/// of arguments, a non-number, lo >= hi, sigma <= 0, int bounds that are not integers (or beyond
/// 2^53), an empty choice.
SampledKey parse_sample(const std::string& text);

enum class Design { random, lhs };
/// "random", "lhs".
const std::vector<std::string>& design_names();

/// The sampled keys, how many samples, the seed and the design.
struct Sampling {
  std::vector<SampledKey> keys;
  std::size_t samples = 0;
  std::uint64_t seed = 1;
  Design design = Design::random;
  bool empty() const noexcept { return keys.empty(); }
  bool operator==(const Sampling&) const = default;
};

/// The most samples of one sweep (--samples): a sweep has at most 10^6 cases (sweep::Plan).
inline constexpr std::size_t kMaxSamples = 1'000'000;

/// Draws the samples. Construction precomputes the Latin hypercube's permutations (N per key).
class Sampler {
 public:
  /// Throws PlanError for keys without samples (or samples without keys) and for more than
  /// kMaxSamples samples (part samples).
  explicit Sampler(Sampling s);
  const Sampling& sampling() const noexcept { return s_; }
  /// The u in (0, 1) of sample `s`, key `j`.
  double uniform(std::size_t s, std::size_t j) const;
  /// The value of key `j` in sample `s`, as a scenario override's text.
  std::string value(std::size_t s, std::size_t j) const;
  /// The values a check should read for key `j` before any run: the bounds of a bounded
  /// distribution (uniform, int), every choice, and for normal and lognormal the 0.1 % and
  /// 99.9 % quantiles.
  std::vector<std::string> check_values(std::size_t j) const;

 private:
  std::string at(std::size_t j, double u) const;
  Sampling s_;
  std::vector<std::vector<std::uint32_t>> strata_;  ///< lhs: per key, the stratum of sample s
};

}  // namespace ridelab::sweep
