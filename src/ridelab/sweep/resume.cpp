#include "ridelab/sweep/sweep.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "ridelab/hash.hpp"
#include "ridelab/sweep/table.hpp"
#include "ridelab/text.hpp"
#include "ridelab/version.hpp"

namespace ridelab::sweep {
namespace fs = std::filesystem;
namespace {

using detail::append_rows;
using detail::case_of;
using detail::field;
using detail::fields;
using detail::next_record;

constexpr const char* kFormat = "ridelab sweep 1";

// The rows of a partial table (its first `bytes`, those read_prior() vouched for), copied into a
// new one in case order between the new cases.
class PriorRows {
 public:
  PriorRows(const std::string& path, std::uint64_t bytes, std::size_t status_field)
      : status_field_(status_field), left_(bytes) {
    if (path.empty()) return;
    in_.open(path, std::ios::binary);
    if (!in_) throw std::runtime_error(path + ": cannot read the partial sweep table");
    std::string header;
    std::getline(in_, header);
    left_ -= std::min<std::uint64_t>(left_, header.size() + 1);
    advance();
  }
  // Copies the rows of every case before `c`.
  void copy_before(std::size_t c, std::ostream& out) {
    while (has_ && case_of(rec_) < c) {
      out << rec_;
      failed_ += field(rec_, status_field_) != "ok";
      advance();
    }
  }
  // Copies the rest as it is (fast: an interrupted run ends promptly); not counted.
  void copy_rest(std::ostream& out) {
    if (!has_) return;
    out << rec_;
    has_ = false;
    std::vector<char> buf(1 << 16);
    while (left_ > 0 && in_) {
      in_.read(buf.data(),
               static_cast<std::streamsize>(std::min<std::uint64_t>(buf.size(), left_)));
      const auto got = static_cast<std::uint64_t>(in_.gcount());
      if (got == 0) break;
      out.write(buf.data(), static_cast<std::streamsize>(got));
      left_ -= got;
    }
  }
  std::size_t failed() const { return failed_; }

 private:
  void advance() {
    has_ = in_.is_open() && left_ > 0 && next_record(in_, rec_);
    if (has_) left_ -= std::min<std::uint64_t>(left_, rec_.size());
  }
  std::ifstream in_;
  std::string rec_;
  bool has_ = false;
  std::size_t status_field_, failed_ = 0;
  std::uint64_t left_;  // bytes of rows not yet read
};

std::string describe(const std::vector<Axis>& axes) {
  std::string s;
  for (const Axis& a : axes) {
    s += (s.empty() ? "" : " ") + a.key + "=";
    for (std::size_t i = 0; i < a.values.size(); ++i)
      s += (i ? "," : "") + a.values[i];
  }
  return s.empty() ? "nothing" : s;
}

void write_json(const fs::path& p, const Identity& id, bool complete, std::size_t done,
                const std::string& resume_command) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["ridelab"] = kVersion;
  j["complete"] = complete;
  j["scenario"] = id.scenario;
  j["inputs_hash"] = id.inputs_hash;
  j["axes"] = nlohmann::json::array();
  for (const Axis& a : id.axes)
    j["axes"].push_back({{"key", a.key}, {"values", a.values}});
  if (!id.sampling.empty()) j["sampling"] = id.sampling;
  j["cases"] = id.cases;
  j["cases_done"] = done;
  j["header"] = id.header;
  if (!complete) j["resume"] = resume_command;
  std::ofstream f(p, std::ios::binary);
  f << j.dump(2) << "\n";
  if (!f.flush()) throw std::runtime_error(p.string() + ": cannot write the sweep's description");
}

}  // namespace

namespace {
std::string resume_message(ResumeError::Kind kind, const std::string& subject,
                           const std::string& detail) {
  using Kind = ResumeError::Kind;
  switch (kind) {
    case Kind::not_a_folder:
      return subject + " is not a folder: there is no interrupted sweep there to resume";
    case Kind::no_sweep:
      return subject + " holds no sweep.json: it is not a sweep that ridelab can resume";
    case Kind::damaged:
      return subject + " holds a damaged sweep (" + detail + ")";
    case Kind::other_sweep:
      return subject + " holds another sweep: " + detail;
    case Kind::damaged_row:
      return subject + ": " + detail + "; the table was edited or damaged";
  }
  return subject + ": " + detail;
}
}  // namespace

