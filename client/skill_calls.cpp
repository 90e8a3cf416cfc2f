#include "client/skill_calls.hpp"

#include <opencv2/imgproc.hpp>

#include "server/idl_conversions.hpp"
#include "skills/object_features.hpp"
#include "skills/rect_text.hpp"
#include "worldmodel/from_skills.hpp"

namespace fv {

namespace V = ::FRIEND::Vision;

namespace {

cv::Rect insideImage(const cv::Rect& rect, const cv::Mat& image, const char* what) {
  if ((rect & cv::Rect({0, 0}, image.size())) != rect || rect.empty())
    throw InvalidInput(std::string(what) + " " + toString(rect) + " is not inside the " +
                       std::to_string(image.cols) + "x" + std::to_string(image.rows) + " image");
  return rect;
}

}  // namespace

V::StereoFrame* acquirePair(SkillDirectory& skills, const CallBudget& budget) {
  return skills.call<V::AcquireStereo>(
      "AcquireStereo", budget.timeoutMs, budget.attempts, [](V::AcquireStereo_ptr s) { return s->acquire(); },
      budget.onRetry);
}

V::ROI* containerRoi(SkillDirectory& skills, const V::StereoFrame& frame, const std::string& container,
                     const CallBudget& budget) {
  const cv::Mat left = corba::toMat(frame.left, "left image");
  cv::Mat grey = left;
  if (left.channels() == 3) cv::cvtColor(left, grey, cv::COLOR_BGR2GRAY);
  const V::Image scene = corba::toIdl(grey);
  return skills.call<V::DefineROI>(
      "DefineROI", budget.timeoutMs, budget.attempts,
      [&](V::DefineROI_ptr s) { return s->fromContainer(scene, container.c_str()); }, budget.onRetry);
}

V::Segmentation* segmentRoi(SkillDirectory& skills, const V::StereoFrame& frame, const cv::Rect& roi,
                            const V::SegmentRequest& request, const CallBudget& budget) {
  const cv::Mat left = corba::toMat(frame.left, "left image");
  const V::Image crop = corba::toIdl(left(insideImage(roi, left, "the ROI")));
  const V::Rect region = corba::toIdl(roi);
  return skills.call<V::ClosedLoopSegment>(
      "ClosedLoopSegment", budget.timeoutMs, budget.attempts,
      [&](V::ClosedLoopSegment_ptr s) { return s->segment(crop, region, request); }, budget.onRetry);
}

V::FeatureList* extractFeatures(SkillDirectory& skills, const V::StereoFrame& frame,
                                const V::Segmentation& segmentation, const CallBudget& budget) {
  const cv::Mat right = corba::toMat(frame.right, "right image");
  const cv::Rect band = insideImage(rightBandFor(corba::toRect(segmentation.roi)), right, "the right band");
  const V::Image rightBand = corba::toIdl(right(band));
  const V::Rect bandRect = corba::toIdl(band);
  return skills.call<V::ExtractFeatures>(
      "ExtractFeatures", budget.timeoutMs, budget.attempts,
      [&](V::ExtractFeatures_ptr s) { return s->extract(segmentation, rightBand, bandRect, frame.pairGeometry); },
      budget.onRetry);
}

FrameRecord frameRecordOf(const V::StereoFrame& frame) {
  FrameRecord record;
  record.stamp = toSeconds(corba::toTimePoint(frame.stamp));
  record.source = "AcquireStereo";
  record.calibrationId = frame.calibrationId.in();
  record.width = static_cast<int>(frame.left.width);
  record.height = static_cast<int>(frame.left.height);
  return record;
}

}  // namespace fv
