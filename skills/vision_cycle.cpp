#include "skills/vision_cycle.hpp"

#include "skills/colour.hpp"
#include "skills/errors.hpp"

namespace fv {

ContainerRoi containerRoiStep(ContainerLocator& containers, const std::string& container, const cv::Mat& left,
                              const RectifiedGeometry& geometry) {
  return containers.find(container, left, geometry);
}

Segmentation segmentStep(const cv::Mat& crop, const cv::Point& origin, const SegmentationOptions& options) {
  requireColourImage(crop, "ROI crop");
  Segmentation result = segment(crop, cv::Rect({0, 0}, crop.size()), options);
  result.roi += origin;
  for (SegmentedObject& o : result.objects)
    for (Blob& b : o.blobs) {
      b.bbox += origin;
      b.centroid += cv::Point2d(origin);
    }
  return result;
}

std::vector<ObjectFeatures> featuresStep(const Segmentation& segmentation, const cv::Mat& rightBand,
                                         const cv::Rect& band, const RectifiedGeometry& geometry) {
  if (!geometry.known()) return planarFeatures(segmentation);
  return stereoFeatures(segmentation, rightBand, band, geometry);
}

CycleResult runCycle(const cv::Mat& left, const cv::Mat& right, const cv::Rect& roi, const RectifiedGeometry& geometry,
                     const SegmentationOptions& options) {
  requireColourImage(left, "left image");
  requireRoiInside(roi, left.size());
  CycleResult out;
  out.segmentation = segmentStep(left(roi), roi.tl(), options);
  const cv::Rect band = rightBandFor(roi);
  requireColourImage(right, "right image");
  if (right.size() != left.size())
    throw InvalidInput("the right image is " + std::to_string(right.cols) + "x" + std::to_string(right.rows) +
                       " but the left one " + std::to_string(left.cols) + "x" + std::to_string(left.rows));
  out.features = featuresStep(out.segmentation, right(band), band, geometry);
  return out;
}

}  // namespace fv
