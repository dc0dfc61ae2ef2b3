#include "ridelab/scenario/input_scale_edit.hpp"

#include "ridelab/text.hpp"

namespace ridelab::scenario {

std::optional<InputScaleEdits::Element> InputScaleEdits::element_of(const std::string& key) {
  const std::string tail = ".input_scale.";
  const auto at = key.rfind(tail);
  if (key.rfind("controllers.", 0) != 0 || at == std::string::npos || at <= 12) return std::nullopt;
  const std::string idx = key.substr(at + tail.size());
  if (idx.empty() || idx.size() > 6 || idx.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  return Element{key.substr(0, at + tail.size() - 1), key.substr(12, at - 12),
                 static_cast<std::size_t>(std::stoul(idx))};
}

bool InputScaleEdits::set(const ControllerSpec& c, std::size_t index, double v) {
  const std::string key = "controllers." + c.name + ".input_scale";
  auto it = arrays_.find(key);
  if (it == arrays_.end()) {
    const std::vector<double>* given = input_scale(c);
    if (!given || index >= given->size()) return false;
    it = arrays_.emplace(key, *given).first;
  }
  if (index >= it->second.size()) return false;
  it->second[index] = v;
  return true;
}

std::vector<Override> InputScaleEdits::overrides() const {
  std::vector<Override> out;
  for (const auto& [key, values] : arrays_) {
    std::string arr = "[";
    for (std::size_t i = 0; i < values.size(); ++i)
      arr += (i ? ", " : "") + shortest_number(values[i]);
    out.push_back({key, arr + "]"});
  }
  return out;
}

}  // namespace ridelab::scenario
