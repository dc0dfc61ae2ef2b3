// ridelab._ridelab: the C++ side of `import ridelab` (pybind11). A thin layer over the library,
// as the command line is: the fuzzy engine, scenarios and studies, ISO 8608 roads and the
// acceleration analyses. The Python package (python/ridelab/__init__.py) builds the public API
// (Fis, Scenario, simulate, reproduce, road, analyze) on these functions; errors of the library
// arrive as ridelab.FisError and ridelab.ScenarioError (python/ridelab/_errors.py) with the file,
// line and key the library gives, everything else as ValueError or RuntimeError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "ridelab/field_error.hpp"
#include "ridelab/fuzzy/describe.hpp"
#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/metrics/cargo_protection.hpp"
#include "ridelab/metrics/iso2631.hpp"
#include "ridelab/metrics/ride.hpp"
#include "ridelab/report/cargo_protection.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/frontier.hpp"
#include "ridelab/report/paper.hpp"
#include "ridelab/report/study.hpp"
#include "ridelab/report/transmissibility.hpp"
#include "ridelab/road/iso8608.hpp"
#include "ridelab/scenario/profile_file.hpp"
#include "ridelab/scenario/registries.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/version.hpp"

namespace py = pybind11;
using namespace ridelab;

namespace {

// A batch is at most this many threads (more than any machine this runs on has cores).
constexpr std::size_t kMaxThreads = 256;

using Overrides = std::vector<std::pair<std::string, std::string>>;

std::vector<scenario::Override> to_overrides(const Overrides& o) {
  std::vector<scenario::Override> out;
  for (const auto& [k, v] : o)
    out.push_back({k, v});
  return out;
}

// ---- the fuzzy engine ----------------------------------------------------------------------

py::dict variable_dict(const fuzzy::Variable& v) {
  py::list terms;
  for (const auto& t : v.terms) {
    py::dict d;
    d["name"] = t.name;
    d["type"] = std::string(fuzzy::to_string(t.shape));
    d["params"] = t.params;
    terms.append(d);
  }
  py::dict d;
  d["name"] = v.name;
  d["range"] = py::make_tuple(v.min, v.max);
  d["terms"] = terms;
  return d;
}

py::list variables(const std::vector<fuzzy::Variable>& vs) {
  py::list l;
  for (const auto& v : vs)
    l.append(variable_dict(v));
  return l;
}

fuzzy::EvalOptions eval_options(const std::string& centroid, std::size_t points,
                                const std::string& out_of_range) {
  fuzzy::EvalOptions o;
  if (centroid == "sampled")
    o.mode = fuzzy::DefuzzMode::sampled;
  else if (centroid == "exact")
    o.mode = fuzzy::DefuzzMode::exact;
  else
    throw py::value_error("centroid: expected \"sampled\" or \"exact\", got \"" + centroid + "\"");
  if (out_of_range == "clamp")
    o.out_of_range = fuzzy::InputPolicy::clamp;
  else if (out_of_range == "as_is" || out_of_range == "as-is")  // the CLI's spelling too
    o.out_of_range = fuzzy::InputPolicy::as_is;
  else
    throw py::value_error("out_of_range: expected \"clamp\" or \"as_is\", got \"" + out_of_range +
                          "\"");
  if (points < 2 || points > fuzzy::kMaxPoints)
    throw py::value_error("points: expected 2 ... " + std::to_string(fuzzy::kMaxPoints) + ", got " +
                          std::to_string(points));
  o.points = points;
  return o;
}

std::size_t thread_count(const py::object& threads, std::size_t rows) {
  if (threads.is_none()) return 1;
  const auto n = threads.cast<long long>();
  if (n < 0 || n > static_cast<long long>(kMaxThreads))
    throw py::value_error("threads: expected 0 (every core) ... " + std::to_string(kMaxThreads) +
                          ", got " + std::to_string(n));
  std::size_t t =
      n == 0 ? std::max(1u, std::thread::hardware_concurrency()) : static_cast<std::size_t>(n);
  return std::max<std::size_t>(1, std::min(t, rows));
}

// Runs body(begin, end, workspace) over [0, rows) in `threads` contiguous chunks, the GIL
// released; the first exception of any chunk is rethrown.
template <class Body>
void parallel_rows(const fuzzy::Engine& engine, std::size_t rows, std::size_t threads,
                   const Body& body) {
  py::gil_scoped_release release;
  if (threads <= 1) {
    fuzzy::Workspace ws = engine.make_workspace();
    body(0, rows, ws);
    return;
  }
  std::exception_ptr failure;
  std::mutex m;
  std::vector<std::thread> pool;
  const std::size_t chunk = (rows + threads - 1) / threads;
  for (std::size_t t = 0; t < threads; ++t) {
    const std::size_t b = t * chunk, e = std::min(rows, b + chunk);
    if (b >= e) break;
    pool.emplace_back([&, b, e] {
      try {
        fuzzy::Workspace ws = engine.make_workspace();
        body(b, e, ws);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(m);
        if (!failure) failure = std::current_exception();
      }
    });
  }
  for (auto& th : pool)
    th.join();
  if (failure) std::rethrow_exception(failure);
}

using InArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// x as rows of `width` values: (width,) is one row, (n, width) n rows.
std::pair<std::size_t, bool> rows_of(const InArray& x, std::size_t width, const char* what) {
  if (x.ndim() == 1) {
    if (static_cast<std::size_t>(x.shape(0)) != width)
      throw py::value_error(std::string(what) + ": expected " + std::to_string(width) +
                            " values (one per input), got " + std::to_string(x.shape(0)));
    return {1, true};
  }
  if (x.ndim() == 2) {
    if (static_cast<std::size_t>(x.shape(1)) != width)
      throw py::value_error(std::string(what) + ": expected shape (n, " + std::to_string(width) +
                            "), got (" + std::to_string(x.shape(0)) + ", " +
                            std::to_string(x.shape(1)) + ")");
    return {static_cast<std::size_t>(x.shape(0)), false};
  }
  throw py::value_error(std::string(what) + ": expected a 1-D or 2-D array, got " +
                        std::to_string(x.ndim()) + " dimensions");
}

class PyFis {
 public:
  explicit PyFis(fuzzy::Fis fis) : fis_(std::move(fis)) {}

