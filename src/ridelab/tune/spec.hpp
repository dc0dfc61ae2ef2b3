#pragma once
// What a tune is asked: the scenario, its controller, the variables with their bounds, the
// objectives and constraints, and the optimiser's options.
#include <string>
#include <vector>

#include "ridelab/scenario/scenario.hpp"
#include "ridelab/tune/objective.hpp"
#include "ridelab/tune/optimise.hpp"

namespace ridelab::tune {

/// "KEY=LO:HI": a key of the controller's [[controllers]] table (kp, weight_small,
/// output_scale, mf_warp.deflection, input_scale.0 for the first element of an array, ...).
struct Variable {
  std::string key;
  double lo = 0, hi = 0;
};
/// Throws std::invalid_argument, the setting spelled "var" by `spelling`.
Variable parse_variable(const std::string& text, const Spelling& spelling = {});

/// The parts of "KEY=LO:HI" (and, with `log_suffix`, "KEY=LO:HI:log"), trimmed, before any
/// check: the one reader of a --var's text (tune's parse_variable, fit's parse_parameter), each
/// command then refusing what it does not take in its own words. The key is the text before the
/// first '=', the bounds are split at the first ':' after it, and ":log" is taken off the end
/// first (when it is longer than that).
struct VariableText {
  bool has_equals = false;  ///< an '=' is there
  bool has_colon = false;   ///< a ':' after it is there (else lo and hi are empty)
  bool log = false;         ///< it ended in ":log" (log_suffix only)
  std::string key, lo, hi;
};
VariableText split_variable(const std::string& text, bool log_suffix);

struct TuneSpec {
  std::string scenario_path;
  std::string controller;
  std::vector<Variable> variables;
  std::vector<Expression> objectives;  ///< one, or several for nsga2
  std::vector<Constraint> constraints;
  Options options;
};

/// What every process of a distributed tune must agree on, and a checkpoint must match: the
/// scenario's and its inputs' text, the controller, variables, objectives, constraints,
/// algorithm, population, seed, islands (of all processes) and migration, one "field=value" per
/// line.
std::string identity_text(const TuneSpec& spec);

}  // namespace ridelab::tune
