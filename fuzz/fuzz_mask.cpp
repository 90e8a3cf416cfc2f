// A run-length mask (a segmentation's object) through toMask against the
// ROI size it must have: a 0/255 mask of that size whose code is the
// input's, or InvalidInput. The first four bytes choose the expected size
// (up to 4096 a side), the rest is the mask's CDR.
#include "base/errors.hpp"
#include "fuzz/fuzz_support.hpp"
#include "idl/corba/idl_conversions.hpp"

namespace V = ::FRIEND::Vision;

namespace {
int side(const std::uint8_t* two) { return (two[0] | (two[1] << 8)) & 0x0fff; }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const cv::Size expected(side(data), side(data + 2));
  const auto mask = fv::fuzz::fromCdr<V::RunLengthMask>(data + 4, size - 4);
  if (!mask) return 0;
  try {
    const cv::Mat decoded = fv::corba::toMask(*mask, expected, "mask");
    if (decoded.size() != expected || decoded.type() != CV_8UC1) fv::fuzz::finding("toMask's size or type is wrong");
    if (cv::countNonZero((decoded != 0) & (decoded != 255)) != 0) fv::fuzz::finding("toMask wrote a value not 0 or 255");
    // The input may hold empty runs the encoder never writes: compare the
    // masks, not the codes.
    const V::RunLengthMask again = fv::corba::toIdlMask(decoded);
    if (cv::countNonZero(fv::corba::toMask(again, expected, "mask") != decoded) != 0)
      fv::fuzz::finding("toMask(toIdlMask(mask)) is not the mask");
  } catch (const fv::InvalidInput&) {
  }
  return 0;
}
