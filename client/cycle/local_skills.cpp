#include "client/cycle/local_skills.hpp"

#include "skills/colour/colour.hpp"
#include "skills/cycle/vision_cycle.hpp"
#include "skills/roi/roi.hpp"

namespace fv {

namespace {

/// The pixels of a pair of this process (InvalidInput for another's).
const StereoFrame& pixelsOf(const CyclePair& pair) {
  if (pair.frame.left.empty() || pair.frame.right.empty())
    throw InvalidInput("the pair's pixels are not in this process: it was taken by another implementation");
  return pair.frame;
}

}  // namespace

LocalSkills::LocalSkills(std::shared_ptr<ContainerLocator> containers) : containers_(std::move(containers)) {}

LocalSkills::LocalSkills(std::shared_ptr<ContainerLocator> containers, StereoSource& source,
                         const RectifiedGeometry& geometry, std::chrono::milliseconds grabAhead)
    : containers_(std::move(containers)),
      geometry_(geometry),
      grabber_(std::make_unique<GrabAhead>(source, frames_, grabAhead)) {}

LocalSkills::~LocalSkills() = default;

CyclePair LocalSkills::acquire(const CallBudget&, std::chrono::milliseconds) {
  if (!grabber_) throw InvalidInput("these skills have no stereo source: adopt a pair instead");
  const GrabAhead::Acquired acquired = grabber_->acquire();
  CyclePair out;
  out.frame = *acquired.frame;
  out.geometry = geometry_;
  out.size = out.frame.left.size();
  out.source = "AcquireStereo";
  return out;
}

void LocalSkills::release(const CyclePair&, const CallBudget&) {}  // the pair is a copy: nothing is held

CyclePair LocalSkills::adopt(cv::Mat left, cv::Mat right, const RectifiedGeometry& geometry) {
  requireColourPair(left, right);
  CyclePair out;
  out.size = left.size();
  out.frame.left = std::move(left);
  out.frame.right = std::move(right);
  out.geometry = geometry;
  return out;
}

ContainerRoi LocalSkills::fromContainer(const CyclePair& pair, const std::string& container,
                                        const std::optional<ContainerLocator::Corners>& lastSeen,
                                        const CallBudget&) {
  const StereoFrame& pixels = pixelsOf(pair);
  return containerRoiStep(*containers_, container, pixels.left, pair.geometry, lastSeen, pixels.right);
}

ClickRoi LocalSkills::fromPixel(const CyclePair& pair, cv::Point pixel, const CallBudget&) {
  const PixelRoi found = roiFromPixel(pixelsOf(pair).left, pixel);
  return {found.roi, found.iterations};
}

void LocalSkills::forgetPose(const std::string& container, const CallBudget&) { containers_->forgetPose(container); }

CycleSegmentation LocalSkills::segment(const CyclePair& pair, const cv::Rect& roi, const SegmentationOptions& options,
                                       Masks, const CallBudget&) {
  const cv::Mat& left = pixelsOf(pair).left;
  requireRoiInside(roi, left.size());
  CycleSegmentation out;
  static_cast<Segmentation&>(out) = segmentStep(left(roi), roi.tl(), options);
  return out;
}

std::vector<ObjectFeatures> LocalSkills::extract(const CyclePair& pair, const CycleSegmentation& segmentation,
                                                 const CallBudget&) {
  const StereoFrame& frame = pixelsOf(pair);
  requireRoiInside(segmentation.roi, frame.left.size());
  const cv::Rect band = rightBandFor(segmentation.roi);
  return featuresStep(segmentation, frame.left(segmentation.roi), frame.right(band), band, pair.geometry);
}

std::vector<ObjectShape> LocalSkills::reconstruct(const CyclePair& pair, const CycleSegmentation& segmentation,
                                                  const std::vector<ObjectFeatures>& features,
                                                  const std::vector<std::string>& classes,
                                                  const std::vector<ClassModel>& models, const CallBudget&) {
  const StereoFrame& frame = pixelsOf(pair);
  requireRoiInside(segmentation.roi, frame.left.size());
  const cv::Rect band = rightBandFor(segmentation.roi);
  return reconstructStep(segmentation, features, classes, models, frame.left(segmentation.roi), frame.right(band), band,
                         pair.geometry, pair.frame.mount);
}

}  // namespace fv
