// A class model file (skills/reconstruction/class_model.hpp) through
// loadClassModel: a model whose every value is in its range, or
// InvalidInput naming the file and key. OpenCV's FileStorage parses it;
// its own exceptions must not escape.
#include <cmath>

#include "base/errors.hpp"
#include "fuzz/fuzz_support.hpp"
#include "skills/reconstruction/class_model.hpp"

namespace {

/// What loadClassModel promises of a model it accepts.
void checkAccepted(const fv::ClassModel& model) {
  if (model.name.empty()) fv::fuzz::finding("a model without a name was accepted");
  if (model.featurePoints.size() < 2) fv::fuzz::finding("a model with fewer than two feature points was accepted");
  for (const std::string& dimension : fv::dimensionsOf(model.shape)) {
    const auto range = model.sizes.find(dimension);
    if (range == model.sizes.end()) fv::fuzz::finding(("a model without its shape's dimension " + dimension).c_str());
    else if (!(range->second.min > 0 && range->second.min <= range->second.max && range->second.max <= 10))
      fv::fuzz::finding("an impossible size range was accepted");
  }
  for (const fv::FeaturePoint& p : model.featurePoints)
    if (!std::isfinite(p.at.x + p.at.y + p.at.z)) fv::fuzz::finding("a feature point that is not finite was accepted");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fv::fuzz::scratchFile(data, size, ".yml");
  try {
    checkAccepted(fv::loadClassModel(path));
  } catch (const fv::InvalidInput&) {
  }
  return 0;
}