  const fuzzy::Fis& fis() const { return fis_; }

  py::array_t<double> evaluate(const InArray& x, const std::string& centroid, std::size_t points,
                               const std::string& out_of_range, const py::object& threads) {
    const std::shared_ptr<const fuzzy::Engine> held =
        engine(eval_options(centroid, points, out_of_range));
    const fuzzy::Engine& e = *held;
    const std::size_t nin = fis_.inputs().size(), nout = fis_.outputs().size();
    const auto [rows, single] = rows_of(x, nin, "x");
    py::array_t<double> y(single ? std::vector<py::ssize_t>{static_cast<py::ssize_t>(nout)}
                                 : std::vector<py::ssize_t>{static_cast<py::ssize_t>(rows),
                                                            static_cast<py::ssize_t>(nout)});
    const double* in = x.data();
    double* out = y.mutable_data();
    parallel_rows(e, rows, thread_count(threads, rows),
                  [&](std::size_t b, std::size_t end, fuzzy::Workspace& ws) {
                    for (std::size_t r = b; r < end; ++r)
                      e.evaluate({in + r * nin, nin}, {out + r * nout, nout}, ws);
                  });
    return y;
  }

  py::array_t<double> rule_strengths(const InArray& x, const std::string& out_of_range,
                                     const py::object& threads) {
    const std::shared_ptr<const fuzzy::Engine> held =
        engine(eval_options("sampled", 101, out_of_range));
    const fuzzy::Engine& e = *held;
    const std::size_t nin = fis_.inputs().size(), nout = fis_.outputs().size(),
                      nr = fis_.rules().size();
    const auto [rows, single] = rows_of(x, nin, "x");
    py::array_t<double> y(single ? std::vector<py::ssize_t>{static_cast<py::ssize_t>(nr)}
                                 : std::vector<py::ssize_t>{static_cast<py::ssize_t>(rows),
                                                            static_cast<py::ssize_t>(nr)});
    const double* in = x.data();
    double* out = y.mutable_data();
    parallel_rows(e, rows, thread_count(threads, rows),
                  [&](std::size_t b, std::size_t end, fuzzy::Workspace& ws) {
                    std::vector<double> o(nout);
                    for (std::size_t r = b; r < end; ++r) {
                      e.evaluate({in + r * nin, nin}, o, ws);
                      const auto s = ws.rule_strengths();
                      std::copy(s.begin(), s.end(), out + r * nr);
                    }
                  });
    return y;
  }

