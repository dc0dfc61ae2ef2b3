#pragma once
// A tune's partial state in its output folder, from the first generation on (--resume).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ridelab/tune/spec.hpp"

namespace ridelab::tune {

/// A tune's state in its output folder DIR, from the first generation on:
///   checkpoint.toml   what was tuned (the fields --resume must match: the scenario's and its
///                     inputs' text, controller, variables, objectives, constraints, algorithm,
///                     population, seed, islands, migration), the generations done, and how many
///                     rows and bytes of the two logs it vouches for;
///   evaluations.csv   every point tried: generation, the variables, objective_K (what the
///                     optimiser saw: the objective plus the constraint penalties) and
///                     violation_K (how far the point is beyond the K-th --constraint, 0 when
///                     it meets it, nan when the run failed), numbers in their shortest exact
///                     form;
///   history.csv       generation,best,mean.
/// The logs are appended to after each generation and checkpoint.toml is then replaced
/// (written beside DIR and renamed into it), so a stop at any moment leaves a consistent state:
/// rows beyond what checkpoint.toml vouches for are dropped when the run is resumed.
class CheckpointFiles {
 public:
  /// The files of a run with no generation done, into `folder` (an OutputFolder's temporary
  /// folder, which the command then commits as DIR).
  static void write_empty(const TuneSpec& spec, const std::string& folder);
  /// DIR's state, to continue writing into it. Throws std::invalid_argument when DIR holds no
  /// tune checkpoint, one from a run with other settings (naming the setting) or a damaged one.
  /// Drops log rows that checkpoint.toml does not vouch for.
  static CheckpointFiles open(const TuneSpec& spec, const std::string& dir);
  /// DIR holds the checkpoint of a run that did not finish (what --resume would continue):
  /// its checkpoint.toml reads and says `finished = false`. False for anything else.
  static bool unfinished_in(const std::string& dir);

  /// Appends the new rows to the logs, then replaces checkpoint.toml. Does nothing while
  /// `state` holds nothing the files do not (a resumed run replaying).
  void save(const Checkpoint& state);

  unsigned generations_done() const noexcept { return done_; }
  /// The rows of evaluations.csv it vouches for.
  std::size_t rows() const noexcept { return rows_; }
  /// The evaluations of the files, to replay.
  const std::vector<Evaluation>& evaluations() const noexcept { return evaluations_; }
  const std::string& dir() const noexcept { return dir_; }

 private:
  CheckpointFiles(const TuneSpec& spec, std::string dir) : spec_(spec), dir_(std::move(dir)) {}
  void write_toml(bool finished) const;
  TuneSpec spec_;
  std::string dir_;
  unsigned done_ = 0;
  std::size_t rows_ = 0, history_rows_ = 0;
  std::uintmax_t evaluations_bytes_ = 0, history_bytes_ = 0;
  std::vector<Evaluation> evaluations_;
};

}  // namespace ridelab::tune
