// libFuzzer target for the trace CSV reader of `ridelab analyze` (scenario::read_columns) and
// the acceleration metrics of what it reads: ScenarioError, or finite columns and finite
// metrics (reader_checks.hpp).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "reader_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string why =
      ridelab::fuzz::check_trace_csv({reinterpret_cast<const char*>(data), size});
  if (!why.empty()) {
    std::fprintf(stderr, "trace_csv_reader: %s\n", why.c_str());
    std::abort();
  }
  return 0;
}
