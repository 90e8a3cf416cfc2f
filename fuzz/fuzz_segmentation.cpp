// A Segmentation argument (ExtractFeatures.extract, a Look's) through
// toSegmentation: a segmentation whose masks have the ROI's size, whose
// blobs lie in the ROI and whose numbers are finite, or InvalidInput. What
// it returns goes back over the wire and must decode to the same thing.
#include <cmath>

#include "base/errors.hpp"
#include "fuzz/fuzz_support.hpp"
#include "idl/corba/idl_conversions.hpp"

namespace V = ::FRIEND::Vision;

namespace {
void requireSane(const fv::Segmentation& s) {
  for (const fv::SegmentedObject& o : s.objects) {
    if (o.mask.size() != s.roi.size()) fv::fuzz::finding("an object's mask is not the ROI's size");
    for (const fv::Blob& b : o.blobs) {
      if ((b.bbox & s.roi) != b.bbox) fv::fuzz::finding("a blob outside the ROI was accepted");
      if (!std::isfinite(b.centroid.x) || !std::isfinite(b.centroid.y)) fv::fuzz::finding("a non-finite centroid");
    }
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto wire = fv::fuzz::fromCdr<V::Segmentation>(data, size);
  if (!wire) return 0;
  try {
    const fv::Segmentation s = fv::corba::toSegmentation(*wire);
    requireSane(s);
    const fv::Segmentation again = fv::corba::toSegmentation(fv::corba::toIdl(s));
    if (again.roi != s.roi || again.objects.size() != s.objects.size())
      fv::fuzz::finding("toSegmentation(toIdl(s)) is not s");
  } catch (const fv::InvalidInput&) {
  }
  return 0;
}
