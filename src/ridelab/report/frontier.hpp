#pragma once
// `ridelab frontier`'s result: the H2-optimal comfort-travel trade-off of a scenario
// (analysis/frontier.hpp), its passive car, the optimal-passive curve and every controller of
// the scenario on the same axes, written into a folder (an OutputFolder's temporary folder):
//   frontier.csv          travel_rms_m,aw_m_s2,tyre_load_rms_fraction,force_rms_N,
//                         accel_rms_m_s2,q_travel,q_tyre           (one row per design, by travel)
//   controllers.csv       controller,travel_rms_m,aw_m_s2,tyre_load_rms_fraction,
//                         aw_frontier_at_travel_m_s2,aw_excess_percent, then accel_rms_m_s2,
//                         force_rms_N,tyre_load_dynamic_rms_fraction,force_frontier_at_travel_N,
//                         note
//   passive_damping.csv   damping_scale,damping_N_s_per_m (one column per corner),travel_rms_m,
//                         aw_m_s2,tyre_load_rms_fraction,accel_rms_m_s2
//   frontier.json         the summary: road and its intensity, r_force, passive, optimal
//                         passive, the frontier at their travels, the controllers, the notes
//   figures/frontier.{dat,gp,svg,png}  a_w against travel: frontier, passive curve, controllers
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ridelab/analysis/frontier.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab::report {

struct FrontierStudy {
  std::string scenario_path, scenario_name, vehicle;
  char road_class = 'C';
  double gd_n0_m3 = 0, speed_m_per_s = 0, n_min = 0, n_max = 0;
  double settle_s = 0;  ///< the start of each simulation left out of its RMS values
  analysis::Frontier frontier;
  analysis::FrontierPoint at_passive_travel;          ///< the frontier at the passive's travel
  analysis::FrontierPoint at_optimal_passive_travel;  ///< ... and at the optimal passive's
  std::vector<analysis::ControllerPoint> controllers;
  std::vector<std::string> notes;  ///< the frontier's, then what the study adds (the traps...)
};

/// The whole study for a scenario: check_frontier_scenario (ScenarioError naming the key),
/// the frontier, the controllers simulated. Throws std::invalid_argument for an unfit signal.
FrontierStudy frontier_study(const scenario::Scenario& s, const analysis::FrontierOptions& o,
                             const analysis::ControllerProgress& progress = {},
                             const analysis::PlacementOptions& placement = {});

/// frontier.json: the road, the design, passive and optimal passive, the frontier at their
/// travels, each controller placed against it, the notes.
nlohmann::ordered_json frontier_json(const FrontierStudy& st);

/// Writes the files above into `folder`; returns the figures not drawn, each with the reason.
/// Throws std::runtime_error on I/O failure.
std::vector<std::string> write_frontier(const FrontierStudy& st, const std::string& folder,
                                        bool figures = true);

/// The terminal summary: the road, passive and optimal passive, the frontier at their travels,
/// the controllers with their excess, the notes.
std::string frontier_text(const FrontierStudy& st);

}  // namespace ridelab::report
