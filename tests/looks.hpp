#pragma once
// A look a remote client stores into the World Model, for the tests that
// call storeLook on a real serve (test_remote_world_model, test_ssl).
#include <chrono>
#include <vector>

#include "idl/friend_vision.hh"
#include "server/idl_conversions.hpp"
#include "skills/object_features.hpp"
#include "skills/segmentation.hpp"
#include "test_support.hpp"

namespace fv::test {

/// smarties.png segmented in process, as one look into the "tray": the
/// ROI is the whole photo, its first object classified "cup".
inline ::FRIEND::Vision::Look smartiesLook() {
  const cv::Mat image = test::sampleImage("smarties.png");
  const cv::Rect whole({0, 0}, image.size());
  const Segmentation seg = segment(image, whole);
  ::FRIEND::Vision::Look look;
  look.stamp = corba::toIdl(std::chrono::system_clock::now());
  look.source = "test";
  look.calibrationId = "";
  look.width = image.cols;
  look.height = image.rows;
  look.region.box = corba::toIdl(whole);
  look.region.source = ::FRIEND::Vision::FROM_CONTAINER;
  look.region.container = "tray";
  look.region.corners.length(4);
  const ::FRIEND::Vision::Point2 corners[4] = {{0, 0}, {412, 0}, {412, 355}, {0, 355}};
  for (CORBA::ULong k = 0; k < 4; ++k) look.region.corners[k] = corners[k];
  look.region.inliers = 40;
  look.region.confidence = 0.9;
  look.region.iterations = 0;
  look.segmented = corba::toIdl(seg);
  const std::vector<ObjectFeatures> features = planarFeatures(seg);
  look.features.length(static_cast<CORBA::ULong>(features.size()));
  for (std::size_t k = 0; k < features.size(); ++k) look.features[k] = corba::toIdl(features[k]);
  look.classes.length(1);
  look.classes[0] = "cup";
  return look;
}

}  // namespace fv::test
