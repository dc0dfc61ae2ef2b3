#pragma once
// Element edits of controllers' input_scale arrays as overrides: tune's and fit's
// "input_scale.K" variables and fit's "controllers.NAME.input_scale.K" settings.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ridelab/scenario/controller_spec.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab::scenario {

/// Several elements of one or more controllers' input_scale set, each array given as one
/// override of the whole array: the controller's own elements with the edited ones replaced.
class InputScaleEdits {
 public:
  struct Element {
    std::string array_key;   ///< "controllers.NAME.input_scale"
    std::string controller;  ///< NAME
    std::size_t index;       ///< K
  };
  /// "controllers.NAME.input_scale.K" (K at most 6 digits) as its parts; nullopt for any other
  /// key.
  static std::optional<Element> element_of(const std::string& key);

  /// Element `index` of `c`'s input_scale (c.name's array, taken from `c` at its first edit) set
  /// to `v`. False, and nothing set, when `c` has no input_scale or `index` is past its end.
  bool set(const ControllerSpec& c, std::size_t index, double v);

  /// One override per edited array, "controllers.NAME.input_scale" = "[a, b, ...]" (each number
  /// in shortest exact form), in order of the keys.
  std::vector<Override> overrides() const;

 private:
  std::map<std::string, std::vector<double>> arrays_;  // array key -> its elements
};

}  // namespace ridelab::scenario