ResumeError::ResumeError(Kind kind, std::string subject, std::string detail)
    : std::runtime_error(resume_message(kind, subject, detail)),
      kind_(kind),
      subject_(std::move(subject)),
      detail_(std::move(detail)) {}

Identity identify(const Plan& plan, const scenario::Scenario& first) {
  Identity id;
  std::error_code ec;
  const fs::path abs = fs::absolute(plan.path()).lexically_normal();
  const fs::path canonical = fs::weakly_canonical(abs, ec);
  id.scenario = (ec ? abs : canonical).string();
  Fnv1a64 h;
  for (const auto& f : scenario::input_files(first)) {
    std::ifstream in(f, std::ios::binary);
    if (!in.is_open()) throw scenario::ScenarioError(f + ": cannot read it");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string t = text.str();
    h.mix(std::to_string(t.size()) + ":");  // so that moving bytes between files changes it
    h.mix(t);
  }
  id.inputs_hash = h.text();
  id.axes = plan.axes();
  const Sampling& sm = plan.sampling();
  if (!sm.empty()) {
    id.sampling = std::to_string(sm.samples) + " samples, seed " + std::to_string(sm.seed) +
                  ", design " + design_names()[static_cast<std::size_t>(sm.design)] + ":";
    for (const SampledKey& k : sm.keys)
      id.sampling += " " + k.key + "=" + k.text + ";";
  }
  id.cases = plan.size();
  id.header = csv_header(plan.columns(), plan.metric_names());
  return id;
}

