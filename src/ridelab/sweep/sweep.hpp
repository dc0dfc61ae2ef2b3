#pragma once
// Parameter sweeps: every combination of the values given for some scenario keys, one
// simulation of every controller each, on all cores; the metrics gathered into one table.
//
//   auto axes = {sweep::parse_axis("vehicle.body_mass_kg=400,500,600"),
//                sweep::parse_axis("road.height_m=-0.05,-0.1")};
//   auto cases = sweep::expand("data/paper.toml", axes);   // 6 cases, each validated
//   sweep::Result r = sweep::run(cases, 2, on_progress);
//   sweep::write_csv(r, "out/sweep/sweep.csv");
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "ridelab/scenario/scenario.hpp"

namespace ridelab::sweep {

/// One varied key and its values, from "KEY=V1,V2,...".
struct Axis {
  std::string key;
  std::vector<std::string> values;
};
/// Throws std::invalid_argument on a malformed text (no '=', empty key or value).
Axis parse_axis(const std::string& text);

/// One combination: the value of each axis, and the scenario it gives.
struct Case {
  std::vector<std::string> values;
  scenario::Scenario scenario;
};
/// Every combination, the last axis varying fastest. Each is read and validated first, so that
/// a bad key or value stops the sweep before any simulation (ScenarioError naming the
/// combination). Throws std::invalid_argument when there would be more than `max_cases`.
std::vector<Case> expand(const std::string& path, const std::vector<Axis>& axes,
                         std::size_t max_cases = 1'000'000);

struct Row {
  std::size_t case_index = 0;
  std::string controller;
  std::string status = "ok";   ///< "ok", or why the run failed (diverged, ...)
  std::vector<double> values;  ///< per Result::metric_names; empty when the run failed
};

struct Result {
  std::vector<Axis> axes;
  std::vector<Case> cases;
  std::vector<std::string> metric_names;
  std::vector<Row> rows;  ///< by case, then by controller in the scenario's order
  std::size_t threads = 1;
  double seconds = 0.0;  ///< wall time of the simulations
};

/// Runs every case on `threads` threads (0: all cores). `progress(done, total)` is called from
/// the calling thread while the workers run, and once at the end. The rows do not depend on the
/// number of threads.
Result run(std::vector<Case> cases, std::vector<Axis> axes, std::size_t threads,
           const std::function<void(std::size_t, std::size_t)>& progress = {});

/// case,<axis keys...>,controller,status,<metrics...>: written to a temporary file beside
/// `path` and renamed. Throws std::runtime_error on I/O failure.
void write_csv(const Result& r, const std::string& path);

}  // namespace ridelab::sweep
