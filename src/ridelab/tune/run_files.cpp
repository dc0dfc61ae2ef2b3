// The rows, identity and whole-file writes that the checkpoint and the results share (detail.hpp).
#include "ridelab/tune/detail.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <toml++/toml.h>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "ridelab/hash.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/text.hpp"
#include "ridelab/version.hpp"

namespace ridelab::tune::detail {
namespace fs = std::filesystem;

double parse_number(const std::string& s, const std::string& what) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    throw std::invalid_argument(what + ": '" + s + "' is not a number");
  return v;
}

const scenario::ControllerSpec& tuned_controller(const scenario::Scenario& s,
                                                 const std::string& name,
                                                 const Spelling& spelling) {
  const auto flag = [&](const char* n) { return spell(spelling, n); };
  if (const scenario::ControllerSpec* c = scenario::find_controller(s, name)) return *c;
  throw std::invalid_argument(flag("controller") + ": no controller '" + name + "' in " + s.path +
                              "; it has " + scenario::controller_names(s));
}

std::string variable_text(const Variable& v) {
  return v.key + "=" + shortest_number(v.lo) + ":" + shortest_number(v.hi);
}

// Every file a tune writes into its folder.
const std::set<std::string> kRunFiles = {
    report::kOutputMarker, "checkpoint.toml",      "evaluations.csv", "history.csv",
    "best.toml",           "best-infeasible.toml", "comparison.csv",  "pareto.csv"};

// ... and best_<controller>.fis (a FIS controller's tuned FIS in physical units).
bool is_run_file(const std::string& name) {
  return kRunFiles.count(name) ||
         (name.rfind("best_", 0) == 0 && name.size() > 9 &&
          name.substr(name.size() - 4) == ".fis" && name.find('/') == std::string::npos);
}

// The exact bits of x (a tie-break for sorting the log: 0 and -0).
std::string key_of(const std::vector<double>& x) {
  std::string k(x.size() * sizeof(double), '\0');
  if (!x.empty()) std::memcpy(k.data(), x.data(), k.size());
  return k;
}

std::string evaluations_header(const TuneSpec& t) {
  std::string h = "generation";
  for (const auto& v : t.variables)
    h += "," + v.key;
  for (std::size_t k = 1; k <= t.objectives.size(); ++k)
    h += ",objective_" + std::to_string(k);
  h += ",run_ok";
  for (std::size_t k = 1; k <= t.constraints.size(); ++k)
    h += ",violation_" + std::to_string(k);
  return h + "\n";
}

// A number in its shortest exact form (read back, it gives the same bits); NaN as "nan".
std::string exact(double v) {
  return std::isnan(v) ? "nan" : shortest_number(v);
}

std::string evaluation_row(const Evaluation& e) {
  std::string row = std::to_string(e.generation);
  for (double v : e.x)
    row += "," + exact(v);
  for (double v : e.f)
    row += "," + exact(v);
  return row + "\n";
}

bool parse_evaluation(const std::string& line, std::size_t nx, std::size_t nf, Evaluation& e) {
  const char* p = line.data();
  const char* end = p + line.size();
  const auto r = std::from_chars(p, end, e.generation);
  if (r.ec != std::errc()) return false;
  p = r.ptr;
  for (std::size_t i = 0; i < nx + nf; ++i) {
    if (p == end || *p != ',') return false;
    double v = 0;
    const auto q = std::from_chars(p + 1, end, v);
    if (q.ec != std::errc()) return false;
    p = q.ptr;
    (i < nx ? e.x : e.f).push_back(v);
  }
  return p == end;
}

std::string history_row(const HistoryRow& row) {
  return std::to_string(row.generation) + "," + report::csv_number(row.best) + "," +
         report::csv_number(row.mean) + "\n";
}

// FNV-1a, 64 bits (from the legacy basis: hash.hpp), of a file's bytes ("" when it cannot be
// read).
std::string text_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  Fnv1a64 h(Fnv1a64::kLegacyBasis);
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0)
    h.mix(std::string_view(buf, static_cast<std::size_t>(in.gcount())));
  return h.text();
}

// What a checkpoint must match to be resumed by a command, field by field ([run]).
std::vector<std::pair<std::string, std::string>> identity(const TuneSpec& t) {
  std::string inputs;
  try {
    const auto files = scenario::input_files(scenario::read_scenario(t.scenario_path));
    for (std::size_t i = 1; i < files.size(); ++i)
      inputs += (inputs.empty() ? "" : " ") + text_hash(files[i]);
  } catch (const scenario::ScenarioError&) {
    inputs = "unreadable";
  }
  std::string vars, objectives, constraints;
  for (const auto& v : t.variables)
    vars += (vars.empty() ? "" : ", ") + variable_text(v);
  for (const auto& o : t.objectives)
    objectives += (objectives.empty() ? "" : "; ") + trim_blanks(o.text());
  for (const auto& c : t.constraints)
    constraints += (constraints.empty() ? "" : "; ") + c.metric + (c.at_least ? ">=" : "<=") +
                   shortest_number(c.bound);
  return {{"ridelab", kVersion},
          {"scenario_text", text_hash(t.scenario_path)},
          {"inputs_text", inputs},
          {"controller", t.controller},
          {"variables", vars},
          {"objectives", objectives},
          {"constraints", constraints},
          {"algorithm", to_string(t.options.algorithm)},
          {"population", std::to_string(t.options.population)},
          {"seed", std::to_string(t.options.seed)},
          {"islands", std::to_string(t.options.total_islands())},
          {"migrate_every", std::to_string(t.options.migrate_every)}};
}

std::string checkpoint_text(const TuneSpec& t, bool finished, unsigned done, std::size_t rows,
                            std::uintmax_t evaluations_bytes, std::uintmax_t history_bytes) {
  toml::table run;
  for (const auto& [field, value] : identity(t))
    run.insert(field, value);
  const auto i64 = [](auto v) { return static_cast<std::int64_t>(v); };
  toml::table root{{"finished", finished},
                   {"generations", i64(t.options.generations)},
                   {"generations_done", i64(done)},
                   {"evaluation_rows", i64(rows)},
                   {"evaluations_bytes", i64(evaluations_bytes)},
                   {"history_bytes", i64(history_bytes)},
                   {"run", std::move(run)}};
  std::ostringstream o;
  o << "# ridelab tune: the state of a run, which `ridelab tune ... --resume` continues from.\n"
       "# Written by ridelab; do not edit. --resume refuses it unless [run] matches the "
       "command.\n"
    << root << "\n";
  return o.str();
}

namespace {
// Whole-file and append writes through the file descriptor, so that they can be synced.
void write_fd(int fd, const std::string& text, const fs::path& p, bool sync) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      throw std::runtime_error("cannot write " + p.string() + ": " + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (sync) ::fsync(fd);
  ::close(fd);
}
}  // namespace

void write_whole(const fs::path& p, const std::string& text, bool sync) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + p.string() + ": " + std::strerror(errno));
  write_fd(fd, text, p, sync);
}

void append(const fs::path& p, const std::string& text) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot write " + p.string() + ": " + std::strerror(errno));
  write_fd(fd, text, p, true);
}

}  // namespace ridelab::tune::detail
