#pragma once
// IDL <-> OpenCV: images, run-length masks, rectangles. Everything from the
// wire is checked before a byte is touched: sizes must agree with the byte
// count, images and masks must fit the limits, rectangles must be sane.
#include <opencv2/core.hpp>

#include "idl/friend_vision.hh"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

/// A view of the IDL image's bytes (no copy), valid while `image` lives.
/// `what` names the argument in messages.
cv::Mat toMat(const V::Image& image, const char* what);
V::Image toIdl(const cv::Mat& image);
/// toIdl into an existing IDL image (an IDL struct's assignment is a deep
/// copy: fill large members in place). `image` may be a ROI view.
void copyToIdl(const cv::Mat& image, V::Image& out);

/// An image sent inline (a caller with pixels of its own: an HMI's photo,
/// evaluate's renderings, tests).
V::ImageInput inlineImage(const cv::Mat& image);
V::ImageInput inlineImage(const V::Image& image);

/// The run-length code of a binary mask (0 / non-zero), see the IDL's Mask.
V::RunLengthMask toIdlMask(const cv::Mat& mask);
/// The 0/255 mask of `mask`: InvalidInput unless it has the size `expected`
/// and its runs cover it exactly. `what` names it in messages.
cv::Mat toMask(const V::RunLengthMask& mask, cv::Size expected, const char* what);

cv::Rect toRect(const V::Rect& r);
V::Rect toIdl(const cv::Rect& r);

}  // namespace fv::corba
