#include "idl/corba/wire_limits.hpp"

#include <string>

#include "base/errors.hpp"
#include "skills/segmentation/segmentation.hpp"

namespace fv::corba {

// What a segmentation the server makes may hold is what a caller may send.
static_assert(static_cast<int>(WireLimits{}.maxBlobsPerObject) == kMaxBlobsAnObject);

namespace {
WireLimits current;

void requireWithin(unsigned long long value, unsigned long long lo, unsigned long long hi, const char* what) {
  if (value < lo || value > hi)
    throw InvalidInput(std::string(what) + " must be " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
                       std::to_string(value));
}
}  // namespace

const WireLimits& wireLimits() { return current; }

bool exceedsImageLimits(unsigned long long w, unsigned long long h) {
  return w > current.maxImageSide || h > current.maxImageSide || w * h > current.maxImagePixels;
}

void setWireLimits(const WireLimits& limits) {
  // OpenCV's sizes are ints and the message size an unsigned long of the
  // ORB: these ranges keep every product below both.
  requireWithin(limits.maxImageSide, 16, 32767, "the largest image side");
  requireWithin(limits.maxImagePixels, 256, 256ull * 1024 * 1024, "the largest image (pixels)");
  requireWithin(limits.maxObjects, 1, 180, "the most objects of a segmentation");
  requireWithin(limits.maxBlobsPerObject, 1, 1u << 20, "the most blobs of an object");
  requireWithin(limits.maxSegmentationMaskPixels, 1, 1ull << 32, "the most mask pixels of a segmentation");
  requireWithin(limits.maxNameBytes, 16, 65536, "the longest name (bytes)");
  current = limits;
}

unsigned long messageBytesFor(const WireLimits& limits) {
  return static_cast<unsigned long>(3 * limits.maxImagePixels + 8ull * 1024 * 1024);
}

}  // namespace fv::corba
