#include "worldmodel/records.hpp"

#include <cmath>
#include <map>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <utility>

#include "base/errors.hpp"

namespace fv {
namespace {

// One table per enum, so that both directions and the error message listing
// the known names come from the same place.
template <class Enum>
using NameTable = std::pair<Enum, const char*>;

constexpr NameTable<Outcome> kOutcomes[] = {{Outcome::Succeeded, "succeeded"},
                                            {Outcome::Failed, "failed"},
                                            {Outcome::Timeout, "timeout"},
                                            {Outcome::Aborted, "aborted"}};
constexpr NameTable<EventKind> kEventKinds[] = {
    {EventKind::Started, "started"}, {EventKind::Succeeded, "succeeded"},
    {EventKind::Failed, "failed"},   {EventKind::Timeout, "timeout"},
    {EventKind::Retry, "retry"},     {EventKind::Info, "info"}};
constexpr NameTable<RoiSource> kRoiSources[] = {{RoiSource::Container, "container"},
                                                {RoiSource::Pixel, "pixel"},
                                                {RoiSource::Truth, "truth"}};

template <class Enum, std::size_t N>
const char* nameOf(const NameTable<Enum> (&table)[N], Enum value) {
  for (const auto& [v, name] : table)
    if (v == value) return name;
  throw InvalidInput("enum value " + std::to_string(static_cast<int>(value)) + " has no name");
}

template <class Enum, std::size_t N>
Enum valueOf(const NameTable<Enum> (&table)[N], const std::string& text, const char* what) {
  for (const auto& [v, name] : table)
    if (text == name) return v;
  std::string known;
  for (const auto& entry : table) known += std::string(known.empty() ? "" : ", ") + entry.second;
  throw InvalidInput(std::string("unknown ") + what + " '" + text + "' (known: " + known + ")");
}

void requireFinite(double value, const std::string& what) {
  if (!std::isfinite(value)) throw InvalidInput(what + " must be a finite number, got " +
                                                std::to_string(value));
}

void requireNonNegative(double value, const std::string& what) {
  requireFinite(value, what);
  if (value < 0) throw InvalidInput(what + " must not be negative, got " + std::to_string(value));
}

void requireHue(int value, const std::string& what) {
  if (value < 0 || value > 179)
    throw InvalidInput(what + " " + std::to_string(value) + " is outside the hue range 0..179");
}

void requirePositiveSize(int width, int height, const std::string& what) {
  if (width <= 0 || height <= 0)
    throw InvalidInput(what + " must have a positive size, got " + std::to_string(width) + "x" +
                       std::to_string(height));
}

void requireId(RowId id, const char* what) {
  if (id <= 0) throw InvalidInput(std::string(what) + " id must be positive, got " +
                                  std::to_string(id));
}

}  // namespace

const char* toString(Outcome outcome) { return nameOf(kOutcomes, outcome); }
const char* toString(EventKind kind) { return nameOf(kEventKinds, kind); }
const char* toString(RoiSource source) { return nameOf(kRoiSources, source); }
Outcome outcomeFromString(const std::string& text) {
  return valueOf(kOutcomes, text, "outcome");
}
EventKind eventKindFromString(const std::string& text) {
  return valueOf(kEventKinds, text, "event kind");
}
RoiSource roiSourceFromString(const std::string& text) {
  return valueOf(kRoiSources, text, "ROI source");
}

void requireName(const std::string& value, const char* what) {
  const bool blank = std::all_of(value.begin(), value.end(),
                                 [](unsigned char c) { return std::isspace(c) != 0; });
  if (blank) throw InvalidInput(std::string(what) + " must not be empty");
}

void validate(const FrameRecord& frame) {
  requireFinite(frame.stamp, "frame stamp");
  requireName(frame.source, "frame source");
  requirePositiveSize(frame.width, frame.height, "frame");
}

void validate(const RoiRecord& roi) {
  requireId(roi.frame, "ROI frame");
  if (roi.source == RoiSource::Container) requireName(roi.container, "container name of a container ROI");
  requirePositiveSize(roi.rect.width, roi.rect.height, "ROI rect");
  if (roi.rect.x < 0 || roi.rect.y < 0)
    throw InvalidInput("ROI rect origin must not be negative, got (" + std::to_string(roi.rect.x) +
                       "," + std::to_string(roi.rect.y) + ")");
  for (std::size_t i = 0; i < roi.corners.size(); ++i) {
    requireFinite(roi.corners[i].x, "ROI corner " + std::to_string(i) + " x");
    requireFinite(roi.corners[i].y, "ROI corner " + std::to_string(i) + " y");
  }
  if (roi.inliers && *roi.inliers < 0)
    throw InvalidInput("ROI inliers must not be negative, got " + std::to_string(*roi.inliers));
  if (roi.confidence) {
    requireFinite(*roi.confidence, "ROI confidence");
    if (*roi.confidence < 0 || *roi.confidence > 1)
      throw InvalidInput("ROI confidence must be in 0..1, got " + std::to_string(*roi.confidence));
  }
}

void validate(const SegmentationRecord& s) {
  requireId(s.frame, "segmentation frame");
  if (s.roi) requireId(*s.roi, "segmentation ROI");
  if (s.mode != "robust" && s.mode != "paper" && s.mode != "open-loop")
    throw InvalidInput("unknown segmentation mode '" + s.mode + "' (known: robust, paper, open-loop)");
  if (s.width < 1 || s.width > 179)
    throw InvalidInput("segmentation width " + std::to_string(s.width) + " is outside 1..179");
  if (s.characteristic.empty() || s.characteristic.size() > 180)
    throw InvalidInput("a characteristic has 1..180 samples, got " +
                       std::to_string(s.characteristic.size()));
  for (std::size_t i = 0; i < s.characteristic.size(); ++i) {
    const CharacteristicCount& c = s.characteristic[i];
    if (c.surrounded < 0 || c.surrounded > c.segmented)
      throw InvalidInput("characteristic sample " + std::to_string(i) + ": need 0 <= n8 <= n, got n=" +
                         std::to_string(c.segmented) + " n8=" + std::to_string(c.surrounded));
  }
}

void validate(const ShapeRecord& shape) {
  static const std::map<std::string, std::size_t> dimensions{{"standing_cylinder", 2}, {"lying_bar", 2}, {"box", 3}};
  const auto kind = dimensions.find(shape.kind);
  if (kind == dimensions.end())
    throw InvalidInput("shape kind must be standing_cylinder, lying_bar or box, got '" + shape.kind + "'");
  if (shape.dimensions.size() != kind->second || shape.dimensionSigmas.size() != kind->second)
    throw InvalidInput("a " + shape.kind + " has " + std::to_string(kind->second) + " dimensions and sigmas, got " +
                       std::to_string(shape.dimensions.size()) + " and " + std::to_string(shape.dimensionSigmas.size()));
  // Nothing the arm reaches is past 100 m: a larger value is a broken fit.
  const auto metres = [](double v, const std::string& what) {
    if (!(std::abs(v) <= 100)) throw InvalidInput(what + " must be finite and within 100 m, got " + std::to_string(v));
  };
  for (std::size_t i = 0; i < 3; ++i) metres(shape.position[i], "shape position"), metres(shape.positionSigma[i], "shape position sigma");
  for (double r : shape.rotation) metres(r, "shape rotation");
  for (double d : shape.dimensions) metres(d, "shape dimension");
  for (double d : shape.dimensionSigmas) metres(d, "shape dimension sigma");
  for (const auto& p : shape.featurePoints)
    for (double c : p) metres(c, "shape feature point");
  requireNonNegative(shape.axisSigmaDegrees, "shape axis sigma");
}

void validate(const ObjectRecord& o) {
  requireName(o.colour, "object colour");
  requireHue(o.intervalLo, "object interval lo");
  requireHue(o.intervalHi, "object interval hi");
  requireHue(o.increment, "object increment");
  requireNonNegative(o.uncertainty, "object uncertainty");
  if (o.area <= 0) throw InvalidInput("object area must be positive, got " + std::to_string(o.area));
  requirePositiveSize(o.bbox.width, o.bbox.height, "object bbox");
  if (o.extent) {
    const PixelRect& e = *o.extent;
    const PixelRect& b = o.bbox;
    if (b.x < e.x || b.y < e.y || b.x + b.width > e.x + e.width || b.y + b.height > e.y + e.height)
      throw InvalidInput("object extent " + std::to_string(e.width) + "x" + std::to_string(e.height) + " at " +
                         std::to_string(e.x) + "," + std::to_string(e.y) + " does not hold its dominant blob's box " +
                         std::to_string(b.width) + "x" + std::to_string(b.height) + " at " + std::to_string(b.x) +
                         "," + std::to_string(b.y));
  }
  if (o.shape) validate(*o.shape);
  requireFinite(o.centroid.x, "object centroid x");
  requireFinite(o.centroid.y, "object centroid y");
  for (std::size_t i = 0; i < o.hu.size(); ++i)
    requireFinite(o.hu[i], "object Hu moment " + std::to_string(i + 1));
  if (!o.metric) return;
  const MetricRecord& m = *o.metric;
  requireFinite(m.x, "object position x");
  requireFinite(m.y, "object position y");
  requireFinite(m.z, "object position z");
  requireNonNegative(m.height, "object metric height");
  requireNonNegative(m.width, "object metric width");
  if (m.depthUncertainty) requireNonNegative(*m.depthUncertainty, "object depth uncertainty");
  if (m.sizeUncertainty) requireNonNegative(*m.sizeUncertainty, "object size uncertainty");
}

}  // namespace fv
