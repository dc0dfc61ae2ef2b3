#include "ridelab/scenario/profile_file.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "ridelab/scenario/table_reader.hpp"
#include "ridelab/scenario/toml_file.hpp"
#include "ridelab/text.hpp"

namespace ridelab::scenario {
namespace {

using detail::TableReader;

// Larger files are refused unread (a profile is a dozen lines).
constexpr std::size_t kMaxProfileBytes = 1u << 20;

std::string required_text(TableReader& r, const std::string& key) {
  const std::string s = r.required_string(key);
  if (trim_blanks(s).empty()) r.fail(key, "expected a non-empty string");
  return s;
}

// A required array of numbers, and the node of each entry (for errors at the entry's line).
std::vector<double> breakpoints(TableReader& r, const std::string& key,
                                std::vector<const toml::node*>& nodes) {
  if (!r.has(key)) {
    r.node(key);
    r.fail(nullptr, key, "is required");
  }
  const toml::node* n = r.node(key);
  const toml::array* a = n->as_array();
  if (!a) r.fail(n, key, "expected an array of numbers");
  std::vector<double> out;
  for (const toml::node& e : *a) {
    const auto v = e.value<double>();
    if (!v || !(e.is_integer() || e.is_floating_point()))
      r.fail(&e, key, "expected an array of numbers");
    out.push_back(*v);
    nodes.push_back(&e);
  }
  return out;
}

}  // namespace

namespace detail {
/// The shipped profiles, data/profiles/*.toml as CMake embedded them when it configured the
/// build (generated/builtin_profiles.cpp): {file stem, file text}, sorted by stem.
const std::vector<std::pair<std::string, std::string>>& embedded_profiles();
}  // namespace detail

namespace {

// `stem`: the name the file must have (read from a folder), or nullptr.
metrics::PsdProfile parse_profile(const std::string& text, const std::string& path,
                                  const std::string* stem) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(path, e.source().begin.line, "", std::string(e.description()));
  }
  TableReader r(root, "", path);
  metrics::PsdProfile p;
  std::vector<const toml::node*> f_nodes, psd_nodes;
  p.name = r.required_string("name");
  p.title = required_text(r, "title");
  p.source = required_text(r, "source");
  p.stated_grms_g = r.required_number("stated_grms_g");
  p.test_duration_s = r.required_number("test_duration_s");
  p.frequency_hz = breakpoints(r, "frequency_hz", f_nodes);
  p.psd_g2_per_hz = breakpoints(r, "psd_g2_per_hz", psd_nodes);
  r.finish();
  if (const metrics::BreakpointProblem bad =
          metrics::breakpoint_problem(p.frequency_hz, p.psd_g2_per_hz);
      !bad.field.empty()) {
    const auto& nodes = bad.field == "frequency_hz" ? f_nodes : psd_nodes;
    r.fail(bad.index < nodes.size() ? nodes[bad.index] : r.node(bad.field), bad.field, bad.message);
  }
  r.check([&] { p.validate(); });
  if (stem && p.name != *stem)
    r.fail("name", "expected the file's stem \"" + *stem + "\", got " + excerpt(p.name));
  return p;
}

metrics::PsdProfile read_file(const std::string& path, const std::string* stem) {
  return parse_profile(detail::toml_file_text(path, "profile", kMaxProfileBytes), path, stem);
}

// The name as a message quotes it: "x" when it is short and plain, else escaped and cut.
std::string quoted(const std::string& name) {
  const bool plain = name.size() <= 40 && std::all_of(name.begin(), name.end(), [](char c) {
                       return c > 0x20 && c < 0x7f && c != '"' && c != '\\';
                     });
  return plain ? "\"" + name + "\"" : excerpt(name);
}

}  // namespace

metrics::PsdProfile read_psd_profile(const std::string& path) {
  return read_file(path, nullptr);
}

std::vector<metrics::PsdProfile> read_profiles(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ScenarioError(dir, 0, "", "is not a folder of profiles");
  fs::directory_iterator it(dir, ec);
  if (ec) throw ScenarioError(dir, 0, "", "cannot list the folder: " + ec.message());
  std::vector<fs::path> files;
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) throw ScenarioError(dir, 0, "", "cannot list the folder: " + ec.message());
    const fs::path& f = it->path();
    if (f.filename().string().front() == '.' || f.extension() != ".toml") continue;
    if (it->is_regular_file(ec)) files.push_back(f);
  }
  if (ec) throw ScenarioError(dir, 0, "", "cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  std::vector<metrics::PsdProfile> out;
  for (const fs::path& f : files) {
    const std::string stem = f.stem().string();
    out.push_back(read_file(f.string(), &stem));
  }
  std::sort(out.begin(), out.end(), [](const metrics::PsdProfile& a, const metrics::PsdProfile& b) {
    return a.name < b.name;
  });
  return out;
}

metrics::PsdProfile find_profile(const std::string& dir, const std::string& name) {
  std::vector<metrics::PsdProfile> all = read_profiles(dir);
  std::vector<std::string> names;
  for (metrics::PsdProfile& p : all) {
    if (p.name == name) return std::move(p);
    names.push_back(p.name);
  }
  if (names.empty())
    throw std::invalid_argument("unknown profile " + quoted(name) + ": " + dir +
                                " holds no profiles");
  throw std::invalid_argument("unknown profile " + quoted(name) + ": one of " +
                              detail::listed(names, ", "));
}

const std::vector<metrics::PsdProfile>& builtin_profiles() {
  static const std::vector<metrics::PsdProfile> profiles = [] {
    std::vector<metrics::PsdProfile> out;
    for (const auto& [stem, text] : detail::embedded_profiles())
      out.push_back(parse_profile(text, "data/profiles/" + stem + ".toml", &stem));
    return out;
  }();
  return profiles;
}

metrics::PsdProfile find_builtin_profile(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& p : builtin_profiles()) {
    if (p.name == name) return p;
    names.push_back(p.name);
  }
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i)
    list += (i ? ", " : "") + names[i];
  throw std::invalid_argument("unknown profile " + quoted(name) + ": one of " + list +
                              " (or a .toml profile file)");
}

bool is_profile_file(const std::string& name_or_file) {
  return name_or_file.size() > 5 && name_or_file.ends_with(".toml");
}

metrics::PsdProfile find_profile_or_file(const std::string& name_or_file) {
  return is_profile_file(name_or_file) ? read_psd_profile(name_or_file)
                                       : find_builtin_profile(name_or_file);
}

}  // namespace ridelab::scenario
