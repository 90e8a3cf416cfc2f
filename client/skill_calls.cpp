#include "client/skill_calls.hpp"

#include <opencv2/imgproc.hpp>

#include "idl/friend_vision.hh"
#include "server/idl_conversions.hpp"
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

V::SegmentRequest toRequest(const SegmentationOptions& options) {
  V::SegmentRequest request{corba::toIdl(options.mode), static_cast<CORBA::Short>(options.width), false, {0, 0}};
  if (options.seed) {
    request.seeded = true;
    request.seed = corba::toIdl(*options.seed);
  }
  return request;
}

}  // namespace

AcquiredPair acquirePair(SkillDirectory& skills, const CallBudget& budget) {
  std::shared_ptr<V::StereoFrame> reply(skills.call<V::AcquireStereo>(
      "AcquireStereo", budget.timeoutMs, budget.attempts, [](V::AcquireStereo_ptr s) { return s->acquire(); },
      budget.onRetry));
  AcquiredPair out;
  out.frame = corba::toStereoFrame(*reply);
  out.geometry = corba::toGeometry(reply->pairGeometry);
  out.reply = std::move(reply);
  return out;
}

ContainerRoi containerRoi(SkillDirectory& skills, const cv::Mat& left, const RectifiedGeometry& geometry,
                          const std::string& container, const CallBudget& budget,
                          const std::optional<ContainerLocator::Corners>& lastSeen) {
  cv::Mat grey = left;
  if (left.channels() == 3) cv::cvtColor(left, grey, cv::COLOR_BGR2GRAY);
  const V::Image scene = corba::toIdl(grey);
  const V::Geometry camera = corba::toIdl(geometry);
  const V::Points seen = corba::toIdl(lastSeen);
  V::ROI_var found = skills.call<V::DefineROI>(
      "DefineROI", budget.timeoutMs, budget.attempts,
      [&](V::DefineROI_ptr s) { return s->fromContainer(scene, camera, container.c_str(), seen); }, budget.onRetry);
  return corba::toContainerRoi(found.in());
}

void forgetContainerPose(SkillDirectory& skills, const std::string& container, const CallBudget& budget) {
  skills.call<V::DefineROI>(
      "DefineROI", budget.timeoutMs, budget.attempts,
      [&](V::DefineROI_ptr s) {
        s->forgetPose(container.c_str());
        return 0;
      },
      budget.onRetry);
}

Segmentation segmentRoi(SkillDirectory& skills, const cv::Mat& left, const cv::Rect& roi,
                        const SegmentationOptions& options, const CallBudget& budget) {
  const V::Image crop = corba::toIdl(left(insideImage(roi, left, "the ROI")));
  const V::Rect region = corba::toIdl(roi);
  const V::SegmentRequest request = toRequest(options);
  V::Segmentation_var found = skills.call<V::ClosedLoopSegment>(
      "ClosedLoopSegment", budget.timeoutMs, budget.attempts,
      [&](V::ClosedLoopSegment_ptr s) { return s->segment(crop, region, request); }, budget.onRetry);
  return corba::toSegmentation(found.in());
}

std::vector<ObjectFeatures> extractFeatures(SkillDirectory& skills, const cv::Mat& right,
                                            const RectifiedGeometry& geometry, const Segmentation& segmentation,
                                            const CallBudget& budget) {
  const cv::Rect band = insideImage(rightBandFor(segmentation.roi), right, "the right band");
  const V::Image rightBand = corba::toIdl(right(band));
  const V::Rect bandRect = corba::toIdl(band);
  const V::Segmentation segmented = corba::toIdl(segmentation);
  const V::Geometry stereo = corba::toIdl(geometry);
  V::FeatureList_var list = skills.call<V::ExtractFeatures>(
      "ExtractFeatures", budget.timeoutMs, budget.attempts,
      [&](V::ExtractFeatures_ptr s) { return s->extract(segmented, rightBand, bandRect, stereo); }, budget.onRetry);
  std::vector<ObjectFeatures> out;
  for (CORBA::ULong k = 0; k < list->length(); ++k) out.push_back(corba::toFeatures(list[k]));
  return out;
}

FrameRecord frameRecordOf(const StereoFrame& frame, const std::string& source) {
  FrameRecord record;
  record.stamp = toSeconds(frame.stamp);
  record.source = source;
  record.calibrationId = frame.calibrationId;
  record.width = frame.left.cols;
  record.height = frame.left.rows;
  return record;
}

}  // namespace fv
