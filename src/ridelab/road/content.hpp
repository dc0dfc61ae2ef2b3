#pragma once
// The highest significant frequency in time of a road profile as it is driven: what a simulation
// must resolve (sim/resolution.hpp compares it with the step and the controller rate).
//   sine      its frequency_hz
//   iso8608   n_max (its shortest wavelength's spatial frequency) x speed_m_per_s
//   bump      speed_m_per_s / length_m (one full cosine period over the bump)
//   pothole   speed_m_per_s / (2 edge_m) (each half-cosine edge is half a period)
//   speed_bump speed_m_per_s / (2 ramp_m), the same for its ramps
//   ramp      1 / (2 duration_s), the rise taken as half a period
//   csv       1 / (2 spacing): the Nyquist frequency of its median row spacing in time (x_m rows
//             spacing / speed_m_per_s); the median, so that a few close rows (a sharp edge) do
//             not stand for the whole table
//   step      none (0): a jump in height, acting through the tyre spring only, is met exactly
//             by any step at the sample it falls on
#include <string>

#include "ridelab/road/profile.hpp"

namespace ridelab::road {

struct Content {
  double highest_hz = 0;  ///< 0: the kind has no band to resolve (a step)
  std::string key;        ///< the [road] key it is read from, for messages ("frequency_hz")
  std::string what;       ///< how it arises, for messages ("the sine's frequency")
};

/// The highest significant frequency of `p` (see above). `p` is validated (validate()).
Content content(const Profile& p);

/// What to change in [road] so that the content stays at or below `limit_hz`: "road.X <= v" /
/// "road.X >= v" alternatives joined by ", or " (for a csv: resampling the file), without the
/// simulation's own remedies. Empty for a kind without a band.
std::string content_remedies(const Profile& p, double limit_hz);

}  // namespace ridelab::road
