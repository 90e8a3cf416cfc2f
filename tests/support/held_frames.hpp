#pragma once
// The check that a skill reading a held pair by its handle computes what it
// computes on the same pixels sent inline, wherever the pair is held (in the
// skill's process, or in another one that sent its raw frame).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "idl/corba/idl_conversions.hpp"
#include "idl/friend_vision.hh"

namespace fv::test {

/// Segments `roi` of the left image of `frame` by handle and by value (the
/// pixels fetched with pixels()); expects the same characteristic and the
/// same number of objects, and returns that number.
inline unsigned segmentsHeldAsInline(FRIEND::Vision::AcquireStereo_ptr acquire,
                                     FRIEND::Vision::ClosedLoopSegment_ptr segment,
                                     const FRIEND::Vision::FrameRef& frame, const cv::Rect& roi) {
  namespace V = ::FRIEND::Vision;
  const V::SegmentRequest request{V::ROBUST, 20, false, {0, 0}, false};
  V::ImageInput held;
  held.held(V::HeldRegion{frame, V::LEFT, corba::toIdl(roi), V::BGR8});
  V::HeldSegmentation_var byHandle = segment->segment(held, corba::toIdl(roi), request);
  V::Image_var pixels = acquire->pixels(frame, V::LEFT, corba::toIdl(roi), V::BGR8);
  V::HeldSegmentation_var byValue = segment->segment(corba::inlineImage(pixels.in()), corba::toIdl(roi), request);
  EXPECT_EQ(byHandle->segmented.characteristic.length(), 180u);  // robust: circular hue
  EXPECT_EQ(byHandle->segmented.characteristic.length(), byValue->segmented.characteristic.length());
  for (CORBA::ULong i = 0; i < byHandle->segmented.characteristic.length() && i < byValue->segmented.characteristic.length(); ++i) {
    EXPECT_EQ(byHandle->segmented.characteristic[i].segmented, byValue->segmented.characteristic[i].segmented) << i;
    EXPECT_EQ(byHandle->segmented.characteristic[i].surrounded, byValue->segmented.characteristic[i].surrounded) << i;
  }
  EXPECT_EQ(byHandle->segmented.objects.length(), byValue->segmented.objects.length());
  return byHandle->segmented.objects.length();
}

}  // namespace fv::test
