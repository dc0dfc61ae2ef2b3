// A tune's checkpoint in its output folder: written, opened for --resume, saved each generation.
#include "ridelab/tune/checkpoint.hpp"

#include <unistd.h>

#include <toml++/toml.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "ridelab/report/output_folder.hpp"

#include "ridelab/tune/detail.hpp"

namespace ridelab::tune {
namespace fs = std::filesystem;
using namespace detail;
namespace {

std::string field_label(const std::string& field, const Spelling& spelling) {
  const auto flag = [&](const char* name) { return spell(spelling, name); };
  if (field == "ridelab") return "ridelab version";
  if (field == "variables") return flag("var") + " set";
  if (field == "objectives") return flag("objective");
  if (field == "constraints") return flag("constraint") + " set";
  if (field == "islands") return "number of islands (" + flag("threads") + ", times the ranks)";
  return spell(spelling, field);
}

}  // namespace

std::string identity_text(const TuneSpec& t) {
  std::string text;
  for (const auto& [field, value] : identity(t))
    text += field + "=" + value + "\n";
  return text;
}

void CheckpointFiles::write_empty(const TuneSpec& t, const std::string& folder) {
  const std::string ev = evaluations_header(t), h = kHistoryHeader;
  write_whole(fs::path(folder) / "evaluations.csv", ev);
  write_whole(fs::path(folder) / "history.csv", h);
  write_whole(fs::path(folder) / kCheckpointFile,
              checkpoint_text(t, false, 0, 0, ev.size(), h.size()));
}

CheckpointFiles CheckpointFiles::open(const TuneSpec& t, const std::string& dir) {
  const auto flag = [&](const char* name) { return spell(t.options.spelling, name); };
  const fs::path d(dir);
  const std::string what = flag("resume") + ": '" + dir + "'";
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(d, ec)))
    throw std::invalid_argument(
        what + (fs::exists(fs::symlink_status(d, ec)) ? " is not a folder" : " does not exist") +
        ("; nothing to resume (run without " + flag("resume") + " to start)"));
  if (!fs::is_regular_file(d / kCheckpointFile) || !fs::is_regular_file(d / report::kOutputMarker))
    throw std::invalid_argument(
        what + " holds no checkpoint of ridelab tune (no " + std::string(kCheckpointFile) +
        ("); nothing to resume (run without " + flag("resume") + " to start)"));
  std::vector<std::string> inputs = {t.scenario_path};
  try {
    inputs = scenario::input_files(scenario::read_scenario(t.scenario_path));
  } catch (const scenario::ScenarioError&) {
    // reported with its context when the run is validated
  }
  if (const std::string why = report::output_refusal(dir, inputs, true, "", t.options.spelling);
      !why.empty())
    throw std::invalid_argument(what + ": " + why);
  if (!report::output_refusal(dir, inputs, false, "", t.options.spelling).empty()) {
    // files a run did not write: the result could not replace the folder at the end
    std::string other;
    for (const auto& e : fs::recursive_directory_iterator(d))
      if (!e.is_directory() && !is_run_file(e.path().lexically_relative(d).string())) {
        other = e.path().lexically_relative(d).string();
        break;
      }
    throw std::invalid_argument(what + " also holds '" + other +
                                "', which ridelab did not write; move it away to resume");
  }
  toml::table root;
  try {
    root = toml::parse_file((d / kCheckpointFile).string());
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(what + ": " + kCheckpointFile + " is damaged (" +
                                std::string(e.description()) +
                                ("); run without " + flag("resume")));
  }
  const toml::table* run = root["run"].as_table();
  for (const auto& [field, value] : identity(t)) {
    const auto saved = run ? (*run)[field].value<std::string>() : std::nullopt;
    if (saved && *saved == value) continue;
    const std::string again =
        ("; resume with the settings it was made with (the command printed when it stopped), or "
         "run without " +
         flag("resume") + " to start again");
    if (field == "scenario_text" || field == "inputs_text")
      throw std::invalid_argument(what + ": the checkpoint is from another run: " +
                                  (field == "scenario_text"
                                       ? "the text of " + t.scenario_path
                                       : std::string("a file the scenario reads (.fis, road)")) +
                                  " changed since it was made" + again);
    throw std::invalid_argument(what + ": the checkpoint is from another run: its " +
                                field_label(field, t.options.spelling) + " is " +
                                (saved ? "'" + *saved + "'" : std::string("missing")) +
                                ", this command's is '" + value + "'" + again);
  }
  CheckpointFiles c(t, dir);
  const auto number = [&](const char* key) -> std::uintmax_t {
    const auto v = root[key].value<std::int64_t>();
    if (!v || *v < 0)
      throw std::invalid_argument(what + ": " + kCheckpointFile + " is damaged (no " + key +
                                  ("); run without " + flag("resume")));
    return static_cast<std::uintmax_t>(*v);
  };
  c.done_ = static_cast<unsigned>(number("generations_done"));
  c.rows_ = static_cast<std::size_t>(number("evaluation_rows"));
  c.history_rows_ = c.done_;
  c.evaluations_bytes_ = number("evaluations_bytes");
  c.history_bytes_ = number("history_bytes");
  // drop what a save that did not finish appended beyond what the checkpoint vouches for
  for (const auto& [name, bytes] : {std::pair{"evaluations.csv", c.evaluations_bytes_},
                                    std::pair{"history.csv", c.history_bytes_}}) {
    const fs::path f = d / name;
    const auto size = fs::file_size(f, ec);
    if (ec || size < bytes)
      throw std::invalid_argument(what + ": " + name + " is shorter than " + kCheckpointFile +
                                  (" says; run without " + flag("resume")));
    if (size > bytes) fs::resize_file(f, bytes);
  }
  std::ifstream in(d / "evaluations.csv", std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line + "\n" != evaluations_header(t))
    throw std::invalid_argument(what + (": evaluations.csv has other columns than this command's "
                                        "variables, objectives and constraints; run without " +
                                        flag("resume")));
  const std::size_t nx = t.variables.size(), nf = t.objectives.size() + 1 + t.constraints.size();
  while (std::getline(in, line)) {
    Evaluation e;
    if (!parse_evaluation(line, nx, nf, e))
      throw std::invalid_argument(what + ": evaluations.csv row " +
                                  std::to_string(c.evaluations_.size() + 1) +
                                  (" is damaged; run without " + flag("resume")));
    c.evaluations_.push_back(std::move(e));
  }
  if (c.evaluations_.size() != c.rows_)
    throw std::invalid_argument(
        what + ": evaluations.csv has " + std::to_string(c.evaluations_.size()) + " rows, " +
        kCheckpointFile + " says " + std::to_string(c.rows_) + ("; run without " + flag("resume")));
  return c;
}

