#pragma once
// A tune as a command runs it, with its output folder DIR from the first generation on: a fresh
// run checks DIR before any work and, once the input is validated, replaces it with the run's
// partial state (checkpoint.toml, evaluations.csv, history.csv), saved every generation; a
// resumed run (--resume) continues in the DIR a run left. At the end the results replace the
// partial state. The processes of a distributed run agree to start through a StartGate
// (cluster::TuneStartGate over MPI): one that cannot start tells the others why.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ridelab/tune/checkpoint.hpp"
#include "ridelab/tune/tune.hpp"

namespace ridelab::report {
class OutputFolder;
}

namespace ridelab::tune {

/// Another process refused to start: its rank and what it said ("rank 2: ...").
class StartRefused : public std::invalid_argument {
 public:
  StartRefused(int rank, const std::string& why)
      : std::invalid_argument("rank " + std::to_string(rank) + ": " + why), rank_(rank) {}
  int rank() const noexcept { return rank_; }

 private:
  int rank_;
};

/// The one collective step before a distributed tune starts: every process says once whether it
/// is ready or why not. Whichever of refuse() and start() comes first says it; later calls do
/// nothing.
class StartGate {
 public:
  virtual ~StartGate() = default;
  /// This process cannot start (bad input, its folder refused, an interrupt).
  void refuse(const std::string& why) {
    if (told_) return;
    told_ = true;
    (void)exchange(why);
  }
  /// This process is ready. Throws StartRefused when another one is not.
  void start() {
    if (told_) return;
    told_ = true;
    const auto [rank, why] = exchange("");
    if (rank >= 0) throw StartRefused(rank, why);
  }
  bool told() const noexcept { return told_; }

 protected:
  /// Gives every process `why` ("" when ready) and returns the first that is not ready with
  /// its text, or {-1, ""}.
  virtual std::pair<int, std::string> exchange(const std::string& why) = 0;

 private:
  bool told_ = false;
};

struct SessionOptions {
  std::string out;                  ///< DIR
  std::vector<std::string> inputs;  ///< the files the run reads: a DIR holding one is refused
  bool force = false;               ///< replace a DIR that ridelab did not make
  bool resume = false;              ///< continue the run whose checkpoint is in DIR
};

class Session {
 public:
  /// Checks DIR (report::OutputError when it is refused) or, resuming, opens its checkpoint
  /// (std::invalid_argument when DIR holds none or one of other settings). The gate, when
  /// given, is told why this failed.
  Session(const TuneSpec& spec, SessionOptions options, StartGate* gate = nullptr);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// The checkpoint a resumed run continues.
  const CheckpointFiles* resumed() const noexcept { return options_.resume ? &*files_ : nullptr; }
  /// A fresh run's DIR holds an unfinished run, which this one replaces (--resume continues it).
  bool replaces_unfinished() const noexcept { return replaces_unfinished_; }

  /// Runs the tune (hooks.progress and hooks.peers are the caller's; the session sets the
  /// others) and writes the results into DIR. Whatever stops it is rethrown, the gate told first
  /// when the run had not started; an Interrupted run keeps what kept() says in DIR.
  TuneResult run(TuneHooks hooks);

  /// What DIR keeps of a run that stopped: its generations done and evaluation rows; nullopt
  /// when it stopped before the partial state was written (DIR is as it was).
  struct Kept {
    unsigned generations_done = 0;
    std::size_t rows = 0;
  };
  std::optional<Kept> kept() const;

 private:
  void tell_gate(const std::exception& e) noexcept;
  const TuneSpec& spec_;
  SessionOptions options_;
  StartGate* gate_;
  std::unique_ptr<report::OutputFolder> partial_;
  std::optional<CheckpointFiles> files_;
  bool replaces_unfinished_ = false;
};

}  // namespace ridelab::tune
