// libFuzzer target for the scenario reader (scenario::read_scenario, TOML): any input either
// throws ScenarioError or gives a valid scenario (reader_checks.hpp). read_scenario takes a path:
// each input is written to scenario.toml in a private folder of this process (under /dev/shm),
// beside copies of the .fis files and a road profile that the seeds name.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "reader_checks.hpp"

namespace {
std::unique_ptr<ridelab::fuzz::ScenarioFolder> folder;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  folder = std::make_unique<ridelab::fuzz::ScenarioFolder>(RIDELAB_SOURCE_DIR);
  std::atexit([] { folder.reset(); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string why =
      ridelab::fuzz::check_scenario({reinterpret_cast<const char*>(data), size}, *folder);
  if (!why.empty()) {
    std::fprintf(stderr, "scenario_reader: %s\n", why.c_str());
    std::abort();
  }
  return 0;
}
