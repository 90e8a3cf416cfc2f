#include "skills/features/object_features.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "base/rect_text.hpp"
#include "skills/colour/colour.hpp"
#include "skills/reconstruction/silhouette.hpp"

namespace fv {
namespace {

ObjectFeatures planar(const SegmentedObject& o) {
  ObjectFeatures f;
  f.colour = o.colour;
  f.interval = o.interval;
  f.uncertainty = o.uncertainty;
  f.area = o.area();
  f.blobCount = static_cast<int>(o.blobs.size());
  if (!o.blobs.empty()) f.dominant = f.extent = o.blobs.front();
  return f;
}


/// Whether `blob` continues `group` above or below it (see groupParts).
bool continues(const cv::Rect& group, const cv::Rect& blob, const GroupingOptions& o) {
  const int shared = std::min(group.br().x, blob.br().x) - std::max(group.x, blob.x);
  if (shared < o.minColumnOverlap * std::min(group.width, blob.width)) return false;
  const int gap = std::max(blob.y - group.br().y, group.y - blob.br().y);  // < 0: rows overlap
  return gap <= o.maxGapPerWidth * group.width;
}

/// `blob` moved by `shift` (full image <-> band coordinates).
Blob shifted(Blob blob, const cv::Point& shift) {
  blob.bbox += shift;
  blob.centroid += cv::Point2d(shift);
  return blob;
}

/// The pair in grey in the band's coordinates: the left crop placed at
/// `roi` (the rest of the band is black, outside every mask).
GreyPair greyPairOf(const cv::Mat& leftCrop, const cv::Rect& roi, const cv::Mat& rightBand) {
  GreyPair grey;
  grey.left = cv::Mat::zeros(rightBand.size(), CV_8UC1);
  cv::Mat inRoi = grey.left(roi);
  cv::cvtColor(leftCrop, inRoi, cv::COLOR_BGR2GRAY);
  cv::cvtColor(rightBand, grey.right, cv::COLOR_BGR2GRAY);
  return grey;
}

/// The object split off by rule 7 from `object`, or split from it: the
/// other object of its interval, one of them named darkColourName of it.
/// Null when the object is not half of a split.
const SegmentedObject* splitPartner(const Segmentation& seg, const SegmentedObject& object) {
  const std::string dark = darkColourName(object.interval);
  for (const SegmentedObject& other : seg.objects)
    if (&other != &object && other.interval == object.interval && (other.colour == dark) != (object.colour == dark))
      return &other;
  return nullptr;
}

/// Each object's mask in the right image (band coordinates): its
/// interval's pixels, and for the two parts of a split interval (rule 7)
/// each part's own, cut at the brightness that tells them apart in the
/// left image: by hue alone the brown's right mask would be the red one's too.
std::vector<cv::Mat> rightMasksOf(const Segmentation& seg, const cv::Mat& leftCrop, const cv::Mat& rightBand,
                                  const cv::Mat& rightCodes, const AchromaticLimits& rightLimits) {
  std::vector<cv::Mat> masks(seg.objects.size());
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    const SegmentedObject& o = seg.objects[k];
    if (!masks[k].empty()) continue;  // the partner of one done already
    const SegmentedObject* partner = splitPartner(seg, o);
    if (!partner) {
      masks[k] = thresholdHueCodes(rightCodes, o.interval);
      continue;
    }
    const bool darker = o.colour == darkColourName(o.interval);
    const SegmentedObject& dark = darker ? o : *partner;
    const SegmentedObject& light = darker ? *partner : o;
    const int cut = brightnessCut(brightnessLevels(leftCrop, seg.gains), dark.mask, light.mask);
    const SplitMasks split = thresholdSplit(rightBand, rightCodes, o.interval, seg.width, rightLimits, seg.gains, cut);
    masks[k] = darker ? split.darker : split.lighter;
    masks[static_cast<std::size_t>(partner - seg.objects.data())] = darker ? split.lighter : split.darker;
  }
  return masks;
}

/// The disparity of a region's own silhouette edges in the two masks (the
/// farthest line through its rows' edge disparities: an occluder's edges
/// are nearer), at its middle row; looked for within 10 px of `expected`.
std::optional<double> edgeDisparity(const cv::Mat& leftMask, const cv::Mat& rightMask, const cv::Rect& box,
                                    double expected) {
  constexpr int kSearch = 10;
  constexpr double kTolerance = 1.5;
  const detail::Silhouette s = detail::silhouetteOf(leftMask, rightMask, box, expected, kSearch, kTolerance);
  const std::optional<detail::EdgeLine> own = detail::ownDisparityLine(s, kTolerance);
  if (!own || own->points < 6) return std::nullopt;
  return own->at(box.y + 0.5 * box.height);
}

}  // namespace

cv::Rect rightBandFor(const cv::Rect& roi) { return {0, roi.y, roi.br().x, roi.height}; }

std::vector<std::size_t> groupParts(const std::vector<Blob>& blobs, const std::vector<std::optional<double>>& d,
                                    const GroupingOptions& o) {
  if (blobs.size() != d.size())
    throw InvalidInput("grouping needs one disparity per blob, got " + std::to_string(d.size()) + " for " +
                       std::to_string(blobs.size()) + " blobs");
  if (blobs.empty()) return {};
  std::vector<std::size_t> members{0};
  cv::Rect group = blobs[0].bbox;
  std::vector<bool> taken(blobs.size(), false);
  taken[0] = true;
  // Grow until no blob joins: a piece may continue the group only once a
  // piece between them has joined.
  for (bool grew = d[0].has_value(); grew;) {
    grew = false;
    for (std::size_t k = 1; k < blobs.size(); ++k) {
      if (taken[k] || !d[k] || std::abs(*d[k] - *d[0]) > o.maxDisparityShare * *d[0]) continue;
      if (!continues(group, blobs[k].bbox, o)) continue;
      taken[k] = grew = true;
      members.push_back(k);
      group |= blobs[k].bbox;
    }
  }
  return members;
}

