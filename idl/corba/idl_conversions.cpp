#include "idl/corba/idl_conversions.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "base/errors.hpp"
#include "base/image_checks.hpp"

namespace fv::corba {
namespace {

int channelsOf(V::PixelFormat f) { return f == V::BGR8 ? 3 : 1; }

std::string dims(unsigned long w, unsigned long h) { return std::to_string(w) + "x" + std::to_string(h); }

void requireFinite(double v, const char* what) {
  if (!std::isfinite(v)) throw InvalidInput(std::string(what) + " is not a finite number");
}

/// 1e-300 as "1e-300", 0.12 as "0.12": a number as a person reads it.
std::string number(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

void requireRange(double v, double lo, double hi, const char* what) {
  requireFinite(v, what);
  if (v < lo || v > hi)
    throw InvalidInput(std::string(what) + " must be " + number(lo) + " to " + number(hi) + ", got " + number(v));
}

/// A ROI a segmentation can have: inside an image of the limits.
void requireRoiWithinLimits(const cv::Rect& roi) {
  const WireLimits& limits = wireLimits();
  if (roi.width <= 0 || roi.height <= 0 || roi.x < 0 || roi.y < 0 ||
      static_cast<unsigned>(roi.width) > limits.maxImageSide || static_cast<unsigned>(roi.height) > limits.maxImageSide ||
      1ull * roi.width * roi.height > limits.maxImagePixels || 1ll * roi.x + roi.width > limits.maxImageSide ||
      1ll * roi.y + roi.height > limits.maxImageSide)
    throw InvalidInput("a segmentation's ROI " + std::to_string(roi.width) + "x" + std::to_string(roi.height) + " at " +
                       std::to_string(roi.x) + "," + std::to_string(roi.y) + " is not inside an image of the limits (" +
                       std::to_string(limits.maxImageSide) + " a side, " + std::to_string(limits.maxImagePixels) +
                       " pixels)");
}

/// The sum of a mask's runs, in 64 bits; InvalidInput past `total`.
unsigned long long runsTotal(const V::RunLengths& runs, unsigned long long total, const char* what) {
  unsigned long long covered = 0;
  for (CORBA::ULong k = 0; k < runs.length(); ++k) {
    if (runs[k] > total - covered)
      throw InvalidInput(std::string(what) + ": its runs cover more than its " + std::to_string(total) + " pixels");
    covered += runs[k];
  }
  return covered;
}

}  // namespace

cv::Mat toMat(const V::Image& image, const char* what) {
  const unsigned long w = image.width, h = image.height;
  if (image.format != V::BGR8 && image.format != V::GRAY8)
    throw InvalidInput(std::string(what) + ": unknown pixel format " + std::to_string(int(image.format)));
  if (w == 0 || h == 0) throw InvalidInput(std::string(what) + " is empty (" + dims(w, h) + ")");
  if (exceedsImageLimits(w, h))
    throw InvalidInput(std::string(what) + " is " + dims(w, h) + ", larger than the limit of " +
                       std::to_string(wireLimits().maxImageSide) + " a side and " +
                       std::to_string(wireLimits().maxImagePixels) + " pixels");
  const unsigned long long expected = 1ull * w * h * channelsOf(image.format);
  if (image.data.length() != expected)
    throw InvalidInput(std::string(what) + " says " + dims(w, h) + (image.format == V::BGR8 ? " BGR8" : " GRAY8") +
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
    throw InvalidInput(std::string(what) + " is " + dims(mask.width, mask.height) + " but must be the ROI's size " +
                       dims(expected.width, expected.height));
  if (expected.width <= 0 || expected.height <= 0)
    throw InvalidInput(std::string(what) + " of " + dims(mask.width, mask.height) + " covers no pixel");
  if (1ull * expected.width * expected.height > wireLimits().maxImagePixels)
    throw InvalidInput(std::string(what) + " of " + dims(mask.width, mask.height) + " is larger than the limit of " +
                       std::to_string(wireLimits().maxImagePixels) + " pixels");
  // The runs are checked before the mask is allocated: a small request
  // must not make the server zero gigabytes first.
  const unsigned long long total = 1ull * expected.width * expected.height;
  const unsigned long long covered = runsTotal(mask.runs, total, what);
  if (covered != total)
    throw InvalidInput(std::string(what) + ": its runs cover " + std::to_string(covered) + " of its " +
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
    throw InvalidInput("rectangle has a negative size: " + std::to_string(r.width) + "x" + std::to_string(r.height));
  // Its far corner must be a pixel position too: 2147483600 + 400 wraps.
  if (1ll * r.x + r.width > std::numeric_limits<int>::max() || 1ll * r.y + r.height > std::numeric_limits<int>::max())
    throw InvalidInput("rectangle " + std::to_string(r.width) + "x" + std::to_string(r.height) + " at " +
                       std::to_string(r.x) + "," + std::to_string(r.y) + " reaches past the largest pixel position");
  return {r.x, r.y, r.width, r.height};
}

std::string toName(const char* text, const char* what, unsigned maxBytes) {
  const std::size_t length = std::strlen(text);
  if (length > maxBytes)
    throw InvalidInput(std::string(what) + " of " + std::to_string(length) + " bytes: at most " +
                       std::to_string(maxBytes));
  return text;
}

V::Rect toIdl(const cv::Rect& r) { return {r.x, r.y, r.width, r.height}; }

HueInterval toInterval(const V::HueInterval& i) {
  if (i.lo < 0 || i.lo >= kHueLevels || i.hi < 0 || i.hi >= kHueLevels)
    throw InvalidInput("hue interval [" + std::to_string(i.lo) + "," + std::to_string(i.hi) +
                       "] is outside 0..179");
  return {i.lo, i.hi};
}

V::HueInterval toIdl(const HueInterval& i) {
  return {static_cast<CORBA::Short>(i.lo), static_cast<CORBA::Short>(i.hi)};
}

V::TimeStamp toIdl(std::chrono::system_clock::time_point t) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  return {static_cast<CORBA::LongLong>(ns / 1000000000), static_cast<CORBA::ULong>(ns % 1000000000)};
}

std::chrono::system_clock::time_point toTimePoint(const V::TimeStamp& t) {
  // 0 to the year 2255: the clock counts nanoseconds in 64 bits, which end
  // at 9.22e9 s (a stamp of 1e11 s would overflow them).
  if (t.seconds < 0 || t.seconds > 9000000000ll || t.nanoseconds >= 1000000000u)
    throw InvalidInput("a time stamp of " + std::to_string(t.seconds) + " s and " + std::to_string(t.nanoseconds) +
                       " ns: expected 0 to 9e9 s and under 1e9 ns");
  return std::chrono::system_clock::time_point(std::chrono::duration_cast<std::chrono::system_clock::duration>(
      std::chrono::seconds(t.seconds) + std::chrono::nanoseconds(t.nanoseconds)));
}

RectifiedGeometry toGeometry(const V::Geometry& g) {
  RectifiedGeometry out{g.focalPx, g.cx, g.cy, g.baseline};
  if (g.focalPx == 0 && g.cx == 0 && g.cy == 0 && g.baseline == 0) return out;  // a pair without calibration
  // Ranges a real camera has: a focal length of 1e-300 px would make the size
  // uncertainties NaN.
  requireRange(g.focalPx, 1.0, 1e5, "focal length (px)");
  requireRange(g.baseline, 1e-4, 10.0, "baseline (m)");
  requireRange(g.cx, -1e5, 1e5, "principal point x");
  requireRange(g.cy, -1e5, 1e5, "principal point y");
  out.validate();
  return out;
}

V::Geometry toIdl(const RectifiedGeometry& g) { return {g.focalPx, g.cx, g.cy, g.baseline}; }

SegmentationMode toMode(V::SegmentationMode m) {
  switch (m) {
    case V::ROBUST: return SegmentationMode::Robust;
    case V::PAPER: return SegmentationMode::Paper;
    case V::OPEN_LOOP: return SegmentationMode::OpenLoop;
  }
  throw InvalidInput("unknown segmentation mode " + std::to_string(int(m)));
}

V::SegmentationMode toIdl(SegmentationMode m) {
  switch (m) {
    case SegmentationMode::Robust: return V::ROBUST;
    case SegmentationMode::Paper: return V::PAPER;
    case SegmentationMode::OpenLoop: return V::OPEN_LOOP;
  }
  return V::ROBUST;
}

V::AchromaticLimits toIdl(const AchromaticLimits& l) { return {l.enabled, l.minSaturation, l.minIntensity}; }

AchromaticLimits toLimits(const V::AchromaticLimits& l) {
  requireFinite(l.minSaturation, "achromatic saturation limit");
  if (l.minSaturation < 0 || l.minSaturation > 1)
    throw InvalidInput("achromatic saturation limit must be 0..1, got " + std::to_string(l.minSaturation));
  if (l.minIntensity < 0 || l.minIntensity > 255)
    throw InvalidInput("achromatic intensity limit must be 0..255, got " + std::to_string(l.minIntensity));
  return {static_cast<bool>(l.enabled), l.minSaturation, static_cast<int>(l.minIntensity)};
}

V::Blob toIdl(const Blob& b) {
  V::Blob out;
  out.area = b.area;
  out.bbox = toIdl(b.bbox);
  out.centroid = {b.centroid.x, b.centroid.y};
  const cv::Moments& m = b.moments;
  const double central[7] = {m.mu20, m.mu11, m.mu02, m.mu30, m.mu21, m.mu12, m.mu03};
  for (int k = 0; k < 7; ++k) {
    out.central[k] = central[k];
    out.hu[k] = b.hu[k];
  }
  out.dominant = b.dominant;
  return out;
}

Blob toBlob(const V::Blob& b) {
  Blob out;
  // A blob is at least one pixel, and no more than its box holds: an area
  // of 0 would give a NaN centroid, one of 2^31-1 a wrapped object area.
  if (b.area < 1 || 1ull * b.area > wireLimits().maxImagePixels)
    throw InvalidInput("a blob's area must be 1 to " + std::to_string(wireLimits().maxImagePixels) +
                       " pixels, got " + std::to_string(b.area));
  out.area = b.area;
  out.bbox = toRect(b.bbox);
  if (out.bbox.empty() || 1ll * out.bbox.width * out.bbox.height < b.area)
    throw InvalidInput("a blob of " + std::to_string(b.area) + " pixels cannot have a " +
                       std::to_string(out.bbox.width) + "x" + std::to_string(out.bbox.height) + " box");
  requireFinite(b.centroid.x, "blob centroid x");
  requireFinite(b.centroid.y, "blob centroid y");
  if (b.centroid.x < out.bbox.x || b.centroid.x > out.bbox.x + out.bbox.width || b.centroid.y < out.bbox.y ||
      b.centroid.y > out.bbox.y + out.bbox.height)
    throw InvalidInput("a blob's centroid lies outside its box");
  out.centroid = {b.centroid.x, b.centroid.y};
  for (int k = 0; k < 7; ++k) {
    requireFinite(b.central[k], "a blob's central moment");
    requireFinite(b.hu[k], "a blob's Hu moment");
  }
  out.moments.m00 = b.area;
  out.moments.mu20 = b.central[0];
  out.moments.mu11 = b.central[1];
  out.moments.mu02 = b.central[2];
  out.moments.mu30 = b.central[3];
  out.moments.mu21 = b.central[4];
  out.moments.mu12 = b.central[5];
  out.moments.mu03 = b.central[6];
  for (int k = 0; k < 7; ++k) out.hu[k] = b.hu[k];
  out.dominant = b.dominant;
  return out;
}

V::Segmentation toIdl(const Segmentation& s) {
  V::Segmentation out;
  out.roi = toIdl(s.roi);
  out.mode = toIdl(s.mode);
  out.width = static_cast<CORBA::Short>(s.width);
  out.gains[0] = s.gains.blue;
  out.gains[1] = s.gains.green;
  out.gains[2] = s.gains.red;
  out.limits = toIdl(s.limits);
  out.whiteLevel = s.whiteLevel;
  out.characteristic.length(static_cast<CORBA::ULong>(s.characteristic.size()));
  for (std::size_t i = 0; i < s.characteristic.size(); ++i) {
    const CharacteristicSample& c = s.characteristic[i];
    out.characteristic[i] = {static_cast<CORBA::Short>(c.increment), toIdl(c.interval), c.segmented, c.surrounded,
                             c.uncertainty};
  }
  out.objects.length(static_cast<CORBA::ULong>(s.objects.size()));
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const SegmentedObject& o = s.objects[k];
    V::SegmentedObject& t = out.objects[k];
    t.increment = static_cast<CORBA::Short>(o.increment);
    t.interval = toIdl(o.interval);
    t.uncertainty = o.uncertainty;
    t.colour = o.colour.c_str();
    t.blobs.length(static_cast<CORBA::ULong>(o.blobs.size()));
    for (std::size_t b = 0; b < o.blobs.size(); ++b) t.blobs[b] = toIdl(o.blobs[b]);
    t.mask = toIdlMask(o.mask);
  }
  out.rejected.length(static_cast<CORBA::ULong>(s.rejected.size()));
  for (std::size_t k = 0; k < s.rejected.size(); ++k)
    out.rejected[k] = (toString(s.rejected[k].interval) + " " + s.rejected[k].reason).c_str();
  return out;
}

Segmentation toSegmentation(const V::Segmentation& s) {
  Segmentation out;
  out.roi = toRect(s.roi);
  requireRoiWithinLimits(out.roi);
  if (s.objects.length() > wireLimits().maxObjects)
    throw InvalidInput("a segmentation of " + std::to_string(s.objects.length()) + " objects: at most " +
                       std::to_string(wireLimits().maxObjects));
  if (s.characteristic.length() > kMaxCharacteristic)
    throw InvalidInput("a characteristic of " + std::to_string(s.characteristic.length()) + " samples: at most " +
                       std::to_string(kMaxCharacteristic));
  const unsigned long long maskPixels = 1ull * s.objects.length() * out.roi.area();
  if (maskPixels > wireLimits().maxSegmentationMaskPixels)
    throw InvalidInput("a segmentation of " + std::to_string(s.objects.length()) + " object masks of " +
                       dims(out.roi.width, out.roi.height) + " is " + std::to_string(maskPixels) +
                       " mask pixels: at most " +
                       std::to_string(wireLimits().maxSegmentationMaskPixels));
  out.mode = toMode(s.mode);
  out.width = s.width;
  for (int c = 0; c < 3; ++c) requireFinite(s.gains[c], "colour gain");
  out.gains = {s.gains[0], s.gains[1], s.gains[2]};
  out.limits = toLimits(s.limits);
  requireFinite(s.whiteLevel, "white level");
  if (s.whiteLevel < 0 || s.whiteLevel > 255)
    throw InvalidInput("white level must be 0..255, got " + std::to_string(s.whiteLevel));
  out.whiteLevel = s.whiteLevel;
  for (CORBA::ULong i = 0; i < s.characteristic.length(); ++i) {
    const V::CharacteristicSample& c = s.characteristic[i];
    if (c.segmented < 0 || c.surrounded < 0 || c.surrounded > c.segmented)
      throw InvalidInput("characteristic sample " + std::to_string(i) + " has n=" + std::to_string(c.segmented) +
                         ", n8=" + std::to_string(c.surrounded));
    out.characteristic.push_back({c.increment, toInterval(c.interval), c.segmented, c.surrounded, c.uncertainty});
  }
  for (CORBA::ULong k = 0; k < s.objects.length(); ++k) {
    const V::SegmentedObject& o = s.objects[k];
    SegmentedObject t;
    t.increment = o.increment;
    t.interval = toInterval(o.interval);
    requireFinite(o.uncertainty, "an object's uncertainty");
    t.uncertainty = o.uncertainty;
    t.colour = toName(o.colour.in(), "an object's colour name");
    if (o.blobs.length() > wireLimits().maxBlobsPerObject)
      throw InvalidInput("an object of " + std::to_string(o.blobs.length()) + " blobs: at most " +
                         std::to_string(wireLimits().maxBlobsPerObject));
    t.mask = toMask(o.mask, out.roi.size(), "object mask");
    unsigned long long area = 0;
    for (CORBA::ULong b = 0; b < o.blobs.length(); ++b) {
      t.blobs.push_back(toBlob(o.blobs[b]));
      if ((t.blobs.back().bbox & out.roi) != t.blobs.back().bbox)
        throw InvalidInput("object " + std::to_string(k) + "'s blob " + std::to_string(b) + " lies outside the ROI");
      area += t.blobs.back().area;
    }
    if (area > 1ull * out.roi.area())
      throw InvalidInput("object " + std::to_string(k) + "'s blobs hold " + std::to_string(area) +
                         " pixels, more than its ROI");
    out.objects.push_back(std::move(t));
  }
  return out;
}

V::ObjectFeatures toIdl(const ObjectFeatures& f) {
  V::ObjectFeatures out;
  out.colour = f.colour.c_str();
  out.interval = toIdl(f.interval);
  out.uncertainty = f.uncertainty;
  out.area = f.area;
  out.blobCount = f.blobCount;
  out.dominant = toIdl(f.dominant);
  out.extent = toIdl(f.extent);
  out.groupedBlobs = f.groupedBlobs;
  out.metric = V::MetricFeatures{};
  out.metric.known = f.metric.has_value();
  if (f.metric) {
    const MetricFeatures& m = *f.metric;
    out.metric = {true, m.position.x(), m.position.y(), m.position.z(), m.height, m.width,
                  m.depthUncertainty, m.sizeUncertainty, m.disparity};
  }
  return out;
}

ObjectFeatures toFeatures(const V::ObjectFeatures& f) {
  ObjectFeatures out;
  out.interval = toInterval(f.interval);
  out.uncertainty = f.uncertainty;
  out.area = f.area;
  out.blobCount = f.blobCount;
  out.dominant = toBlob(f.dominant);
  out.extent = toBlob(f.extent);
  if (f.groupedBlobs < 1 || f.groupedBlobs > std::max<CORBA::Long>(f.blobCount, 1))
    throw InvalidInput("an object of " + std::to_string(f.blobCount) + " blobs cannot group " +
                       std::to_string(f.groupedBlobs));
  out.groupedBlobs = f.groupedBlobs;
  const WireLimits& limits = wireLimits();
  if (f.area < 0 || 1ull * f.area > limits.maxImagePixels || f.blobCount < 0 ||
      1ul * f.blobCount > limits.maxBlobsPerObject)
    throw InvalidInput("an object of " + std::to_string(f.area) + " pixels in " + std::to_string(f.blobCount) +
                       " blobs: expected 0 to " + std::to_string(limits.maxImagePixels) + " pixels and 0 to " +
                       std::to_string(limits.maxBlobsPerObject) + " blobs");
  out.colour = toName(f.colour.in(), "an object's colour name");
  requireFinite(f.uncertainty, "an object's uncertainty");
  if (f.metric.known) {
    for (double v : {f.metric.x, f.metric.y, f.metric.z, f.metric.height, f.metric.width, f.metric.depthUncertainty,
                     f.metric.sizeUncertainty, f.metric.disparity})
      requireFinite(v, "a metric feature");
    MetricFeatures m;
    m.position = {f.metric.x, f.metric.y, f.metric.z};
    m.height = f.metric.height;
    m.width = f.metric.width;
    m.depthUncertainty = f.metric.depthUncertainty;
    m.sizeUncertainty = f.metric.sizeUncertainty;
    m.disparity = f.metric.disparity;
    out.metric = m;
  }
  return out;
}

RoiSource toRoiSource(V::RoiSource source) {
  switch (source) {
    case V::FROM_CONTAINER: return RoiSource::Container;
    case V::FROM_PIXEL: return RoiSource::Pixel;
    case V::FROM_TRUTH: return RoiSource::Truth;
  }
  throw InvalidInput("unknown ROI source " + std::to_string(int(source)));
}

ContainerRoi toContainerRoi(const V::ROI& roi) {
  if (roi.source != V::FROM_CONTAINER) throw InvalidInput("the ROI is not a container's");
  if (roi.corners.length() != 4)
    throw InvalidInput("a container's ROI has 4 corners, this one " + std::to_string(roi.corners.length()));
  ContainerRoi out;
  out.name = toName(roi.container.in(), "a container name");
  out.rect = toRect(roi.box);
  for (CORBA::ULong k = 0; k < 4; ++k) {
    requireFinite(roi.corners[k].x, "ROI corner x");
    requireFinite(roi.corners[k].y, "ROI corner y");
    out.corners[k] = {roi.corners[k].x, roi.corners[k].y};
  }
  out.inliers = roi.inliers;
  out.confidence = roi.confidence;
  // A remote client that builds its own ROI (storeLook) may not say how it
  // was found: the path then stays the default, a search.
  if (*roi.method.in()) out.path = toFindPath(roi.method.in());
  return out;
}

V::ROI toIdl(const ContainerRoi& found) {
  V::ROI out;
  out.box = toIdl(found.rect);
  out.source = V::FROM_CONTAINER;
  out.container = found.name.c_str();
  out.corners.length(4);
  for (CORBA::ULong k = 0; k < 4; ++k) out.corners[k] = {found.corners[k].x, found.corners[k].y};
  out.inliers = found.inliers;
  out.confidence = found.confidence;
  out.iterations = 0;
  out.method = toString(found.path);
  return out;
}

std::optional<ContainerLocator::Corners> toCorners(const V::Points& points) {
  if (points.length() == 0) return std::nullopt;
  if (points.length() != 4)
    throw InvalidInput("a container's last-seen corners are 4 points or none, got " +
                       std::to_string(points.length()));
  ContainerLocator::Corners out;
  for (CORBA::ULong k = 0; k < 4; ++k) {
    requireFinite(points[k].x, "last-seen corner x");
    requireFinite(points[k].y, "last-seen corner y");
    out[k] = {points[k].x, points[k].y};
  }
  return out;
}

V::Points toIdl(const std::optional<ContainerLocator::Corners>& corners) {
  V::Points out;
  if (!corners) return out;
  out.length(4);
  for (CORBA::ULong k = 0; k < 4; ++k) out[k] = {(*corners)[k].x, (*corners)[k].y};
  return out;
}

V::FrameInfo toFrameInfo(const StereoFrame& frame, const RectifiedGeometry& geometry, const std::string& store,
                         std::uint64_t handle, V::AcquireStereo_ptr source) {
  V::FrameInfo out;
  out.frame.store = store.c_str();
  out.frame.id = handle;
  out.frame.source = V::AcquireStereo::_duplicate(source);
  out.width = frame.left.cols;
  out.height = frame.left.rows;
  out.stamp = toIdl(frame.stamp);
  out.frameNumber = frame.sequence;
  out.calibrationId = frame.calibrationId.c_str();
  out.rectified = frame.rectified;
  out.pairGeometry = toIdl(geometry);
  return out;
}

StereoFrame toFrameFacts(const V::FrameInfo& info) {
  if (info.width == 0 || info.height == 0 || info.width > wireLimits().maxImageSide ||
      info.height > wireLimits().maxImageSide)
    throw InvalidInput("a frame of " + dims(info.width, info.height) + " pixels: expected 1.." +
                       std::to_string(wireLimits().maxImageSide) + " a side");
  StereoFrame out;
  out.stamp = toTimePoint(info.stamp);
  out.sequence = info.frameNumber;
  out.calibrationId = info.calibrationId.in();
  out.rectified = info.rectified;
  return out;
}

V::StoredObject toIdl(const ObjectSighting& s) {
  const ObjectRecord& o = s.object;
  V::StoredObject out;
  out.id = o.id;
  out.container = o.container.c_str();
  out.objectClass = o.objectClass.c_str();
  out.ageSeconds = s.ageSeconds;
  V::ObjectFeatures& f = out.features;
  f.colour = o.colour.c_str();
  f.interval = {static_cast<CORBA::Short>(o.intervalLo), static_cast<CORBA::Short>(o.intervalHi)};
  f.uncertainty = o.uncertainty;
  f.area = o.area;
  f.blobCount = 1;
  f.dominant = V::Blob{};
  f.dominant.area = o.area;
  f.dominant.bbox = {o.bbox.x, o.bbox.y, o.bbox.width, o.bbox.height};
  f.dominant.centroid = {o.centroid.x, o.centroid.y};
  for (int k = 0; k < 7; ++k) {
    f.dominant.hu[k] = o.hu[k];
    f.dominant.central[k] = 0;
  }
  f.dominant.dominant = true;
  f.extent = f.dominant;
  f.groupedBlobs = 1;
  const PixelRect box = o.extent.value_or(o.bbox);
  out.extent = {box.x, box.y, box.width, box.height};
  f.metric = V::MetricFeatures{};
  if (o.metric)
    f.metric = {true, o.metric->x, o.metric->y, o.metric->z, o.metric->height, o.metric->width,
                o.metric->depthUncertainty.value_or(0), o.metric->sizeUncertainty.value_or(0), 0};
  return out;
}

}  // namespace fv::corba
