#pragma once
// The checks every converter of idl/corba applies to what comes from the
// wire: names of a bounded length, finite numbers in their range. A failed
// check throws fv::InvalidInput, which the servants turn into
// InvalidArgument.
#include <string>

#include <opencv2/core.hpp>

#include "base/rect_text.hpp"
#include "idl/corba/wire_limits.hpp"

namespace fv::corba {

/// Free text (reasons) is never a name: its own bound.
constexpr unsigned kMaxTextBytes = 4096;

/// `text` from the wire, at most `maxBytes` long; InvalidInput naming
/// `what` and the length (never echoing a megabyte back).
std::string toName(const char* text, const char* what, unsigned maxBytes = wireLimits().maxNameBytes);

/// InvalidInput naming `what` unless `v` is finite.
void requireFinite(double v, const char* what);
/// InvalidInput naming `what` unless `v` is finite and in lo..hi.
void requireRange(double v, double lo, double hi, const char* what);

/// InvalidInput (OUTSIDE_IMAGE) naming `what` unless `roi` is a region of
/// an image of the wire limits: not empty, at x, y >= 0, within the
/// largest side and pixel count.
void requireRoiWithinLimits(const cv::Rect& roi, const std::string& what);

}  // namespace fv::corba
