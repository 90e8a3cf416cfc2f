#include "idl/corba/image_conversions.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "base/errors.hpp"
#include "base/image_checks.hpp"
#include "idl/corba/wire_checks.hpp"
#include "idl/corba/wire_error.hpp"

namespace fv::corba {
namespace {

int channelsOf(V::PixelFormat f) { return f == V::BGR8 ? 3 : 1; }

/// The sum of a mask's runs, in 64 bits; InvalidInput past `total`.
unsigned long long runsTotal(const V::RunLengths& runs, unsigned long long total, const char* what) {
  unsigned long long covered = 0;
  for (CORBA::ULong k = 0; k < runs.length(); ++k) {
    if (runs[k] > total - covered)
      throw WireRefusal(V::SIZE_MISMATCH, what, "", std::string(what) + ": its runs cover more than its " + std::to_string(total) + " pixels");
    covered += runs[k];
  }
  return covered;
}

}  // namespace


cv::Mat toMat(const V::Image& image, const char* what) {
  const unsigned long w = image.width, h = image.height;
  if (image.format != V::BGR8 && image.format != V::GRAY8)
    throw WireRefusal(V::BAD_VALUE, what, "", std::string(what) + ": unknown pixel format " + std::to_string(int(image.format)));
  if (w == 0 || h == 0) throw WireRefusal(V::BAD_VALUE, what, "", std::string(what) + " is empty (" + sizeText(w, h) + ")");
  if (exceedsImageLimits(w, h))
    throw WireRefusal(V::TOO_LARGE, what, std::to_string(wireLimits().maxImageSide) + " a side, " + std::to_string(wireLimits().maxImagePixels) + " pixels", std::string(what) + " is " + sizeText(w, h) + ", larger than the limit of " +
                       std::to_string(wireLimits().maxImageSide) + " a side and " +
                       std::to_string(wireLimits().maxImagePixels) + " pixels");
  const unsigned long long expected = 1ull * w * h * channelsOf(image.format);
  if (image.data.length() != expected)
    throw WireRefusal(V::SIZE_MISMATCH, what, "", std::string(what) + " says " + sizeText(w, h) + (image.format == V::BGR8 ? " BGR8" : " GRAY8") +
                       ", that is " + std::to_string(expected) + " bytes, but carries " +
                       std::to_string(image.data.length()));
  const int type = image.format == V::BGR8 ? CV_8UC3 : CV_8UC1;
  // The servant only reads: a view is safe for the duration of the call.
  return cv::Mat(static_cast<int>(h), static_cast<int>(w), type,
                 const_cast<CORBA::Octet*>(image.data.get_buffer()));
}

void copyToIdl(const cv::Mat& image, V::Image& out) {
  requireImage(image, "an image on the wire", {CV_8UC3, CV_8UC1}, EmptyImage::allowed);
  out.width = image.cols;
  out.height = image.rows;
  out.format = image.channels() == 3 ? V::BGR8 : V::GRAY8;
  const std::size_t rowBytes = image.cols * image.elemSize();
  out.data.length(static_cast<CORBA::ULong>(rowBytes * image.rows));
  // Row by row: a ROI of a larger image goes out without a clone first.
  for (int y = 0; y < image.rows; ++y) std::memcpy(out.data.get_buffer() + y * rowBytes, image.ptr(y), rowBytes);
}

V::Image toIdl(const cv::Mat& image) {
  V::Image out;
  copyToIdl(image, out);
  return out;
}

V::ImageInput inlineImage(const cv::Mat& image) { return inlineImage(toIdl(image)); }

V::ImageInput inlineImage(const V::Image& image) {
  V::ImageInput in;
  in.pixels(image);
  return in;
}

V::RunLengthMask toIdlMask(const cv::Mat& mask) {
  requireImage(mask, "a mask on the wire", {CV_8UC1}, EmptyImage::allowed);
  std::vector<CORBA::ULong> runs;
  bool inObject = false;
  CORBA::ULong run = 0;
  const auto isObject = [](uchar v) { return v != 0; };
  for (int y = 0; y < mask.rows; ++y) {
    const uchar* p = mask.ptr(y);
    const uchar* const end = p + mask.cols;
    while (p != end) {
      const uchar* next = inObject ? std::find(p, end, uchar(0)) : std::find_if(p, end, isObject);
      run += static_cast<CORBA::ULong>(next - p);
      p = next;
      if (p == end) break;  // the run goes on in the next row
      runs.push_back(run);
      run = 0;
      inObject = !inObject;
    }
  }
  runs.push_back(run);
  V::RunLengthMask out;
  out.width = mask.cols;
  out.height = mask.rows;
  out.runs.length(static_cast<CORBA::ULong>(runs.size()));
  std::copy(runs.begin(), runs.end(), out.runs.get_buffer());
  return out;
}

cv::Mat toMask(const V::RunLengthMask& mask, cv::Size expected, const char* what) {
  if (mask.width != static_cast<unsigned long>(expected.width) ||
      mask.height != static_cast<unsigned long>(expected.height))
    throw WireRefusal(V::SIZE_MISMATCH, what, "", std::string(what) + " is " + sizeText(mask.width, mask.height) + " but must be the ROI's size " +
                       sizeText(expected.width, expected.height));
  if (expected.width <= 0 || expected.height <= 0)
    throw WireRefusal(V::BAD_VALUE, what, "", std::string(what) + " of " + sizeText(mask.width, mask.height) + " covers no pixel");
  if (1ull * expected.width * expected.height > wireLimits().maxImagePixels)
    throw WireRefusal(V::TOO_LARGE, what, std::to_string(wireLimits().maxImagePixels) + " pixels", std::string(what) + " of " + sizeText(mask.width, mask.height) + " is larger than the limit of " +
                       std::to_string(wireLimits().maxImagePixels) + " pixels");
  // The runs are checked before the mask is allocated: a small request
  // must not make the server zero gigabytes first.
  const unsigned long long total = 1ull * expected.width * expected.height;
  const unsigned long long covered = runsTotal(mask.runs, total, what);
  if (covered != total)
    throw WireRefusal(V::SIZE_MISMATCH, what, "", std::string(what) + ": its runs cover " + std::to_string(covered) + " of its " +
                       std::to_string(total) + " pixels");
  cv::Mat out(expected, CV_8UC1, cv::Scalar(0));
  unsigned long long at = 0;
  bool inObject = false;
  for (CORBA::ULong k = 0; k < mask.runs.length(); ++k, inObject = !inObject) {
    if (inObject) std::memset(out.data + at, 255, mask.runs[k]);
    at += mask.runs[k];
  }
  return out;
}

cv::Rect toRect(const V::Rect& r) {
  if (r.width < 0 || r.height < 0)
    throw WireRefusal(V::BAD_VALUE, "rectangle", "", "rectangle has a negative size: " + std::to_string(r.width) + "x" + std::to_string(r.height));
  // Its far corner must be a pixel position too: 2147483600 + 400 wraps.
  if (1ll * r.x + r.width > std::numeric_limits<int>::max() || 1ll * r.y + r.height > std::numeric_limits<int>::max())
    throw WireRefusal(V::OUTSIDE_IMAGE, "rectangle", "2147483647", "rectangle " + std::to_string(r.width) + "x" + std::to_string(r.height) + " at " +
                       std::to_string(r.x) + "," + std::to_string(r.y) + " reaches past the largest pixel position");
  return {r.x, r.y, r.width, r.height};
}

V::Rect toIdl(const cv::Rect& r) { return {r.x, r.y, r.width, r.height}; }

}  // namespace fv::corba