 private:
  // One engine per set of options, built on first use (with the GIL held).
  // The caller holds its own reference for the call: another Python thread may drop the engine
  // from the list (more than 8 option sets) while this one computes with the GIL released.
  std::shared_ptr<const fuzzy::Engine> engine(const fuzzy::EvalOptions& o) {
    for (const auto& e : engines_)
      if (e->options().mode == o.mode && e->options().points == o.points &&
          e->options().out_of_range == o.out_of_range)
        return e;
    if (engines_.size() >= 8) engines_.erase(engines_.begin());
    engines_.push_back(std::make_shared<const fuzzy::Engine>(fis_, o));
    return engines_.back();
  }

  fuzzy::Fis fis_;
  std::vector<std::shared_ptr<const fuzzy::Engine>> engines_;  // shared by copies: immutable
};

// ---- scenarios and studies -----------------------------------------------------------------

py::array_t<double> to_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// nlohmann writes doubles with 17 significant digits: json.loads reads back the same bits.
// (Never freed: a static py::object would be released after the interpreter has finalised.)
template <class Json>
py::object json_to_python(const Json& j) {
  static const py::object* loads = new py::object(py::module_::import("json").attr("loads"));
  return (*loads)(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

py::dict check_scenario(const std::string& path, const Overrides& overrides) {
  const scenario::Scenario s = scenario::read_scenario(path, to_overrides(overrides));
  py::list names;
  for (const auto& c : s.controllers)
    names.append(c.name);
  py::dict d;
  d["name"] = s.name;
  d["description"] = s.description;
  d["controllers"] = names;
  d["input_files"] = scenario::input_files(s);
  return d;
}

py::tuple run_scenario(const std::string& path, const Overrides& overrides, bool traces,
                       bool paper) {
  const scenario::Scenario s = scenario::read_scenario(path, to_overrides(overrides));
  report::StudyResult r;
  std::vector<report::ComparisonRow> rows;
  {
    py::gil_scoped_release release;
    // Ctrl-C: Python's handler only sets a flag while this thread runs C++; the simulation's
    // progress (every 4096 samples) looks at it with the GIL and stops the run as ridelab's
    // own interrupt does (KeyboardInterrupt, from the translator)
    const report::StudyProgress progress = [](std::size_t, const std::string&, std::size_t,
                                              std::size_t) {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        PyErr_Clear();
        request_interrupt(SIGINT);
      }
    };
    r = report::run_study(s, progress);
    if (paper) rows = report::compare_with_paper(r);
  }
  py::dict columns;
  if (traces)
    for (const auto& sys : r.systems) {
      py::dict c;
      for (std::size_t k = 0; k < sys.trace.column_count(); ++k)
        c[py::str(sys.trace.info(k).name)] = to_array(sys.trace.column(k));
      columns[py::str(sys.name)] = c;
    }
  py::list table2, table3;
  for (const auto& sys : r.systems)
    for (int k = 0; k < 3; ++k) {
      const auto& p = sys.peaks[k];
      py::dict row;
      row["system"] = sys.name;
      row["signal"] = report::kSignals[k];
      row["max"] = p.max;
      row["min"] = p.min;
      row["width"] = p.width;
      table2.append(row);
    }
  for (const report::Table3Row& t : report::table3(r)) {
    py::dict r3;
    r3["system"] = t.system;
    r3["signal"] = report::kSignals[t.signal];
    r3["reduction_percent"] = t.reduction_percent;
    table3.append(r3);
  }
  return py::make_tuple(json_to_python(report::metrics_json(r, paper ? &rows : nullptr)), columns,
                        table2, table3);
}

py::object modes(const std::string& path, const Overrides& overrides) {
  return json_to_python(report::modes_json(scenario::read_scenario(path, to_overrides(overrides))));
}

template <class Points, class Field>
py::array_t<double> column(const Points& points, Field field) {
  py::array_t<double> a(static_cast<py::ssize_t>(points.size()));
  double* out = a.mutable_data();
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = points[i].*field;
  return a;
}

py::object frontier(const std::string& path, const Overrides& overrides, const std::string& signal,
                    double r_force) {
  const scenario::Scenario s = scenario::read_scenario(path, to_overrides(overrides));
  analysis::FrontierOptions o;
  o.signal = signal;
  o.r_force = r_force;
  report::FrontierStudy st;
  {
    py::gil_scoped_release release;
    st = report::frontier_study(s, o);
  }
  py::object out = json_to_python(report::frontier_json(st));
  const auto& pts = st.frontier.points;
  py::dict points;
  points["travel_rms_m"] = column(pts, &analysis::FrontierPoint::travel_rms_m);
  points["aw_m_s2"] = column(pts, &analysis::FrontierPoint::aw_m_s2);
  points["tyre_load_rms_fraction"] = column(pts, &analysis::FrontierPoint::tyre_load_rms_fraction);
  points["force_rms_N"] = column(pts, &analysis::FrontierPoint::force_rms_N);
  points["accel_rms_m_s2"] = column(pts, &analysis::FrontierPoint::accel_rms_m_s2);
  out["points"] = points;
  const auto& pc = st.frontier.passive_curve;
  py::dict passive;
  passive["damping_scale"] = column(pc, &analysis::PassivePoint::damping_scale);
  passive["travel_rms_m"] = column(pc, &analysis::PassivePoint::travel_rms_m);
  passive["aw_m_s2"] = column(pc, &analysis::PassivePoint::aw_m_s2);
  passive["tyre_load_rms_fraction"] = column(pc, &analysis::PassivePoint::tyre_load_rms_fraction);
  out["passive_curve"] = passive;
  return out;
}

// ---- roads and analyses --------------------------------------------------------------------

py::tuple iso8608(const std::string& cls, double length_m, double step_m, std::uint64_t seed) {
  if (cls.size() != 1 || cls[0] < 'A' || cls[0] > 'H')
    throw py::value_error("cls: expected one of \"A\" ... \"H\", got \"" + cls + "\"");
  road::Iso8608Spec spec;
  spec.road_class = cls[0];
  spec.length_m = length_m;
  spec.step_m = step_m;
  spec.seed = seed;
  try {
    spec.validate();
  } catch (const FieldError& e) {
    throw py::value_error(e.message());  // the arguments are named as [road]'s keys are
  }
  const auto rows = static_cast<std::size_t>(std::floor(length_m / step_m + 1e-9)) + 1;
  py::array_t<double> x(static_cast<py::ssize_t>(rows)), h(static_cast<py::ssize_t>(rows));
  double* xp = x.mutable_data();
  double* hp = h.mutable_data();
  {
    py::gil_scoped_release release;
    const road::Iso8608Profile profile(spec);
    for (std::size_t k = 0; k < rows; ++k) {
      xp[k] = static_cast<double>(k) * step_m;
      double slope = 0;
      profile.at(xp[k], hp[k], slope);
    }
  }
  return py::make_tuple(x, h);
}

py::object analyze(const InArray& accel, const std::optional<InArray>& velocity, double dt,
                   const std::vector<std::string>& profile_names, bool all_profiles,
                   const metrics::CargoProtectionConfig& config, bool asked) {
  if (accel.ndim() != 1) throw py::value_error("accel: expected a 1-D array");
  const std::vector<double> a(accel.data(), accel.data() + accel.shape(0));
  std::vector<double> means;
  try {
    metrics::check_record_length(a.size(), "accel", "samples");
    metrics::check_record_values(a, "accel");
    metrics::check_record_step(dt, "dt");
    if (velocity) {
      // as `ridelab analyze --velocity-column`: each period's mean acceleration
      if (velocity->ndim() != 1 || velocity->shape(0) != accel.shape(0))
        throw py::value_error("velocity: expected a 1-D array as long as accel (" +
                              std::to_string(a.size()) + ")");
      const std::vector<double> v(velocity->data(), velocity->data() + velocity->shape(0));
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i]))
          throw py::value_error("velocity[" + std::to_string(i) + "]: " + shown_number(v[i]) +
                                " m/s is not a finite velocity");
      means = metrics::period_means(v, 1.0 / dt);
      metrics::check_record_values(means, "velocity's change over a period");
    }
  } catch (const metrics::SampleError& e) {
    throw py::value_error(e.field() + "[" + std::to_string(e.index()) + "]: " + e.message());
  } catch (const FieldError& e) {
    throw py::value_error(e.what());
  }
  const double fs = 1.0 / dt;
  std::vector<metrics::PsdProfile> profiles;
  if (all_profiles)
    profiles = scenario::builtin_profiles();
  else
    for (const auto& name : profile_names)
      profiles.push_back(scenario::find_profile_or_file(name));
  nlohmann::ordered_json j;
  std::optional<metrics::CargoProtection> cp;
  {
    py::gil_scoped_release release;
    const auto m = velocity ? metrics::acceleration_metrics(a, means, fs)
                            : metrics::acceleration_metrics(a, fs);
    j["samples"] = a.size();
    j["sample_rate_hz"] = fs;
    j["duration_s"] = dt * static_cast<double>(a.size() - 1);
    report::add_acceleration_metrics(j, m);
    try {
      cp = metrics::cargo_protection(a, fs, config, profiles, "accel", "accel");
    } catch (const FieldError& e) {
      // an option the caller gave makes its failure an error, as in `ridelab analyze`
      if (asked) throw std::invalid_argument(e.field() + ": " + e.message());
      j["cargo_protection_note"] = "not computed: " + e.field() + ": " + e.message();
    }
    if (cp) j["cargo_protection"] = report::cargo_protection_json(*cp);
  }
  py::object out = json_to_python(j);
  if (cp) {
    // the spectra as arrays too, for plotting
    py::dict spectra;
    spectra["psd_frequency_hz"] = to_array(cp->psd_g2_per_hz.f);
    spectra["psd_g2_per_hz"] = to_array(cp->psd_g2_per_hz.psd);
    spectra["srs_frequency_hz"] = to_array(cp->srs_g.frequency_hz);
    spectra["srs_g"] = to_array(cp->srs_g.srs);
    spectra["fds_frequency_hz"] = to_array(cp->fds.frequency_hz);
    spectra["fds_damage"] = to_array(cp->fds.damage);
    out["spectra"] = spectra;
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_ridelab, m) {
  m.doc() = "The C++ side of ridelab (use the ridelab package, not this module)";
  m.attr("__version__") = ridelab::kVersion;
  m.attr("MAX_POINTS") = fuzzy::kMaxPoints;

  const py::module_ errors = py::module_::import("ridelab._errors");
  // the exception classes, kept for the interpreter's life (never released: see json_to_python)
  static const py::object& fis_error = *new py::object(errors.attr("FisError"));
  static const py::object& scenario_error = *new py::object(errors.attr("ScenarioError"));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fuzzy::FisError& e) {
      py::object err = fis_error(e.what(), e.file(), e.line(), e.message());
      PyErr_SetObject(fis_error.ptr(), err.ptr());
    } catch (const scenario::ScenarioError& e) {
      py::object err =
          scenario_error(e.what(), e.file(), e.line(), e.field(), e.message(), e.overridden());
      PyErr_SetObject(scenario_error.ptr(), err.ptr());
    } catch (const FieldError& e) {
      py::object err =
          scenario_error(e.field() + ": " + e.message(), "", 0, e.field(), e.message(), false);
      PyErr_SetObject(scenario_error.ptr(), err.ptr());
    } catch (const Interrupted&) {
      clear_interrupt();  // the flag is the process's: the next call starts afresh
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });

  py::class_<PyFis>(m, "_Fis")
      .def_static(
          "read", [](const std::string& path) { return PyFis(fuzzy::read_fis_file(path)); },
          py::arg("path"))
      .def_static(
          "parse",
          [](const std::string& text, const std::string& source) {
            return PyFis(fuzzy::parse_fis(text, source));
          },
          py::arg("text"), py::arg("source"))
      .def_property_readonly("name", [](const PyFis& f) { return f.fis().name(); })
      .def_property_readonly(
          "type", [](const PyFis& f) { return std::string(fuzzy::to_string(f.fis().type())); })
      .def_property_readonly("inputs", [](const PyFis& f) { return variables(f.fis().inputs()); })
      .def_property_readonly("outputs", [](const PyFis& f) { return variables(f.fis().outputs()); })
      .def_property_readonly("rules",
                             [](const PyFis& f) {
                               std::vector<std::string> r;
                               for (std::size_t i = 0; i < f.fis().rules().size(); ++i)
                                 r.push_back(fuzzy::rule_text(f.fis(), i));
                               return r;
                             })
      .def("describe", [](const PyFis& f) { return fuzzy::describe(f.fis()); })
      .def("text", [](const PyFis& f) { return fuzzy::write_fis(f.fis()); })
      .def("write",
           [](const PyFis& f, const std::string& path) { fuzzy::write_fis_file(f.fis(), path); })
      .def("evaluate", &PyFis::evaluate, py::arg("x"), py::arg("centroid"), py::arg("points"),
           py::arg("out_of_range"), py::arg("threads"))
      .def("rule_strengths", &PyFis::rule_strengths, py::arg("x"), py::arg("out_of_range"),
           py::arg("threads"));

  m.def("scenario_text", [](const std::string& path, const Overrides& o) {
    return scenario::scenario_text(path, to_overrides(o));
  });
  m.def("check_scenario", &check_scenario);
  m.def("run_scenario", &run_scenario, py::arg("path"), py::arg("overrides"), py::arg("traces"),
        py::arg("paper"));
  m.def("modes", &modes);
  m.def("frontier", &frontier, py::arg("path"), py::arg("overrides"), py::arg("signal"),
        py::arg("r_force"));
  m.def("paper_scenario", [] {
    for (const char* dir : {"data", RIDELAB_DATA_DIR}) {
      const std::string p = std::string(dir) + "/paper.toml";
      if (std::FILE* f = std::fopen(p.c_str(), "r")) {
        std::fclose(f);
        return p;
      }
    }
    return std::string(RIDELAB_DATA_DIR) + "/paper.toml";
  });
  m.def("iso8608", &iso8608, py::arg("cls"), py::arg("length_m"), py::arg("step_m"),
        py::arg("seed"));
  m.def(
      "analyze",
      [](const InArray& accel, const std::optional<InArray>& velocity, double dt,
         const std::vector<std::string>& profiles, bool all_profiles, const py::dict& options) {
        metrics::CargoProtectionConfig c;
        for (const auto& [k, v] : options) {
          const std::string key = py::str(k);
          const double x = v.cast<double>();
          if (key == "psd_segment") {
            if (!(x >= 0 && x <= 1e9 && x == std::floor(x)))
              throw py::value_error(
                  "psd_segment: expected a whole number of samples (0: the "
                  "default), got " +
                  shown_number(x));
            c.psd_segment = static_cast<std::size_t>(x);
          } else if (key == "fatigue_b")
            c.fatigue_b = x;
          else if (key == "srs_q")
            c.srs_q = x;
          else if (key == "fds_q")
            c.fds_q = x;
          else if (key == "rms_window_s")
            c.rms_window_s = x, c.rms_window_given = true;
          else if (key == "critical_delta_v_m_s")
            c.critical_delta_v_m_s = x;
          else if (key == "critical_acceleration_g")
            c.critical_acceleration_g = x;
          else
            throw py::value_error("analyze: unknown option " + key);
        }
        return analyze(accel, velocity, dt, profiles, all_profiles, c,
                       !options.empty() || !all_profiles);
      },
      py::arg("accel"), py::arg("velocity"), py::arg("dt"), py::arg("profiles"),
      py::arg("all_profiles"), py::arg("options"));
  m.def("builtin_profiles", [] {
    std::vector<std::string> names;
    for (const auto& p : scenario::builtin_profiles())
      names.push_back(p.name);
    return names;
  });
  m.def("kinds", [] {
    std::vector<std::pair<std::string, std::vector<std::string>>> families;
    for (const auto& f : scenario::kind_families())
      families.emplace_back(f.family, *f.kinds);
    return families;
  });
}
