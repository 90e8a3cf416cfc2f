#pragma once
// One monitor cycle in process: segment the ROI of the left image, then the
// features of every object with stereo. The same skills the CORBA servants
// wrap, so `evaluate` and the benchmarks measure what the distributed
// system computes.
#include <opencv2/core.hpp>

#include "camera/stereo_source.hpp"
#include "skills/object_features.hpp"
#include "skills/segmentation.hpp"

namespace fv {

struct CycleResult {
  Segmentation segmentation;
  std::vector<ObjectFeatures> features;  ///< one per segmented object
};

/// Throws InvalidInput for a ROI outside the frame or a frame without colour.
CycleResult runCycle(const StereoFrame& frame, const cv::Rect& roi, const RectifiedGeometry& geometry,
                     const SegmentationOptions& options = {});

}  // namespace fv
