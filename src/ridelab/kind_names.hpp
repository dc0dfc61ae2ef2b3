#pragma once
// The one mechanism behind the four families of kinds (vehicles, roads, controllers,
// actuators): a std::variant of per-kind specs and a table with one row per alternative, in the
// variant's order, each row naming its kind. KindNames reads the names off the table and checks
// at compile time that the table has exactly one row per alternative: a kind added to the
// variant without its row (or a row without its alternative) does not compile.
//
//   constexpr const char* kNames[] = {"step", "ramp", ...};           // names only, or
//   constexpr Entry kKinds[] = {{"pid", read_pid, build_pid}, ...};   // rows with .name
//   const KindNames<Profile>& names() { static const KindNames<Profile> n(kNames); return n; }
#include <cstddef>
#include <string>
#include <variant>
#include <vector>

namespace ridelab {

template <typename Variant>
class KindNames {
 public:
  template <std::size_t N>
  explicit KindNames(const char* const (&names)[N]) : names_(std::begin(names), std::end(names)) {
    static_assert(N == std::variant_size_v<Variant>,
                  "one kind name per alternative of the variant, in its order");
  }
  template <typename Row, std::size_t N>
  explicit KindNames(const Row (&rows)[N]) {
    static_assert(N == std::variant_size_v<Variant>,
                  "one row per alternative of the variant, in its order");
    for (const Row& r : rows)
      names_.emplace_back(r.name);
  }
  /// Every kind's name, in the variant's order.
  const std::vector<std::string>& names() const noexcept { return names_; }
  /// The name of the kind `v` holds.
  const std::string& of(const Variant& v) const { return names_[v.index()]; }
  /// The name of the alternative at `index`.
  const std::string& at(std::size_t index) const { return names_.at(index); }

 private:
  std::vector<std::string> names_;
};

}  // namespace ridelab
