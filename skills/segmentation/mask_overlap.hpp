#pragma once
// How much two masks overlap: the one intersection-over-union used to merge
// segmentation candidates, to match segmented objects with ground truth
// (`friend-vision evaluate`) and in the tests.
#include <opencv2/core/mat.hpp>

namespace fv {

/// |a and b| / |a or b| over the non-zero pixels of two masks of the same
/// size, both CV_8UC1 (any non-zero value counts as inside), in [0, 1].
/// Two empty masks give 0, not 1: nothing was found, so nothing matches; a
/// caller asking "is this the object?" never accepts an empty one.
/// InvalidInput saying what was expected and what came for masks of
/// different sizes or of another type.
double intersectionOverUnion(const cv::Mat& a, const cv::Mat& b);

}  // namespace fv
