// `ridelab road iso8608`.
#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

#include "ridelab/cli/commands.hpp"
#include "ridelab/cli/progress.hpp"
#include "ridelab/cli/row_sink.hpp"
#include "ridelab/field_error.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/road/iso8608.hpp"
#include "ridelab/text.hpp"

namespace ridelab::cli {
namespace {

// A seed: a whole number 0 ... 2^64 - 1 in decimal digits, nothing else.
bool parse_seed(const std::string& s, std::uint64_t& seed) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), seed);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

struct IsoArgs {
  road::Iso8608Spec spec;
  std::string road_class = "C";
  std::string seed = "1";
  std::string out;  // "" = stdout
  bool force = false;
};

// Streams the profile: rows are formatted into a buffer of about 1 MiB at a time, so that the
// memory is the profile's own (kIso8608BytesPerPoint per grid point) and no more.
int print_iso8608(IsoArgs& a) {
  if (a.road_class.size() != 1 || a.road_class[0] < 'A' || a.road_class[0] > 'H') {
    std::cerr << "ridelab: error: --class: " << excerpt(a.road_class) << " is not one of A ... H\n";
    return kExitBadInput;
  }
  a.spec.road_class = a.road_class[0];
  if (!parse_seed(a.seed, a.spec.seed)) {
    std::cerr << "ridelab: error: --seed: " << excerpt(a.seed)
              << " is not a seed; expected a whole number 0 ... 18446744073709551615 (2^64 - 1)\n";
    return kExitBadInput;
  }
  const road::Iso8608Spec& spec = a.spec;
  try {
    spec.validate(as_option);
  } catch (const FieldError& e) {
    std::cerr << "ridelab: error: " << e.message() << "\n";
    return kExitBadInput;
  }
  const auto rows = static_cast<std::size_t>(std::floor(spec.length_m / spec.step_m + 1e-9)) + 1;
  ProgressLine progress;
  bool shown = false;  // progress only for a generation that takes a while
  const auto show = [&](const std::string& text, bool last) {
    if (!shown && (last || progress.elapsed_s() < 1)) return;
    shown = true;
    progress.show("road iso8608: " + text, last);
  };
  std::size_t written = 0;  // rows handed to the sink
  try {
    std::unique_ptr<RowSink> sink;
    try {
      sink = std::make_unique<RowSink>(a.out, a.force);
    } catch (const std::runtime_error& e) {
      std::cerr << "ridelab: error: --out: " << e.what() << "\n";
      return kExitBadInput;
    }
    if (const double points = spec.grid_points(); points >= 1 << 22) {
      shown = true;
      progress.show("road iso8608: generating " + std::to_string(static_cast<long long>(points)) +
                        " grid points (about " +
                        shown_number(std::ceil(points * road::kIso8608BytesPerPoint / 1e8) / 10) +
                        " GB of memory)",
                    false);
    }
    const road::Iso8608Profile profile(spec);
    std::string buf = "x_m,height_m\n";
    buf.reserve(1 << 20);
    for (std::size_t k = 0; k < rows; ++k) {
      const double x = static_cast<double>(k) * spec.step_m;
      double h = 0, slope = 0;
      profile.at(x, h, slope);
      buf += report::csv_number(x);
      buf += ',';
      buf += report::csv_number(h);
      buf += '\n';
      if (buf.size() >= (1 << 20) - 64) {
        throw_if_interrupted();
        sink->write(buf);
        buf.clear();
        written = k + 1;
        char line[120];
        std::snprintf(line, sizeof line, "row %zu of %zu (%zu%%), %.1f s", k + 1, rows,
                      100 * (k + 1) / rows, progress.elapsed_s());
        show(line, false);
      }
    }
    sink->write(buf);
    sink->commit();
    char line[80];
    std::snprintf(line, sizeof line, "%zu rows in %.1f s", rows, progress.elapsed_s());
    show(line, true);
  } catch (const Interrupted& e) {
    // nothing is left of --out; on stdout, what was written stays: say so
    std::cerr << "\nridelab: " << e.what() << ": stopped after " << written << " of " << rows
              << " rows";
    if (a.out.empty())
      std::cerr << "; the profile on stdout is incomplete\n";
    else
      std::cerr << "; " << a.out << " was not written\n";
    return e.exit_code();
  } catch (const std::runtime_error& e) {
    std::cerr << "ridelab: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

void add_road_commands(CLI::App& app, std::function<int()>& run) {
  CLI::App* road = app.add_subcommand("road", "Generate road profiles");
  road->require_subcommand(1);
  auto args = std::make_shared<IsoArgs>();
  CLI::App* iso = road->add_subcommand(
      "iso8608",
      "A random ISO 8608 road profile of class A-H (Gd(n) = Gd(0.1) (n/0.1)^-2, sum of "
      "sinusoids from a seed) as CSV x_m,height_m on stdout or into --out, written as it is "
      "generated (progress on stderr when it takes a while); at most " +
          std::to_string(road::kIso8608MaxGridPoints) +
          " grid points (length / step rounded up to a power of two)");
  auto& spec = args->spec;
  iso->add_option("--class", args->road_class, "Road class A ... H")->capture_default_str();
  iso->add_option("--length-m", spec.length_m, "Length [m]")->capture_default_str();
  iso->add_option("--step-m", spec.step_m, "Step between rows [m]")->capture_default_str();
  iso->add_option("--seed", args->seed, "Seed of the random phases: a whole number 0 ... 2^64 - 1")
      ->capture_default_str();
  iso->add_option("--n-min", spec.n_min, "Lowest spatial frequency [cycle/m]")
      ->capture_default_str();
  iso->add_option("--n-max", spec.n_max, "Highest spatial frequency [cycle/m]")
      ->capture_default_str();
  iso->add_option("--out", args->out,
                  "Write the CSV to this file (atomically: nothing is left on error or Ctrl-C) "
                  "instead of stdout; an existing file is not replaced");
  iso->add_flag("--force", args->force, "With --out: replace an existing regular file");
  iso->callback([&run, args] { run = [args] { return print_iso8608(*args); }; });
}

}  // namespace ridelab::cli
