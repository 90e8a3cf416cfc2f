#include "client/skill_client/skill_calls.hpp"

#include <algorithm>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "base/rect_text.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/friend_vision.hh"
#include "skills/colour/colour.hpp"
#include "worldmodel/from_skills.hpp"

namespace fv {

namespace V = ::FRIEND::Vision;

namespace {

cv::Rect insideImage(const cv::Rect& rect, const cv::Size& image, const char* what) {
  if ((rect & cv::Rect({0, 0}, image)) != rect || rect.empty())
    throw InvalidInput(std::string(what) + " " + toString(rect) + " is not inside the " +
                       std::to_string(image.width) + "x" + std::to_string(image.height) + " image");
  return rect;
}

V::SegmentRequest toRequest(const SegmentationOptions& options) {
  V::SegmentRequest request{corba::toIdl(options.mode), static_cast<CORBA::Short>(options.width), false, {0, 0}, false};
  if (options.seed) {
    request.seeded = true;
    request.seed = corba::toIdl(*options.seed);
  }
  return request;
}

}  // namespace

PairSource PairSource::held(const V::FrameInfo& info) {
  PairSource out;
  out.size_ = cv::Size(static_cast<int>(info.width), static_cast<int>(info.height));
  out.held_ = std::make_shared<const V::FrameInfo>(info);
  return out;
}

PairSource PairSource::local(cv::Mat left, cv::Mat right) {
  requireColourPair(left, right);
  PairSource out;
  out.size_ = left.size();
  out.left_ = std::move(left);
  out.right_ = std::move(right);
  return out;
}

V::ImageInput PairSource::input(V::ImageSide side, const cv::Rect& region, V::PixelFormat format) const {
  insideImage(region, size_, side == V::LEFT ? "the left region" : "the right region");
  V::ImageInput in;
  if (held_) {
    in.held(V::HeldRegion{held_->frame, side, corba::toIdl(region), format});
    return in;
  }
  const cv::Mat view = (side == V::LEFT ? left_ : right_)(region);
  cv::Mat sent = view;
  if (format == V::GRAY8) cv::cvtColor(view, sent, cv::COLOR_BGR2GRAY);
  in.pixels(corba::toIdl(sent));
  return in;
}

namespace {
AcquiredPair acquiredFrom(const V::FrameInfo& info) {
  AcquiredPair out;
  out.frame = corba::toFrameFacts(info);
  out.geometry = corba::toGeometry(info.pairGeometry);
  out.pixels = PairSource::held(info);
  return out;
}
}  // namespace

AcquiredPair acquirePair(SkillDirectory& skills, const CallBudget& budget, std::chrono::milliseconds lease) {
  if (lease.count() < 0 || lease.count() > V::MAX_LEASE_MS)
    throw InvalidInput("a pair is leased for 0 to " + std::to_string(V::MAX_LEASE_MS) + " ms, asked " +
                       std::to_string(lease.count()) + " ms");
  const auto leaseMs = static_cast<CORBA::ULong>(lease.count());
  // Every leasable pair held: a lease ends soon (a release, or a dead
  // cycle's time), so the call is asked again within its own timeout.
  const auto giveUp = std::chrono::steady_clock::now() + std::chrono::milliseconds(budget.timeoutMs);
  for (std::chrono::milliseconds pause{20};; pause = std::min(2 * pause, std::chrono::milliseconds(500))) {
    try {
      V::FrameInfo_var info = skills.call<V::AcquireStereo>(
          "AcquireStereo", budget.timeoutMs, budget.attempts,
          [&](V::AcquireStereo_ptr s) { return s->acquire(leaseMs); }, budget.onRetry);
      return acquiredFrom(info.in());
    } catch (const PairsLeased&) {
      if (std::chrono::steady_clock::now() + pause >= giveUp) throw;
      std::this_thread::sleep_for(pause);
    }
  }
}

bool releasePair(SkillDirectory& skills, const PairSource& pair, const CallBudget& budget) {
  const V::FrameInfo* info = pair.heldInfo();
  if (!info) return false;  // a pair of this process's own holds no lease
  return skills.call<V::AcquireStereo>(
      "AcquireStereo", budget.timeoutMs, budget.attempts,
      [&](V::AcquireStereo_ptr s) { return s->release(info->frame); }, budget.onRetry);
}

std::optional<AcquiredPair> latestPair(SkillDirectory& skills, const CallBudget& budget) {
  try {
    V::FrameInfo_var info = skills.call<V::AcquireStereo>(
        "AcquireStereo", budget.timeoutMs, budget.attempts, [](V::AcquireStereo_ptr s) { return s->latest(); },
        budget.onRetry);
    return acquiredFrom(info.in());
  } catch (const NotFound&) {
    return std::nullopt;  // the ring is empty
  }
}

cv::Mat heldLeftImage(SkillDirectory& skills, const PairSource& pair, const CallBudget& budget) {
  const V::FrameInfo* info = pair.heldInfo();
  if (!info) throw InvalidInput("the pair is this process's own, not one held by an AcquireStereo");
  const V::Rect whole = corba::toIdl(cv::Rect({0, 0}, pair.size()));
  V::Image_var image = skills.call<V::AcquireStereo>(
      "AcquireStereo", budget.timeoutMs, budget.attempts,
      [&](V::AcquireStereo_ptr s) { return s->pixels(info->frame, V::LEFT, whole, V::BGR8); }, budget.onRetry);
  return corba::toMat(image.in(), "the left image").clone();
}

ContainerRoi containerRoi(SkillDirectory& skills, const PairSource& pair, const RectifiedGeometry& geometry,
                          const std::string& container, const CallBudget& budget,
                          const std::optional<ContainerLocator::Corners>& lastSeen) {
  // SIFT needs no colour: the left image goes in grey, a third of the bytes.
  const V::ImageInput scene = pair.input(V::LEFT, cv::Rect({0, 0}, pair.size()), V::GRAY8);
  const V::Geometry camera = corba::toIdl(geometry);
  const V::Points seen = corba::toIdl(lastSeen);
  V::ROI_var found = skills.call<V::DefineROI>(
      "DefineROI", budget.timeoutMs, budget.attempts,
      [&](V::DefineROI_ptr s) { return s->fromContainer(scene, camera, container.c_str(), seen); }, budget.onRetry);
  return corba::toContainerRoi(found.in());
}

ClickRoi clickRoi(SkillDirectory& skills, const PairSource& pair, int x, int y, const CallBudget& budget) {
  const V::ImageInput scene = pair.input(V::LEFT, cv::Rect({0, 0}, pair.size()), V::BGR8);
  V::ROI_var roi = skills.call<V::DefineROI>(
      "DefineROI", budget.timeoutMs, budget.attempts, [&](V::DefineROI_ptr s) { return s->fromPixel(scene, x, y); },
      budget.onRetry);
  return {corba::toRect(roi->box), static_cast<int>(roi->iterations)};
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

SegmentedRoi segmentRoi(SkillDirectory& skills, const PairSource& pair, const cv::Rect& roi,
                        const SegmentationOptions& options, corba::WithMasks masks, const CallBudget& budget) {
  const V::ImageInput crop = pair.input(V::LEFT, insideImage(roi, pair.size(), "the ROI"), V::BGR8);
  const V::Rect region = corba::toIdl(roi);
  V::SegmentRequest request = toRequest(options);
  request.withMasks = masks == corba::WithMasks::Yes;
  V::HeldSegmentation_var found = skills.call<V::ClosedLoopSegment>(
      "ClosedLoopSegment", budget.timeoutMs, budget.attempts,
      [&](V::ClosedLoopSegment_ptr s) { return s->segment(crop, region, request); }, budget.onRetry);
  return {corba::toSegmentation(found->segmented, masks), found->ref};
}

std::vector<ObjectFeatures> extractFeatures(SkillDirectory& skills, const PairSource& pair,
                                            const RectifiedGeometry& geometry, const cv::Rect& roi,
                                            const V::SegmentationInput& segmented, const CallBudget& budget) {
  const V::ImageInput leftCrop = pair.input(V::LEFT, insideImage(roi, pair.size(), "the ROI"), V::BGR8);
  const cv::Rect band = insideImage(rightBandFor(roi), pair.size(), "the right band");
  const V::ImageInput rightBand = pair.input(V::RIGHT, band, V::BGR8);
  const V::Rect bandRect = corba::toIdl(band);
  const V::Geometry stereo = corba::toIdl(geometry);
  V::FeatureList_var list = skills.call<V::ExtractFeatures>(
      "ExtractFeatures", budget.timeoutMs, budget.attempts,
      [&](V::ExtractFeatures_ptr s) { return s->extract(segmented, leftCrop, rightBand, bandRect, stereo); }, budget.onRetry);
  std::vector<ObjectFeatures> out;
  for (CORBA::ULong k = 0; k < list->length(); ++k) out.push_back(corba::toFeatures(list[k]));
  return out;
}

std::vector<ObjectShape> fitShapes(SkillDirectory& skills, const PairSource& pair, const RectifiedGeometry& geometry,
                                   const CameraMount& mount, const cv::Rect& roi, const V::SegmentationInput& segmented,
                                   const std::vector<ObjectFeatures>& features, const std::vector<std::string>& classes,
                                   const std::vector<ClassModel>& models, std::size_t objects, const CallBudget& budget) {
  const V::ImageInput leftCrop = pair.input(V::LEFT, insideImage(roi, pair.size(), "the ROI"), V::BGR8);
  const cv::Rect band = insideImage(rightBandFor(roi), pair.size(), "the right band");
  const V::ImageInput rightBand = pair.input(V::RIGHT, band, V::BGR8);
  const V::Rect bandRect = corba::toIdl(band);
  const V::Geometry stereo = corba::toIdl(geometry);
  const V::Mount cameraMount = corba::toIdl(mount);
  V::FeatureList featureList;
  featureList.length(static_cast<CORBA::ULong>(features.size()));
  for (std::size_t k = 0; k < features.size(); ++k) featureList[CORBA::ULong(k)] = corba::toIdl(features[k]);
  V::Strings classList;
  classList.length(static_cast<CORBA::ULong>(classes.size()));
  for (std::size_t k = 0; k < classes.size(); ++k) classList[CORBA::ULong(k)] = classes[k].c_str();
  V::ClassModelList modelList;
  modelList.length(static_cast<CORBA::ULong>(models.size()));
  for (std::size_t k = 0; k < models.size(); ++k) modelList[CORBA::ULong(k)] = corba::toIdl(models[k]);
  V::ObjectShapes_var shapes = skills.call<V::Reconstruct>(
      "Reconstruct", budget.timeoutMs, budget.attempts,
      [&](V::Reconstruct_ptr s) {
        return s->fitShapes(segmented, leftCrop, rightBand, bandRect, stereo, cameraMount, featureList, classList, modelList);
      },
      budget.onRetry);
  return corba::toObjectShapes(shapes.in(), objects);
}

namespace {

V::Look lookOf(const CyclePair& pair, const ContainerRoi& roi, const V::SegmentationInput& segmented,
               const std::vector<ObjectFeatures>& features, const std::vector<std::string>& classes,
               const std::vector<ObjectShape>& shapes) {
  V::Look look;
  look.stamp = corba::toIdl(pair.frame.stamp);
  look.source = "AcquireStereo";
  look.calibrationId = pair.frame.calibrationId.c_str();
  look.width = static_cast<CORBA::ULong>(pair.size.width);
  look.height = static_cast<CORBA::ULong>(pair.size.height);
  look.region = corba::toIdl(roi);
  look.segmented = segmented;
  look.features.length(static_cast<CORBA::ULong>(features.size()));
  for (std::size_t k = 0; k < features.size(); ++k) look.features[k] = corba::toIdl(features[k]);
  look.classes.length(static_cast<CORBA::ULong>(classes.size()));
  for (std::size_t k = 0; k < classes.size(); ++k) look.classes[k] = classes[k].c_str();
  look.shapes = corba::toIdl(shapes);
  look.cameraMount = corba::toIdl(pair.frame.mount);
  return look;
}

}  // namespace

StoredLook storeLook(SkillDirectory& skills, const CyclePair& pair, const ContainerRoi& roi,
                     const V::SegmentationInput& segmented, const std::vector<ObjectFeatures>& features,
                     const std::vector<std::string>& classes, const std::vector<ObjectShape>& shapes,
                     const CallBudget& budget) {
  return storeLook(skills, lookOf(pair, roi, segmented, features, classes, shapes), budget);
}

StoredLook storeLook(SkillDirectory& skills, const V::Look& look, const CallBudget& budget) {
  V::StoredLook_var ids = skills.call<V::WorldModel>(
      "WorldModel", budget.timeoutMs, budget.attempts, [&](V::WorldModel_ptr w) { return w->storeLook(look); },
      budget.onRetry);
  StoredLook out;
  out.frame = ids->frame;
  out.roi = ids->roi;
  out.segmentation.segmentation = ids->segmentation;
  for (CORBA::ULong k = 0; k < ids->objects.length(); ++k) out.segmentation.objects.push_back(ids->objects[k]);
  return out;
}

}  // namespace fv
