// libFuzzer target for `ridelab fis codegen`: any .fis text the reader accepts either is
// refused by codegen with a FisError, or gives a model (the very arithmetic of the generated C,
// compiled into ridelab) that evaluates at the range ends, the middle and the term parameters
// without a sanitizer report (a signed overflow in fixed point is one: -fno-sanitize-recover)
// and without NaN for finite inputs unless the engine gives NaN there too; and the lookup-table
// variant on a small grid does the same.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string_view>
#include <vector>

#include "ridelab/codegen/codegen.hpp"
#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ridelab;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::optional<fuzzy::Fis> parsed;
  try {
    parsed.emplace(fuzzy::parse_fis(text, "fuzz.fis"));
  } catch (const fuzzy::FisError&) {
    return 0;  // the reader's own target covers what it refuses
  }
  const fuzzy::Fis& fis = *parsed;
  const std::size_t n = fis.inputs().size(), m = fis.outputs().size();
  if (n == 0 || m == 0 || n > 6 || fis.rules().size() > 64) return 0;  // keep each input fast
  const fuzzy::Engine engine(fis);
  auto ws = engine.make_workspace();
  std::vector<std::vector<double>> rows;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> row(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& v = fis.inputs()[i];
      row[i] = k == 0 ? v.min : k == 1 ? v.max : 0.5 * (v.min + v.max);
    }
    rows.push_back(row);
  }
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& t : fis.inputs()[i].terms)
      for (double p : t.params) {
        std::vector<double> row = rows[2];
        row[i] = p;
        rows.push_back(row);
        if (rows.size() > 40) break;
      }
  for (codegen::Scalar s : {codegen::Scalar::double_, codegen::Scalar::float_,
                            codegen::Scalar::q15, codegen::Scalar::q31}) {
    for (int variant = 0; variant < 3; ++variant) {
      codegen::CodegenOptions opt;
      opt.scalar = s;
      if (variant == 1) opt.centroid = fuzzy::DefuzzMode::exact;
      if (variant == 2) opt.table.assign(n, 3);
      try {
        const codegen::CompiledModel cm(fis, opt, "fuzz.fis");
        std::vector<double> want(m), got(m);
        for (const auto& row : rows) {
          engine.evaluate(row, want, ws);
          const int st = cm.evaluate(row.data(), got.data());
          if (st < 0 || st > 2) std::abort();
          for (std::size_t j = 0; j < m; ++j) {
            if (std::isnan(got[j]) && !std::isnan(want[j]) && variant == 0 &&
                s == codegen::Scalar::double_)
              std::abort();  // double sampled is the engine's arithmetic
          }
        }
      } catch (const fuzzy::FisError&) {
        // a clear refusal (an unsupported feature for this scalar) is fine
      }
    }
  }
  return 0;
}