Prior read_prior(const std::string& dir, const Identity& id, const Plan& plan) {
  const fs::path d(dir);
  const std::string where = "'" + dir + "'";
  std::error_code ec;
  if (!fs::is_directory(d, ec)) throw ResumeError(ResumeError::Kind::not_a_folder, where);
  std::ifstream in(d / "sweep.json", std::ios::binary);
  if (!in) throw ResumeError(ResumeError::Kind::no_sweep, where);
  const auto damaged = [&](const std::string& why) {
    return ResumeError(ResumeError::Kind::damaged, where, why);
  };
  const auto differs = [&](const std::string& what) {
    return ResumeError(ResumeError::Kind::other_sweep, where, what);
  };
  Prior p;
  std::size_t recorded_done = 0;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("format").get<std::string>() != kFormat)
      throw damaged("sweep.json: unknown format '" + j.at("format").get<std::string>() + "'");
    const auto scenario = j.at("scenario").get<std::string>();
    if (scenario != id.scenario) throw differs("it swept " + scenario + ", not " + id.scenario);
    if (j.at("inputs_hash").get<std::string>() != id.inputs_hash)
      throw differs("the scenario or a file it reads has changed since it ran");
    std::vector<Axis> axes;
    for (const auto& a : j.at("axes"))
      axes.push_back(
          {a.at("key").get<std::string>(), a.at("values").get<std::vector<std::string>>()});
    if (axes != id.axes)
      throw differs("it varied " + describe(axes) + ", not " + describe(id.axes));
    const std::string sampling = j.value("sampling", std::string());
    if (sampling != id.sampling)
      throw differs("it sampled " + (sampling.empty() ? std::string("nothing") : sampling) +
                    ", not " + (id.sampling.empty() ? std::string("nothing") : id.sampling));
    if (j.at("header").get<std::string>() != id.header ||
        j.at("cases").get<std::size_t>() != id.cases)
      throw differs("its table has other columns (written by another version of ridelab)");
    p.complete = j.at("complete").get<bool>();
    recorded_done = j.at("cases_done").get<std::size_t>();
  } catch (const nlohmann::json::exception& e) {
    throw damaged(std::string("sweep.json: ") + e.what());
  }
  if (p.complete) {
    if (!fs::is_regular_file(d / "sweep.csv", ec)) throw damaged("sweep.csv is missing");
    p.cases_done = id.cases;
    return p;
  }
  p.partial_csv = (d / "sweep.partial.csv").string();
  std::ifstream t(p.partial_csv, std::ios::binary);
  if (!t) throw damaged("sweep.partial.csv is missing");
  std::string header;
  if (!std::getline(t, header) || header + "\n" != id.header)
    throw damaged("sweep.partial.csv has another header");
  p.partial_bytes = header.size() + 1;
  // Every row is checked as the run wrote it: its fields, its case in order and in range, that
  // case's values, one row per controller, and numbers where the status is "ok" (nothing where
  // it is a failure's reason). A damaged row is refused; only an end cut short (a run killed
  // while writing) is run again.
  const std::vector<std::string> names = fields(id.header);
  const std::size_t n_values = plan.columns().size(), f_controller = 1 + n_values,
                    f_status = 2 + n_values, f_metrics = 3 + n_values;
  const std::vector<std::string>& controllers = plan.controller_names();
  const std::size_t per_case = std::max<std::size_t>(1, controllers.size());
  bool renamed = false;  // an axis that renames a controller: its rows are checked by count
  for (const Axis& a : plan.columns())
    renamed = renamed || (a.key.starts_with("controllers.") && a.key.ends_with(".name"));
  const auto refuse = [&](std::size_t line, const std::string& column, const std::string& what) {
    return ResumeError(ResumeError::Kind::damaged_row, p.partial_csv + ":" + std::to_string(line),
                       (column.empty() ? "" : column + ": ") + what);
  };
  p.done.assign(id.cases, false);
  std::string rec;
  std::vector<std::string> expected;
  std::size_t last = std::string::npos, rows = 0, line = 1, case_line = 0;
  std::uint64_t case_start = p.partial_bytes;  // the offset of the current case's first row
  bool whole = true;
  while (next_record(t, rec, &whole)) {
    const std::size_t at = ++line;
    line += static_cast<std::size_t>(std::count(rec.begin(), rec.end(), '\n')) - 1;
    if (!whole) break;  // the last line, cut short
    const std::vector<std::string> f = fields(rec);
    if (f.size() != names.size())
      throw refuse(at, "",
                   std::to_string(f.size()) + " fields, expected " + std::to_string(names.size()) +
                       " (" + names.front() + " ... " + names.back() + ")");
    const std::size_t c = case_of(rec);
    if (c == std::string::npos || f[0] != std::to_string(c) || c >= id.cases)
      throw refuse(at, names[0],
                   "expected a case number 0 ... " + std::to_string(id.cases - 1) + ", got " +
                       excerpt(f[0]));
    if (last != std::string::npos && c < last)
      throw refuse(at, names[0],
                   "case " + std::to_string(c) + " after case " + std::to_string(last) +
                       ": the cases must be in order");
    if (c != last) {
      if (last != std::string::npos && rows != per_case)
        throw refuse(case_line, names[0],
                     "case " + std::to_string(last) + " has " + std::to_string(rows) +
                         " rows, expected " + std::to_string(per_case) + " (one per controller)");
      p.done[c] = true, ++p.cases_done;
      last = c, rows = 0, case_line = at, case_start = p.partial_bytes;
      expected = plan.values(c);
    }
    if (rows == per_case)
      throw refuse(at, names[0],
                   "case " + std::to_string(c) + " has more than " + std::to_string(per_case) +
                       " rows (one per controller)");
    for (std::size_t i = 0; i < n_values; ++i)
      if (f[1 + i] != expected[i])
        throw refuse(at, names[1 + i],
                     "expected " + excerpt(expected[i]) + " (case " + std::to_string(c) +
                         " of this sweep), got " + excerpt(f[1 + i]));
    if (!renamed && !controllers.empty() && f[f_controller] != controllers[rows])
      throw refuse(at, names[f_controller],
                   "expected " + excerpt(controllers[rows]) + " (the scenario's controller " +
                       std::to_string(rows) + "), got " + excerpt(f[f_controller]));
    const bool ok = f[f_status] == "ok";
    if (f[f_status].empty())
      throw refuse(at, names[f_status], "expected ok or the reason a run failed, got nothing");
    for (std::size_t k = f_metrics; k < f.size(); ++k) {
      const std::string& v = f[k];
      double x = 0;
      const auto [stop, err] = std::from_chars(v.data(), v.data() + v.size(), x);
      const bool number = !v.empty() && err == std::errc() && stop == v.data() + v.size();
      if (ok && !number)
        throw refuse(at, names[k], "expected a number (the status is ok), got " + excerpt(v));
      if (!ok && !v.empty())
        throw refuse(at, names[k],
                     "expected nothing (the status " + excerpt(f[f_status]) +
                         " is a failed run's), got " + excerpt(v));
    }
    ++rows;
    p.partial_bytes += rec.size();
  }
  // the end cut short (a line, or a case's rows): its case is dropped and run again
  const bool short_case = last != std::string::npos && rows != per_case;
  if (short_case) p.done[last] = false, --p.cases_done, p.partial_bytes = case_start;
  const bool cut = short_case || !whole;
  if (cut)
    p.note = p.partial_csv + ":" + std::to_string(line) + ": the table ends in the middle of " +
             (whole ? "a case" : "a line") + " (a run killed while writing it?): " +
             (short_case ? "case " + std::to_string(last) : std::string("the case it began")) +
             " is run again";
  if (p.cases_done > recorded_done)
    throw damaged("sweep.partial.csv holds " + std::to_string(p.cases_done) +
                  " cases, sweep.json says " + std::to_string(recorded_done));
  if (p.cases_done < recorded_done && !cut)
    p.note = "sweep.partial.csv holds " + std::to_string(p.cases_done) + " cases, sweep.json " +
             "says " + std::to_string(recorded_done) + ": the missing cases are run again";
  return p;
}

