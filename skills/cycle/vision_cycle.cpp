#include "skills/cycle/vision_cycle.hpp"

#include <opencv2/imgproc.hpp>

#include "base/errors.hpp"
#include "skills/colour/colour.hpp"

namespace fv {

ContainerRoi containerRoiStep(ContainerLocator& containers, const std::string& container, const cv::Mat& left,
                              const RectifiedGeometry& geometry,
                              const std::optional<ContainerLocator::Corners>& lastSeen) {
  return containers.find(container, left, geometry, lastSeen);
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

std::vector<ObjectFeatures> featuresStep(const Segmentation& segmentation, const cv::Mat& leftCrop,
                                         const cv::Mat& rightBand, const cv::Rect& band,
                                         const RectifiedGeometry& geometry) {
  if (!geometry.known()) return planarFeatures(segmentation);
  return stereoFeatures(segmentation, leftCrop, rightBand, band, geometry);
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
  out.features = featuresStep(out.segmentation, left(roi), right(band), band, geometry);
  return out;
}

void warmUpCycle() {
  cv::Mat left(96, 128, CV_8UC3, cv::Scalar(200, 200, 200)), right = left.clone();
  cv::rectangle(left, cv::Rect(40, 20, 40, 50), cv::Scalar(40, 160, 60), cv::FILLED);
  cv::rectangle(right, cv::Rect(36, 20, 40, 50), cv::Scalar(40, 160, 60), cv::FILLED);
  runCycle(left, right, cv::Rect({0, 0}, left.size()), RectifiedGeometry{500.0, 64.0, 48.0, 0.1});
}

}  // namespace fv
