#pragma once
// How a caller spells a setting or a field in the library's messages. The library names its
// settings by their own names ("generations", "var", "step_m"); the command line passes a
// spelling that turns them into its flags ("--generations", "--var", "--step-m"), so that the
// library names no flag and the user reads the words they typed.
#include <functional>
#include <string>

namespace ridelab {

/// A setting's or field's name as the caller's user knows it; empty: the name itself.
using Spelling = std::function<std::string(const std::string& name)>;

inline std::string spell(const Spelling& spelling, const std::string& name) {
  return spelling ? spelling(name) : name;
}
/// The same with the library's own words when the caller gave no spelling ("output folder").
inline std::string spell(const Spelling& spelling, const std::string& name,
                         const std::string& own_words) {
  return spelling ? spelling(name) : own_words;
}

/// A library setting or field as the command line's option, its Spelling: step_m -> --step-m,
/// migrate_every -> --migrate-every, var -> --var.
inline std::string as_option(const std::string& name) {
  std::string opt = "--" + name;
  for (char& c : opt)
    if (c == '_') c = '-';
  return opt;
}

}  // namespace ridelab