void CheckpointFiles::save(const Checkpoint& s) {
  if (s.generations_done <= done_ && s.evaluations.size() <= rows_) return;
  const fs::path d(dir_);
  if (s.evaluations.size() > rows_) {
    std::string text;
    for (std::size_t i = rows_; i < s.evaluations.size(); ++i)
      text += evaluation_row(s.evaluations[i]);
    append(d / "evaluations.csv", text);
    evaluations_bytes_ += text.size();
    rows_ = s.evaluations.size();
  }
  if (s.history.size() > history_rows_) {
    std::string text;
    for (std::size_t i = history_rows_; i < s.history.size(); ++i)
      text += history_row(s.history[i]);
    append(d / "history.csv", text);
    history_bytes_ += text.size();
    history_rows_ = s.history.size();
  }
  done_ = std::max(done_, s.generations_done);
  write_toml(false);
}

bool CheckpointFiles::unfinished_in(const std::string& dir) {
  const fs::path file = fs::path(dir) / kCheckpointFile;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec) || fs::file_size(file, ec) > (1u << 20)) return false;
  try {
    const toml::table t = toml::parse_file(file.string());
    const auto finished = t["finished"].value<bool>();
    return finished && !*finished;
  } catch (const toml::parse_error&) {
    return false;
  }
}

void CheckpointFiles::write_toml(bool finished) const {
  // written beside DIR, then renamed into it: DIR never holds a file its marker does not list
  fs::path target = fs::absolute(dir_).lexically_normal();
  while (!target.has_filename() && target.has_parent_path() && target != target.root_path())
    target = target.parent_path();
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".checkpoint-" +
                                               std::to_string(::getpid()) + ".tmp");
  write_whole(tmp,
              checkpoint_text(spec_, finished, done_, rows_, evaluations_bytes_, history_bytes_),
              true);
  fs::rename(tmp, target / kCheckpointFile);
}

}  // namespace ridelab::tune
