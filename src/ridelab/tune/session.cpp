#include "ridelab/tune/session.hpp"

#include "ridelab/report/output_folder.hpp"

namespace ridelab::tune {

Session::Session(const TuneSpec& spec, SessionOptions options, StartGate* gate)
    : spec_(spec), options_(std::move(options)), gate_(gate) {
  try {
    if (options_.resume) {
      files_ = CheckpointFiles::open(spec_, options_.out);
    } else {
      partial_ = std::make_unique<report::OutputFolder>(
          options_.out, options_.inputs, options_.force, "tune", spec_.options.spelling);
      replaces_unfinished_ = CheckpointFiles::unfinished_in(options_.out);
    }
  } catch (const std::exception& e) {
    tell_gate(e);
    throw;
  }
}

Session::~Session() = default;

void Session::tell_gate(const std::exception& e) noexcept {
  if (!gate_ || gate_->told()) return;
  try {
    gate_->refuse(e.what());
  } catch (const std::exception&) {
    // the exchange failed (a rank is gone): what stopped this run is still the error to report
  }
}

TuneResult Session::run(TuneHooks hooks) {
  hooks.started = [this] {
    if (gate_) gate_->start();
    if (files_) return;
    CheckpointFiles::write_empty(spec_, partial_->path());
    partial_->commit();
    files_ = CheckpointFiles::open(spec_, options_.out);
  };
  hooks.replay = files_ ? &files_->evaluations() : nullptr;
  hooks.checkpoint = [this](const Checkpoint& c) {
    if (files_) files_->save(c);
  };
  try {
    TuneResult r = run_tune(spec_, hooks);
    report::OutputFolder result(options_.out, options_.inputs, options_.force, "tune",
                                spec_.options.spelling);
    write_tune_results(spec_, r, result.path());
    result.commit();
    return r;
  } catch (const std::exception& e) {
    tell_gate(e);
    throw;
  }
}

std::optional<Session::Kept> Session::kept() const {
  if (!files_) return std::nullopt;
  return Kept{files_->generations_done(), files_->rows()};
}

}  // namespace ridelab::tune
