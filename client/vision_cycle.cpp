#include "client/vision_cycle.hpp"

namespace fv {

CycleResult runCycle(const StereoFrame& frame, const cv::Rect& roi, const RectifiedGeometry& geometry,
                     const SegmentationOptions& options) {
  CycleResult out;
  out.segmentation = segment(frame.left, roi, options);
  const cv::Rect band = rightBandFor(roi);
  out.features = stereoFeatures(out.segmentation, frame.right(band), band, geometry, options.achromatic);
  return out;
}

}  // namespace fv
