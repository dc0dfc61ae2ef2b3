#pragma once
// A sweep's plan refused (sweep::Plan, parse_sample, Sampler): which part of it and why, in
// words and as data, so that the command line can name its own option for the part
// (cli/sweep_commands.cpp); the library names no option.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace ridelab::sweep {

class PlanError : public std::invalid_argument {
 public:
  /// The varied keys, the sampled keys, the number of samples.
  enum class Part { axes, sampling, samples };
  enum class Kind {
    message,               ///< what() says it all
    key,                   ///< about one sampled key: key(), and detail() what is wrong with it
    samples_without_keys,  ///< a number of samples but no sampled key (part samples)
    keys_without_samples,  ///< sampled keys but no number of samples (part sampling)
    samples_over_grid,     ///< samples() at each of grid_points(): over max_cases() cases
  };

  PlanError(Part part, const std::string& message)
      : std::invalid_argument(message), part_(part), detail_(message) {}
  /// What is wrong with sampled key `key`: what() is "KEY: detail".
  static PlanError about_key(const std::string& key, const std::string& detail);
  /// The number of samples without a sampled key, or sampled keys without a number of samples.
  static PlanError samples_without_keys();
  static PlanError keys_without_samples();
  /// `samples` samples at each of `grid_points` points of the grid would be over `max_cases`.
  static PlanError samples_over_grid(std::size_t samples, std::size_t grid_points,
                                     std::size_t max_cases);

  Part part() const noexcept { return part_; }
  Kind kind() const noexcept { return kind_; }
  const std::string& key() const noexcept { return key_; }
  /// The message without the key (what() for Kind::message).
  const std::string& detail() const noexcept { return detail_; }
  std::size_t samples() const noexcept { return samples_; }
  std::size_t grid_points() const noexcept { return grid_points_; }
  std::size_t max_cases() const noexcept { return max_cases_; }

 private:
  PlanError(Part part, Kind kind, const std::string& message)
      : std::invalid_argument(message), part_(part), kind_(kind) {}
  Part part_;
  Kind kind_ = Kind::message;
  std::string key_, detail_;
  std::size_t samples_ = 0, grid_points_ = 0, max_cases_ = 0;
};

}  // namespace ridelab::sweep
