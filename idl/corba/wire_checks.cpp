#include "idl/corba/wire_checks.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "base/errors.hpp"
#include "base/rect_text.hpp"
#include "idl/corba/wire_error.hpp"

namespace fv::corba {
namespace {

/// 1e-300 as "1e-300", 0.12 as "0.12": a number as a person reads it.
std::string number(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

}  // namespace

void requireFinite(double v, const char* what) {
  if (!std::isfinite(v)) throw WireRefusal(V::BAD_VALUE, what, "", std::string(what) + " is not a finite number");
}

void requireRange(double v, double lo, double hi, const char* what) {
  requireFinite(v, what);
  if (v < lo || v > hi)
    throw WireRefusal(V::BAD_VALUE, what, number(lo) + " to " + number(hi), std::string(what) + " must be " + number(lo) + " to " + number(hi) + ", got " + number(v));
}

std::string toName(const char* text, const char* what, unsigned maxBytes) {
  const std::size_t length = std::strlen(text);
  if (length > maxBytes)
    throw WireRefusal(V::TOO_LARGE, what, std::to_string(maxBytes) + " bytes", std::string(what) + " of " + std::to_string(length) + " bytes: at most " +
                       std::to_string(maxBytes));
  return text;
}

void requireRoiWithinLimits(const cv::Rect& roi, const std::string& what) {
  const WireLimits& limits = wireLimits();
  if (roi.width <= 0 || roi.height <= 0 || roi.x < 0 || roi.y < 0 ||
      static_cast<unsigned>(roi.width) > limits.maxImageSide || static_cast<unsigned>(roi.height) > limits.maxImageSide ||
      1ull * roi.width * roi.height > limits.maxImagePixels || 1ll * roi.x + roi.width > limits.maxImageSide ||
      1ll * roi.y + roi.height > limits.maxImageSide)
    throw WireRefusal(V::OUTSIDE_IMAGE, what.c_str(), std::to_string(wireLimits().maxImageSide) + " a side, " + std::to_string(wireLimits().maxImagePixels) + " pixels", what + " " + std::to_string(roi.width) + "x" + std::to_string(roi.height) + " at " +
                       std::to_string(roi.x) + "," + std::to_string(roi.y) + " is not inside an image of the limits (" +
                       std::to_string(limits.maxImageSide) + " a side, " + std::to_string(limits.maxImagePixels) +
                       " pixels)");
}

}  // namespace fv::corba
