#include "idl/corba/segmentation_conversions.hpp"

#include <cmath>

#include <string>

#include "base/errors.hpp"
#include "idl/corba/image_conversions.hpp"
#include "idl/corba/wire_checks.hpp"
#include "idl/corba/wire_error.hpp"

namespace fv::corba {
namespace {

}  // namespace

HueInterval toInterval(const V::HueInterval& i) {
  if (i.lo < 0 || i.lo >= kHueLevels || i.hi < 0 || i.hi >= kHueLevels)
    throw WireRefusal(V::BAD_VALUE, "hue interval", "0..179", "hue interval [" + std::to_string(i.lo) + "," + std::to_string(i.hi) +
                       "] is outside 0..179");
  return {i.lo, i.hi};
}

V::HueInterval toIdl(const HueInterval& i) {
  return {static_cast<CORBA::Short>(i.lo), static_cast<CORBA::Short>(i.hi)};
}

SegmentationMode toMode(V::SegmentationMode m) {
  switch (m) {
    case V::ROBUST: return SegmentationMode::Robust;
    case V::PAPER: return SegmentationMode::Paper;
    case V::OPEN_LOOP: return SegmentationMode::OpenLoop;
  }
  throw WireRefusal(V::BAD_VALUE, "segmentation mode", "", "unknown segmentation mode " + std::to_string(int(m)));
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
    throw WireRefusal(V::BAD_VALUE, "achromatic saturation limit", "0..1", "achromatic saturation limit must be 0..1, got " + std::to_string(l.minSaturation));
  if (l.minIntensity < 0 || l.minIntensity > 255)
    throw WireRefusal(V::BAD_VALUE, "achromatic intensity limit", "0..255", "achromatic intensity limit must be 0..255, got " + std::to_string(l.minIntensity));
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
    throw WireRefusal(V::BAD_VALUE, "a blob's area", "1 to " + std::to_string(wireLimits().maxImagePixels) + " pixels", "a blob's area must be 1 to " + std::to_string(wireLimits().maxImagePixels) +
                       " pixels, got " + std::to_string(b.area));
  out.area = b.area;
  out.bbox = toRect(b.bbox);
  if (out.bbox.empty() || 1ll * out.bbox.width * out.bbox.height < b.area)
    throw WireRefusal(V::INCONSISTENT, "a blob's box", "", "a blob of " + std::to_string(b.area) + " pixels cannot have a " +
                       std::to_string(out.bbox.width) + "x" + std::to_string(out.bbox.height) + " box");
  requireFinite(b.centroid.x, "blob centroid x");
  requireFinite(b.centroid.y, "blob centroid y");
  if (b.centroid.x < out.bbox.x || b.centroid.x > out.bbox.x + out.bbox.width || b.centroid.y < out.bbox.y ||
      b.centroid.y > out.bbox.y + out.bbox.height)
    throw WireRefusal(V::INCONSISTENT, "a blob's centroid", "", "a blob's centroid lies outside its box");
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

V::RejectReason toIdl(Rejection kind) {
  switch (kind) {
    case Rejection::OutsideSeedSearch: return V::OUTSIDE_SEED_SEARCH;
    case Rejection::Noise: return V::NOISE;
    case Rejection::PoorQuality: return V::POOR_QUALITY;
    case Rejection::Duplicate: return V::DUPLICATE;
    case Rejection::Background: return V::BACKGROUND;
    case Rejection::Merged: return V::MERGED;
  }
  return V::NOISE;
}

V::Segmentation toIdl(const Segmentation& s, WithMasks masks) {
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
    t.mask = masks == WithMasks::Yes ? toIdlMask(o.mask) : V::RunLengthMask{0, 0, {}};
  }
  out.rejected.length(static_cast<CORBA::ULong>(s.rejected.size()));
  for (std::size_t k = 0; k < s.rejected.size(); ++k) {
    const RejectedMinimum& r = s.rejected[k];
    out.rejected[k] = {static_cast<CORBA::Short>(r.interval.lo), static_cast<CORBA::Short>(r.interval.hi),
                       toIdl(r.kind), r.reason.c_str()};
  }
  return out;
}

Segmentation toSegmentation(const V::Segmentation& s, WithMasks masks) {
  Segmentation out;
  out.roi = toRect(s.roi);
  requireRoiWithinLimits(out.roi, "a segmentation's ROI");
  if (s.objects.length() > wireLimits().maxObjects)
    throw WireRefusal(V::TOO_LARGE, "objects", std::to_string(wireLimits().maxObjects) + " objects", "a segmentation of " + std::to_string(s.objects.length()) + " objects: at most " +
                       std::to_string(wireLimits().maxObjects));
  if (s.characteristic.length() > kMaxCharacteristic)
    throw WireRefusal(V::TOO_LARGE, "characteristic", std::to_string(kMaxCharacteristic) + " samples", "a characteristic of " + std::to_string(s.characteristic.length()) + " samples: at most " +
                       std::to_string(kMaxCharacteristic));
  const unsigned long long maskPixels = 1ull * s.objects.length() * out.roi.area();
  if (maskPixels > wireLimits().maxSegmentationMaskPixels)
    throw WireRefusal(V::TOO_LARGE, "object masks", std::to_string(wireLimits().maxSegmentationMaskPixels) + " mask pixels", "a segmentation of " + std::to_string(s.objects.length()) + " object masks of " +
                       sizeText(out.roi.width, out.roi.height) + " is " + std::to_string(maskPixels) +
                       " mask pixels: at most " +
                       std::to_string(wireLimits().maxSegmentationMaskPixels));
  out.mode = toMode(s.mode);
  out.width = s.width;
  // A white balance turns a channel by a factor of a few: 0 blanks it,
  // a negative one is no colour.
  for (int c = 0; c < 3; ++c) requireRange(s.gains[c], 1.0 / 16, 16.0, "colour gain");
  out.gains = {s.gains[0], s.gains[1], s.gains[2]};
  out.limits = toLimits(s.limits);
  requireFinite(s.whiteLevel, "white level");
  if (s.whiteLevel < 0 || s.whiteLevel > 255)
    throw WireRefusal(V::BAD_VALUE, "white level", "0..255", "white level must be 0..255, got " + std::to_string(s.whiteLevel));
  out.whiteLevel = s.whiteLevel;
  for (CORBA::ULong i = 0; i < s.characteristic.length(); ++i) {
    const V::CharacteristicSample& c = s.characteristic[i];
    if (c.segmented < 0 || c.surrounded < 0 || c.surrounded > c.segmented)
      throw WireRefusal(V::BAD_VALUE, "characteristic sample", "", "characteristic sample " + std::to_string(i) + " has n=" + std::to_string(c.segmented) +
                         ", n8=" + std::to_string(c.surrounded));
    // I(i) is a ratio of counts: finite and not negative, or the sample is not one.
    if (!(c.uncertainty >= 0) || !std::isfinite(c.uncertainty))
      throw WireRefusal(V::BAD_VALUE, "characteristic sample", "a finite I >= 0",
                        "characteristic sample " + std::to_string(i) + " has the uncertainty I=" +
                            std::to_string(c.uncertainty) + ": I is finite and not negative");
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
      throw WireRefusal(V::TOO_LARGE, "an object's blobs", std::to_string(wireLimits().maxBlobsPerObject) + " blobs", "an object of " + std::to_string(o.blobs.length()) + " blobs: at most " +
                         std::to_string(wireLimits().maxBlobsPerObject));
    if (masks == WithMasks::Yes) {
      if (o.mask.width == 0 && o.mask.height == 0 && o.mask.runs.length() == 0)
        throw WireRefusal(V::SIZE_MISMATCH, "object mask", "", "object " + std::to_string(k) +
                          "'s mask was not sent (0x0): send the masks, or the segmentation's handle");
      t.mask = toMask(o.mask, out.roi.size(), "object mask");
    }
    unsigned long long area = 0;
    for (CORBA::ULong b = 0; b < o.blobs.length(); ++b) {
      t.blobs.push_back(toBlob(o.blobs[b]));
      if ((t.blobs.back().bbox & out.roi) != t.blobs.back().bbox)
        throw WireRefusal(V::OUTSIDE_IMAGE, "an object's blob", "", "object " + std::to_string(k) + "'s blob " + std::to_string(b) + " lies outside the ROI");
      area += t.blobs.back().area;
    }
    if (area > 1ull * out.roi.area())
      throw WireRefusal(V::INCONSISTENT, "an object's blobs", "", "object " + std::to_string(k) + "'s blobs hold " + std::to_string(area) +
                         " pixels, more than its ROI");
    out.objects.push_back(std::move(t));
  }
  return out;
}

V::SegmentationInput heldSegmentation(const V::SegmentationRef& ref) {
  V::SegmentationInput input;
  input.held(ref);
  return input;
}

V::SegmentationInput inlineSegmentation(const V::Segmentation& whole) {
  V::SegmentationInput input;
  input.whole(whole);
  return input;
}

}  // namespace fv::corba
