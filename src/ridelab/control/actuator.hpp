#pragma once
// Between controller and plant: what turns the force a controller demands into the force the
// suspension gets, once per controller sample. This is the interface; each kind is a class of
// its own, in its own file pair, built from its spec by make_actuator() (actuator_spec.hpp, the
// registry of the kinds):
//
// - "ideal" (ideal_actuator.hpp): a force source, exact by default; optionally a lag, a rate
//   limit and a saturation.
// - "semi_active" (semi_active.hpp): a variable damper between body and wheel, which can only
//   dissipate.
// - "piezo" (piezo.hpp): a piezoelectric stack with its force-stroke line, lever, mounting,
//   voltage and current limits and hysteresis.
// - "mr_damper" (mr_damper.hpp): a magnetorheological damper, Spencer et al.'s model driven by
//   the clipped-optimal law.
//
// Every kind but an exact "ideal" one records, per actuator, columns beside the plant's signals
// (columns(); an exact ideal one has none, and costs the run nothing): first the demanded force
// demand_N and at_limit (tracking_columns(): 1 where a limit stopped it giving the demand, which
// the tracking metrics read), then the kind's own.
//
// Sign convention as everywhere (model/plant.hpp): +u on the body, -u on the wheel, so u = -c v
// opposes the relative motion like a passive damper of rate c.
//
// Every kind delivers its force at the sample and the simulator holds it over the period
// (zero-order hold, like the controllers).
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/model/plant.hpp"

namespace ridelab::control {

/// A device model that cannot go on at this motion (a model too stiff to integrate): the
/// simulator reports it with the time as a run that failed.
class ActuatorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The corner's motion at a controller sample: the deflection X1 - X2 from static equilibrium
/// [m] and its rate V1 - V2 [m/s].
struct Motion {
  double deflection_m = 0, velocity_m_per_s = 0;
};

/// One actuator's state and step; one instance per corner of a run.
class Actuator {
 public:
  virtual ~Actuator() = default;
  /// Back to rest (each kind says what its rest is).
  virtual void reset() = 0;
  /// The force [N] delivered over the next sample for a demanded force, given the corner's
  /// motion at the sample and the sample period dt_s.
  virtual double apply(double demanded_N, const Motion& motion, double dt_s) = 0;
  /// The columns a run records for it, named with the corner's prefix ("front_") and described
  /// with `label` ("front actuator", "" for a single corner), in the order record() fills them;
  /// none for a kind that records nothing.
  virtual std::vector<model::SignalInfo> columns(const std::string& prefix,
                                                 const std::string& label) const = 0;
  /// This sample's values of columns() (not called when there are none).
  virtual void record(double* out) const = 0;
  /// A limit stopped it giving the last demand.
  virtual bool limited() const noexcept = 0;
  /// What a divergence of the run most likely means for this device, appended to the
  /// simulator's message ("; ..."), or "" (the default): a stiff piezo stack held over the
  /// controller period says so.
  virtual std::string divergence_note(double controller_rate_hz) const;
  /// The plant gets the demand exactly, whatever the motion (an ideal force source without lag
  /// or limits): the loop's covariances can then be exact (analysis/sampled_covariance.hpp).
  virtual bool transparent() const noexcept { return false; }
};

/// The two columns every recorded kind starts with: `prefix`demand_N and `prefix`at_limit.
std::vector<model::SignalInfo> tracking_columns(const std::string& prefix,
                                                const std::string& label);
/// " (label)", or "" for an empty label: the end of a column's description.
std::string column_label(const std::string& label);

}  // namespace ridelab::control
