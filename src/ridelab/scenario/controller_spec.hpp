#pragma once
// The controllers a scenario compares: one spec per kind, each holding only what its kind
// reads from a [[controllers]] table. The kinds are registered once (controller_kinds.cpp:
// name, reader, builder); a new kind is a spec here, one alternative of ControllerParams and
// one line in that table.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "ridelab/codegen/codegen.hpp"
#include "ridelab/control/add.hpp"
#include "ridelab/control/controller.hpp"
#include "ridelab/control/fuzzy_c.hpp"
#include "ridelab/control/hybrid.hpp"
#include "ridelab/control/lqr.hpp"
#include "ridelab/control/mpc.hpp"
#include "ridelab/control/skyhook.hpp"
#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/fis.hpp"
#include "ridelab/model/plant.hpp"
#include "ridelab/road/profile.hpp"

namespace ridelab::scenario {

/// kind = "passive": no keys of its own.
struct PassiveSpec {};
/// kind = "pid": kp, ki, kd, derivative_filter_hz, output_limit_N, anti_windup.
struct PidSpec {
  control::PidGains gains;
};
/// kind = "fuzzy": fis (resolved against the scenario's folder), centroid, points,
/// out_of_range, inputs, input_scale, output_scale, mf_warp.
struct FuzzySpec {
  std::string fis_path;
  fuzzy::EvalOptions eval;
  control::FuzzyMapping mapping;
  /// Per input variable, an exponent that moves its terms' breakpoints (x -> sign(x) |x|^p on
  /// the range scaled to [-1, 1]; order and ends kept). Tuning uses it.
  std::vector<std::pair<std::string, double>> mf_warp;
  /// states_from: the lqr controller (read before this one) whose design states follow the
  /// signals as the FIS's inputs (control::FuzzyMapping::design), and its spec, copied when the
  /// scenario is read; the law is designed for the run's plant when the controller is built.
  std::string states_from;
  std::optional<control::LqrSpec> states_design;
};
/// kind = "blend": the fuzzy keys, the pid keys, weight (or weight_small and weight_large),
/// schedule_m.
struct BlendSpec {
  FuzzySpec fuzzy;
  control::PidGains pid;
  control::BlendWeights weights;
};
/// kind = "fuzzy_pid": fis, centroid, points, out_of_range, the pid keys (the base gains),
/// kp_range, ki_range, kd_range, input_scale.
struct FuzzyPidSpec {
  std::string fis_path;
  fuzzy::EvalOptions eval;
  control::PidGains pid;
  control::GainSchedule schedule;
};

/// kind = "skyhook": sky_damping_N_s_per_m (required), ground_damping_N_s_per_m and
/// passive_damping_N_s_per_m (default 0): skyhook, groundhook or the hybrid (control/skyhook.hpp).
struct SkyhookSpec {
  control::SkyhookGains gains;
};
/// kind = "add": damping_min_N_s_per_m, damping_max_N_s_per_m (both required): acceleration-
/// driven damping (control/add.hpp).
struct AddSpec {
  control::AddGains gains;
};

/// kind = "lqr": q_accel, q_travel, q_tyre, r_force, weighting ("none" or "wk"), measure
/// ("full_state" or "estimated"; estimated also reads deflection_noise_m,
/// acceleration_noise_m_s2, measure_wheel_acceleration): LQR or LQG over the whole plant, one
/// MIMO gain for all its actuators (control/lqr.hpp).
struct LqrSpec {
  control::LqrSpec design;
};

/// kind = "fuzzy_c": the fuzzy keys (out_of_range "clamp" only: the generated code clamps), scalar
/// ("double", "float", "q15" or "q31"; default "q15") and table ([N1, N2, ...], one grid size
/// >= 2 per FIS input; absent = the inference itself): the warped FIS evaluated by the C code
/// `ridelab fis codegen` writes for these options (control/fuzzy_c.hpp).
struct FuzzyCSpec {
  FuzzySpec fuzzy;
  codegen::Scalar scalar = codegen::Scalar::q15;
  std::vector<std::size_t> table;  ///< grid points per FIS input; empty = the inference itself
};

/// In the order of ControllerParams' alternatives.
/// kind = "mpc": the lqr keys (its cost and measure) and horizon; its constraints are the
/// scenario's [actuator]'s (control/mpc.hpp).
struct MpcSpec {
  control::MpcSpec design;
};

enum class ControllerKind {
  passive,
  pid,
  fuzzy,
  blend,
  fuzzy_pid,
  skyhook,
  add,
  lqr,
  fuzzy_c,
  mpc
};
using ControllerParams = std::variant<PassiveSpec, PidSpec, FuzzySpec, BlendSpec, FuzzyPidSpec,
                                      SkyhookSpec, AddSpec, LqrSpec, FuzzyCSpec, MpcSpec>;

struct ControllerSpec {
  std::string name;
  ControllerParams params;
  ControllerKind kind() const noexcept { return static_cast<ControllerKind>(params.index()); }
};

/// Every controller kind's name, in ControllerKind's order ("passive", "pid", ...).
const std::vector<std::string>& controller_kinds();
std::string kind_name(ControllerKind k);

/// The .fis file a spec reads ("" for the kinds without one).
std::string fis_path(const ControllerSpec& spec);
/// A fuzzy, blend or fuzzy_c controller's fuzzy part: its FIS, mapping and evaluation (nullptr
/// for the other kinds).
const FuzzySpec* fuzzy_part(const ControllerSpec& spec);
FuzzySpec* fuzzy_part(ControllerSpec& spec);
/// The input_scale array of a fuzzy, blend, fuzzy_pid or fuzzy_c spec (nullptr for the others).
const std::vector<double>* input_scale(const ControllerSpec& spec);

/// Builds the controller a spec describes (reads its .fis). Throws FisError for a bad .fis and
/// FieldError when the .fis or a value does not fit the controller (read_scenario has checked
/// both for the specs it returns).
/// What a controller over the whole plant (lqr) is designed for; the single-corner kinds need
/// none of it.
struct BuildContext {
  const model::Plant* plant = nullptr;
  std::size_t actuator = 0;  ///< which actuator this instance drives
  double controller_rate_hz = 1000;
  /// The road velocity's intensity an estimator assumes (design_road_intensity).
  double road_intensity_m2_s3 = 0;
  /// Where the instances of one run share their LQR law (designed once); may be null.
  std::weak_ptr<const control::LqrLaw>* lqr_cache = nullptr;
  /// The run's actuator: an mpc controller's constraints (may be null: none).
  const control::ActuatorSpec* actuator_spec = nullptr;
  /// Where the instances of one run share their MPC law (designed once); may be null.
  std::weak_ptr<const control::MpcLaw>* mpc_cache = nullptr;
};
std::unique_ptr<control::Controller> make_controller(const ControllerSpec& spec,
                                                     const BuildContext& context = {});

/// The white road velocity's two-sided intensity for a scenario's road: an ISO 8608 road's own
/// (its class at its speed), else class C at `speed_m_per_s` (20 m/s when 0): what an LQG
/// estimator takes as process noise.
double design_road_intensity(const road::Profile& road, double speed_m_per_s);

/// The FIS of a fuzzy (or blend's or fuzzy_c's) spec with its mf_warp applied (throws FisError for
/// a bad .fis, FieldError "mf_warp" naming an unknown variable).
fuzzy::Fis warped_fis(const FuzzySpec& spec);

}  // namespace ridelab::scenario
