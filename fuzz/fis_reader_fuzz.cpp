// libFuzzer target for the .fis reader: any input either parses into a valid Fis, which then
// writes back and re-reads identically and evaluates without trouble, or throws FisError.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ridelab::fuzzy;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const Fis fis = parse_fis(text, "fuzz.fis");
    const Fis again = parse_fis(write_fis(fis), "rewritten.fis");
    if (!(again == fis)) std::abort();  // the writer must round-trip whatever the reader accepts
    // evaluation is a bonus here (the reader is the target): keep each input fast
    std::size_t terms = 0;
    for (const auto& vs : {fis.inputs(), fis.outputs()})
      for (const auto& v : vs)
        terms = std::max(terms, v.terms.size());
    if (fis.rules().size() <= 50 && fis.inputs().size() <= 8 && terms <= 32) {
      for (DefuzzMode mode : {DefuzzMode::sampled, DefuzzMode::exact}) {
        try {
          const Engine engine(fis, {mode, 101, InputPolicy::clamp});
          Workspace ws = engine.make_workspace();
          std::vector<double> in(fis.inputs().size()), out(fis.outputs().size());
          for (std::size_t i = 0; i < in.size(); ++i)
            in[i] = 0.5 * (fis.inputs()[i].min + fis.inputs()[i].max);
          engine.evaluate(in, out, ws);
        } catch (const FisError&) {
          // options unsuited to this FIS (exact mom on smooth sets): a clear error is fine
        }
      }
    }
  } catch (const FisError&) {
  }
  return 0;
}
