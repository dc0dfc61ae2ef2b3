#pragma once
// How Table 2's peaks are read off a run, where the paper's own tooling may have differed from
// the exact trace ([metrics] table2_record_step_s and table2_acceleration; `ridelab fit`'s
// measure.record_step_s and measure.acceleration): the trace every `record_step_s` (rounded to a
// whole number of controller periods, at least one; 0: every controller sample), and the
// relative acceleration as simulated ("exact") or as a Derivative block or numerical
// differentiation of the recorded relative velocity gives it: "backward" (v_k - v_k-1) / h or
// "central" (v_k+1 - v_k-1) / (2 h), the system at rest before t = 0.
#include <array>
#include <cstddef>
#include <span>
#include <string>

#include "ridelab/metrics/peaks.hpp"

namespace ridelab::metrics {

struct Table2Reading {
  double record_step_s = 0;
  std::string acceleration = "exact";  ///< exact, backward or central
};

/// Every how many controller samples the trace is read: record_step_s in whole periods, >= 1.
std::size_t recorded_every(const Table2Reading& r, double controller_rate_hz);

/// The peaks of deflection, velocity and acceleration (one value per controller sample each) as
/// `r` reads them.
std::array<Peaks, 3> table2_peaks(std::span<const double> deflection,
                                  std::span<const double> velocity,
                                  std::span<const double> acceleration, double controller_rate_hz,
                                  const Table2Reading& r);

}  // namespace ridelab::metrics
