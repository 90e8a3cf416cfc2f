#include "skills/object_features.hpp"

#include "skills/colour.hpp"
#include "skills/errors.hpp"

namespace fv {
namespace {

ObjectFeatures planar(const SegmentedObject& o) {
  ObjectFeatures f;
  f.colour = o.colour;
  f.interval = o.interval;
  f.uncertainty = o.uncertainty;
  f.area = o.area();
  f.blobCount = static_cast<int>(o.blobs.size());
  if (!o.blobs.empty()) f.dominant = o.blobs.front();
  return f;
}

std::string describe(const cv::Rect& r) {
  return std::to_string(r.width) + "x" + std::to_string(r.height) + " at " + std::to_string(r.x) + "," +
         std::to_string(r.y);
}

}  // namespace

cv::Rect rightBandFor(const cv::Rect& roi) { return {0, roi.y, roi.br().x, roi.height}; }

std::vector<ObjectFeatures> planarFeatures(const Segmentation& segmentation) {
  std::vector<ObjectFeatures> out;
  for (const SegmentedObject& o : segmentation.objects) out.push_back(planar(o));
  return out;
}

std::vector<ObjectFeatures> stereoFeatures(const Segmentation& seg, const cv::Mat& rightBand, const cv::Rect& band,
                                           const RectifiedGeometry& geometry, const AchromaticLimits& limits,
                                           const StereoMatchOptions& match) {
  requireColourImage(rightBand, "right image band");
  if (rightBand.size() != band.size())
    throw InvalidInput("right image band is " + std::to_string(rightBand.cols) + "x" +
                       std::to_string(rightBand.rows) + " but its rectangle says " + describe(band));
  const cv::Rect needed = rightBandFor(seg.roi);
  if ((band & needed) != needed)
    throw InvalidInput("right image band " + describe(band) + " does not hold " + describe(needed) +
                       ", the ROI's rows left of its right edge");
  geometry.validate();
  // Work in the band's coordinates: the principal point moves with it.
  RectifiedGeometry local = geometry;
  local.cx -= band.x;
  local.cy -= band.y;
  const cv::Point origin = band.tl();
  std::vector<ObjectFeatures> out;
  for (const SegmentedObject& o : seg.objects) {
    ObjectFeatures f = planar(o);
    if (!o.blobs.empty()) {
      cv::Mat leftMask = cv::Mat::zeros(band.size(), CV_8UC1);
      o.mask.copyTo(leftMask(seg.roi - origin));
      const cv::Mat rightMask = thresholdInterval(rightBand, o.interval, limits, seg.gains);
      Blob blob = o.blobs.front();
      blob.bbox -= origin;
      blob.centroid -= cv::Point2d(origin);
      f.metric = measureBlob(leftMask, blob, rightMask, local, match);
      if (f.metric) f.metric->rightBox += origin;
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace fv