Outcome run_into(const Plan& plan, const Identity& id, const std::string& folder,
                 const Prior* prior, std::size_t threads, const std::string& resume_command,
                 const ProgressFn& progress, const Runner& runner) {
  const fs::path dir(folder);
  const fs::path table = dir / "sweep.csv";
  std::ofstream out(table, std::ios::binary);
  if (!out) throw std::runtime_error(table.string() + ": cannot write the sweep table");
  out << id.header;
  // status: after case, the axes and controller
  PriorRows old(prior && !prior->complete ? prior->partial_csv : "",
                prior ? prior->partial_bytes : 0, 2 + plan.columns().size());
  const std::size_t n_metrics = plan.metric_names().size();
  std::string text;
  const auto sink = [&](std::size_t c, std::vector<Row>&& rows) {
    old.copy_before(c, out);
    text.clear();
    append_rows(text, plan.values(c), rows, n_metrics);
    out << text;
  };
  Outcome o;
  o.cases = plan.size();
  const std::vector<bool> none;
  const std::vector<bool>& skip = prior && !prior->complete ? prior->done : none;
  o.stats = runner ? runner(plan, skip, sink, progress) : run(plan, threads, skip, sink, progress);
  o.cases_done = (prior && !prior->complete ? prior->cases_done : 0) + o.stats.cases_run;
  const bool complete = o.cases_done == o.cases;
  if (complete) {
    old.copy_before(std::numeric_limits<std::size_t>::max(), out);
    o.failed_runs = old.failed() + o.stats.failed_runs;
  } else {
    old.copy_rest(out);
    o.failed_runs = o.stats.failed_runs;
  }
  out.flush();
  if (!out) throw std::runtime_error(table.string() + ": cannot write the sweep table");
  out.close();
  o.table = complete ? "sweep.csv" : "sweep.partial.csv";
  if (!complete) fs::rename(table, dir / o.table);
  write_json(dir / "sweep.json", id, complete, o.cases_done, resume_command);
  return o;
}

}  // namespace ridelab::sweep
