#include "ridelab/sweep/sample.hpp"

#include <algorithm>
#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <charconv>
#include <cmath>

#include "ridelab/text.hpp"

namespace ridelab::sweep {
namespace {

std::uint64_t splitmix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A double in (0, 1) from 64 bits: the top 53 bits, offset by half a step (never 0 or 1).
double unit(std::uint64_t bits) {
  return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53;
}

// The hash of (seed, a, b, c): each part mixed in turn.
std::uint64_t hash(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  return splitmix(splitmix(splitmix(splitmix(seed) ^ a) ^ b) ^ c);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

double number(const std::string& text, const std::string& what) {
  const std::string t = trim(text);
  double v = 0;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v))
    throw std::invalid_argument(what + ": '" + t + "' is not a finite number");
  return v;
}

}  // namespace

const std::vector<std::string>& design_names() {
  static const std::vector<std::string> names = {"random", "lhs"};
  return names;
}

SampledKey parse_sample(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw PlanError(PlanError::Part::sampling, "'" + text +
                                                   "': expected KEY=DIST(...), e.g. "
                                                   "vehicle.body_mass_kg=uniform(400,600)");
  SampledKey k;
  k.key = trim(text.substr(0, eq));
  if (k.key.empty()) throw PlanError(PlanError::Part::sampling, "'" + text + "': the key is empty");
  k.text = trim(text.substr(eq + 1));
  const std::string& d = k.text;
  const auto open = d.find('(');
  // what is wrong with the key's distribution (the command line names its option)
  const auto bad = [&k](const std::string& what) { return PlanError::about_key(k.key, what); };
  const auto num = [&bad](const std::string& t, const std::string& what) {
    try {
      return number(t, what);
    } catch (const std::invalid_argument& e) {
      throw bad(e.what());
    }
  };
  const char* kinds =
      "uniform(lo,hi), normal(mu,sigma), lognormal(mu,sigma), int(lo,hi) or "
      "choice(a,b,...)";
  if (open == std::string::npos || d.back() != ')')
    throw bad("'" + d + "' is not a distribution; expected " + kinds);
  const std::string name = trim(d.substr(0, open));
  std::vector<std::string> args;
  {
    std::string cur;
    bool quoted = false;
    const std::string inner = d.substr(open + 1, d.size() - open - 2);
    for (std::size_t i = 0; i <= inner.size(); ++i) {
      const char c = i < inner.size() ? inner[i] : ',';
      if (c == '"' && i < inner.size()) quoted = !quoted;
      if (c == ',' && !quoted) {
        args.push_back(trim(cur));
        cur.clear();
      } else {
        cur += c;
      }
    }
  }
  const auto want = [&](std::size_t n) {
    if (args.size() != n ||
        std::any_of(args.begin(), args.end(), [](auto& a) { return a.empty(); }))
      throw bad(name + "(...) takes " + std::to_string(n) + " numbers, got '" + d + "'");
  };
  if (name == "uniform") {
    k.dist = Distribution::uniform;
    want(2);
    k.a = num(args[0], "lo");
    k.b = num(args[1], "hi");
    if (!(k.a < k.b)) throw bad("uniform(lo,hi) needs lo < hi, got '" + d + "'");
  } else if (name == "normal" || name == "lognormal") {
    k.dist = name == "normal" ? Distribution::normal : Distribution::lognormal;
    want(2);
    k.a = num(args[0], "mu");
    k.b = num(args[1], "sigma");
    if (!(k.b > 0)) throw bad(name + "(mu,sigma) needs sigma > 0, got '" + d + "'");
    if (k.dist == Distribution::lognormal && std::fabs(k.a) + 8 * k.b > 700)
      throw bad(
          "lognormal(mu,sigma) with |mu| + 8 sigma > 700 "
          "overflows a double; mu and sigma are those of the "
          "logarithm");
  } else if (name == "int") {
    k.dist = Distribution::integer;
    want(2);
    k.a = num(args[0], "lo");
    k.b = num(args[1], "hi");
    const auto integral = [](double v) { return std::floor(v) == v && std::fabs(v) <= 0x1p53; };
    if (!integral(k.a) || !integral(k.b))
      throw bad("int(lo,hi) takes whole numbers (at most 2^53), got '" + d + "'");
    if (!(k.a <= k.b)) throw bad("int(lo,hi) needs lo <= hi, got '" + d + "'");
  } else if (name == "choice") {
    k.dist = Distribution::choice;
    if (args.empty() || std::any_of(args.begin(), args.end(), [](auto& a) { return a.empty(); }))
      throw bad("choice(a,b,...) needs values, got '" + d + "'");
    k.choices = args;
  } else {
    throw bad("'" + name + "' is not a distribution; expected " + kinds);
  }
  return k;
}

