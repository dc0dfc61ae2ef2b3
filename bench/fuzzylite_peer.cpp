// The peer: the same FIS through fuzzylite 6.0 (Debian libfuzzylite-dev), its own .fis importer
// and its default centroid (100 samples).
#include <fl/Headers.h>
#include <array>
#include <memory>
#include <string>

double fuzzylite_paper_eval(const std::string& fis, const std::array<double, 3>& in) {
  static std::unique_ptr<fl::Engine> engine(fl::FisImporter().fromFile(fis));
  for (int i = 0; i < 3; ++i)
    engine->getInputVariable(static_cast<std::size_t>(i))
        ->setValue(in[static_cast<std::size_t>(i)]);
  engine->process();
  return engine->getOutputVariable(0)->getValue();
}
