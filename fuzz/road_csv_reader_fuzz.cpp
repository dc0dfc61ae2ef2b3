// libFuzzer target for the road profile CSV reader (road::read_table_csv): any input either
// throws road::TableError or gives a valid, finite, strictly increasing table (reader_checks.hpp).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "reader_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string why =
      ridelab::fuzz::check_road_csv({reinterpret_cast<const char*>(data), size});
  if (!why.empty()) {
    std::fprintf(stderr, "road_csv_reader: %s\n", why.c_str());
    std::abort();
  }
  return 0;
}
