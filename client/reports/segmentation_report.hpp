#pragma once
// The one-picture report of `friend-vision segment --report`: the image
// with the ROI and each object's outline, box and label; the open-loop
// baseline beside it (the paper's Figure 7); and the characteristic I(i)
// and n(i) against the increment with the minima marked (Figure 5).
#include <vector>

#include <opencv2/core.hpp>

#include "skills/segmentation/segmentation.hpp"

namespace fv {

/// The outer outlines of `object`'s mask in full-image coordinates (its
/// mask is the size of `roi`): what the report draws and the HMI page too.
std::vector<std::vector<cv::Point>> objectOutlines(const SegmentedObject& object, const cv::Rect& roi);

/// `closedLoop`: the result being reported; `openLoop`: the baseline on the
/// same ROI. Returns a BGR image.
cv::Mat renderReport(const cv::Mat& bgr, const Segmentation& closedLoop,
                     const Segmentation& openLoop);

}  // namespace fv