Sampler::Sampler(Sampling s) : s_(std::move(s)) {
  if (s_.keys.empty() != (s_.samples == 0))
    throw s_.keys.empty() ? PlanError::samples_without_keys() : PlanError::keys_without_samples();
  if (s_.samples > kMaxSamples)
    throw PlanError(PlanError::Part::samples, "at most " + std::to_string(kMaxSamples) +
                                                  " (the cases of one sweep), got " +
                                                  std::to_string(s_.samples));
  if (s_.design != Design::lhs) return;
  const std::size_t n = s_.samples;
  strata_.resize(s_.keys.size());
  for (std::size_t j = 0; j < s_.keys.size(); ++j) {
    auto& p = strata_[j];
    p.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      p[i] = static_cast<std::uint32_t>(i);
    // Fisher-Yates on the stream of (seed, key j)
    std::uint64_t state = hash(s_.seed, 0x6c6873ull /* "lhs" */, j, 0);
    for (std::size_t i = n; i > 1; --i) {
      state = splitmix(state);
      const auto r = static_cast<std::size_t>(state % i);  // bias below i / 2^64: none to speak of
      std::swap(p[i - 1], p[r]);
    }
  }
}

double Sampler::uniform(std::size_t s, std::size_t j) const {
  const double u = unit(hash(s_.seed, s, j, 1));
  if (s_.design == Design::random) return u;
  // (N - 1 + u) / N can round to 1: kept strictly inside (0, 1) for the quantiles
  return std::min((static_cast<double>(strata_[j][s]) + u) / static_cast<double>(s_.samples),
                  0x1.fffffffffffffp-1);
}

std::string Sampler::at(std::size_t j, double u) const {
  const SampledKey& k = s_.keys[j];
  switch (k.dist) {
    case Distribution::uniform:
      return shortest_number(std::min(k.b, k.a + u * (k.b - k.a)));
    case Distribution::normal:
      return shortest_number(boost::math::quantile(boost::math::normal(k.a, k.b), u));
    case Distribution::lognormal:
      return shortest_number(boost::math::quantile(boost::math::lognormal(k.a, k.b), u));
    case Distribution::integer: {
      const double span = k.b - k.a + 1;
      return shortest_number(std::min(k.b, k.a + std::floor(u * span)));
    }
    case Distribution::choice: {
      const auto n = k.choices.size();
      const auto i = std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)));
      return k.choices[i];
    }
  }
  return "";
}

std::string Sampler::value(std::size_t s, std::size_t j) const {
  return at(j, uniform(s, j));
}

std::vector<std::string> Sampler::check_values(std::size_t j) const {
  const SampledKey& k = s_.keys[j];
  switch (k.dist) {
    case Distribution::uniform:
    case Distribution::integer:
      return {shortest_number(k.a), shortest_number(k.b)};
    case Distribution::normal:
    case Distribution::lognormal:
      return {at(j, 0.001), at(j, 0.999)};
    case Distribution::choice:
      return k.choices;
  }
  return {};
}

}  // namespace ridelab::sweep