Blob unionOf(const std::vector<Blob>& blobs, const std::vector<std::size_t>& members) {
  if (members.empty()) throw InvalidInput("a union of no blobs");
  Blob out = blobs.at(members.front());
  cv::Point2d weighted = out.centroid * out.area;
  for (std::size_t i = 1; i < members.size(); ++i) {
    const Blob& b = blobs.at(members[i]);
    out.area += b.area;
    out.bbox |= b.bbox;
    weighted += b.centroid * b.area;
  }
  out.centroid = weighted / out.area;
  return out;
}

std::vector<ObjectFeatures> planarFeatures(const Segmentation& segmentation) {
  std::vector<ObjectFeatures> out;
  for (const SegmentedObject& o : segmentation.objects) out.push_back(planar(o));
  return out;
}

StereoMasks stereoMasksOf(const Segmentation& seg, const cv::Mat& leftCrop, const cv::Mat& rightBand,
                          const cv::Rect& band, const RectifiedGeometry& geometry) {
  requireColourImage(leftCrop, "left ROI crop");
  if (leftCrop.size() != seg.roi.size())
    throw InvalidInput("left ROI crop is " + std::to_string(leftCrop.cols) + "x" + std::to_string(leftCrop.rows) +
                       " but the ROI is " + toString(seg.roi));
  requireColourImage(rightBand, "right image band");
  if (rightBand.size() != band.size())
    throw InvalidInput("right image band is " + std::to_string(rightBand.cols) + "x" +
                       std::to_string(rightBand.rows) + " but its rectangle says " + toString(band));
  const cv::Rect needed = rightBandFor(seg.roi);
  if ((band & needed) != needed)
    throw InvalidInput("right image band " + toString(band) + " does not hold " + toString(needed) +
                       ", the ROI's rows left of its right edge");
  geometry.validate();
  StereoMasks out;
  out.band = band;
  // The right image sees the same light: the same white-level limits (a
  // fixed limit would find the dim fridge's objects in the left image only).
  const AchromaticLimits rightLimits = relativeToWhite(seg.limits, seg.whiteLevel);
  // Work in the band's coordinates: the principal point moves with it.
  out.geometry = geometry;
  out.geometry.cx -= band.x;
  out.geometry.cy -= band.y;
  // One colour pass over the band for every object: the objects differ by
  // interval only (the limits and gains are the segmentation's).
  const cv::Mat rightCodes = hueCodes(rightBand, rightLimits, seg.gains);
  out.grey = greyPairOf(leftCrop, seg.roi - band.tl(), rightBand);
  out.right = rightMasksOf(seg, leftCrop, rightBand, rightCodes, rightLimits);
  for (const SegmentedObject& o : seg.objects) {
    out.left.push_back(cv::Mat::zeros(band.size(), CV_8UC1));
    o.mask.copyTo(out.left.back()(seg.roi - band.tl()));
  }
  return out;
}

std::vector<ObjectFeatures> stereoFeatures(const Segmentation& seg, const cv::Mat& leftCrop, const cv::Mat& rightBand,
                                           const cv::Rect& band, const RectifiedGeometry& geometry,
                                           const StereoMatchOptions& match, const GroupingOptions& grouping) {
  const StereoMasks masks = stereoMasksOf(seg, leftCrop, rightBand, band, geometry);
  const cv::Point origin = band.tl();
  std::vector<ObjectFeatures> out;
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    const SegmentedObject& o = seg.objects[k];
    ObjectFeatures f = planar(o);
    if (!o.blobs.empty()) {
      const cv::Mat& leftMask = masks.left[k];
      const cv::Mat& rightMask = masks.right[k];
      std::vector<std::optional<MetricFeatures>> parts;
      std::vector<std::optional<double>> disparities;
      for (const Blob& blob : o.blobs) {
        parts.push_back(measureBlob(leftMask, shifted(blob, -origin), rightMask, masks.geometry, match, masks.grey));
        disparities.push_back(parts.back() ? std::optional<double>(parts.back()->disparity) : std::nullopt);
      }
      // A piece its own match did not place near the dominant piece (a
      // bottle's lower piece, cut by the glass before it differently in
      // each view, matches the glass's edge) is placed by its silhouette's
      // own edges, when they are there: an occluder's edges are nearer.
      for (std::size_t b = 1; b < o.blobs.size() && disparities[0]; ++b) {
        const double d0 = *disparities[0];
        if (disparities[b] && std::abs(*disparities[b] - d0) <= grouping.maxDisparityShare * d0) continue;
        if (const auto own = edgeDisparity(leftMask, rightMask, shifted(o.blobs[b], -origin).bbox, d0)) disparities[b] = own;
      }
      const std::vector<std::size_t> members = groupParts(o.blobs, disparities, grouping);
      f.extent = unionOf(o.blobs, members);
      f.groupedBlobs = static_cast<int>(members.size());
      // The dominant blob alone is its own extent, measured already.
      f.metric = members.size() == 1 ? parts.front()
                                     : measureBlob(leftMask, shifted(f.extent, -origin), rightMask, masks.geometry,
                                                   match, masks.grey);
      if (f.metric) f.metric->rightBox += origin;
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace fv
