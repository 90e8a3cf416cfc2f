#pragma once
// The one check of what kind of image a function was given: one message for
// every refusal, "<what>: expected an 8-bit BGR image (CV_8UC3), got 640x480
// CV_32FC1", so that a caller learns what was expected and what came.
#include <initializer_list>
#include <string>

#include <opencv2/core/mat.hpp>

namespace fv {

/// Whether an empty cv::Mat passes (its type is CV_8UC1 whatever it held).
enum class EmptyImage { refused, allowed };

/// Throws InvalidInput unless `image` has one of `acceptedTypes` (CV_8UC3,
/// CV_8UC1, ...) and, unless `empty` allows it, holds pixels. `what` names
/// the image in the message ("image", "hue codes", "left frame", ...).
void requireImage(const cv::Mat& image, const std::string& what, std::initializer_list<int> acceptedTypes,
                  EmptyImage empty = EmptyImage::refused);

/// "640x480 CV_32FC1", or "an empty image": what came, for messages.
std::string describeImage(const cv::Mat& image);

}  // namespace fv
