#include "client/skill_client/corba_skills.hpp"

namespace fv {

namespace V = ::FRIEND::Vision;

namespace {

/// Where the pixels of a pair of these skills are: held by an AcquireStereo, or here.
struct CorbaPlace : PairPlace {
  explicit CorbaPlace(PairSource pixels) : pixels(std::move(pixels)) {}
  PairSource pixels;
};

CyclePair placed(PairSource pixels, const RectifiedGeometry& geometry) {
  CyclePair out;
  out.size = pixels.size();
  out.geometry = geometry;
  out.place = std::make_shared<const CorbaPlace>(std::move(pixels));
  return out;
}

/// A pair AcquireStereo answered: its facts, and its handle for the calls.
CyclePair toCyclePair(AcquiredPair acquired) {
  CyclePair out = placed(std::move(acquired.pixels), acquired.geometry);
  out.frame = std::move(acquired.frame);
  out.source = "AcquireStereo";
  return out;
}

/// Where a segmentation of these skills is held: its ClosedLoopSegment's handle.
struct HeldBySegment : SegmentationPlace {
  explicit HeldBySegment(const V::SegmentationRef& ref) : ref(ref) {}
  V::SegmentationRef ref;
};

}  // namespace

V::SegmentationInput CorbaSkills::inputOf(const CycleSegmentation& segmentation) {
  if (const auto* held = dynamic_cast<const HeldBySegment*>(segmentation.place.get()))
    return corba::heldSegmentation(held->ref);
  return corba::inlineSegmentation(corba::toIdl(segmentation));
}

const PairSource& CorbaSkills::pixelsOf(const CyclePair& pair) {
  const auto* here = dynamic_cast<const CorbaPlace*>(pair.place.get());
  if (!here) throw InvalidInput("the pair was not taken by the skills of a naming service");
  return here->pixels;
}

CyclePair CorbaSkills::acquire(const CallBudget& budget, std::chrono::milliseconds lease) {
  return toCyclePair(acquirePair(skills_, budget, lease));
}

void CorbaSkills::release(const CyclePair& pair, const CallBudget& budget) {
  if (dynamic_cast<const CorbaPlace*>(pair.place.get())) releasePair(skills_, pixelsOf(pair), budget);
}

std::optional<CyclePair> CorbaSkills::latest(const CallBudget& budget) {
  std::optional<AcquiredPair> newest = latestPair(skills_, budget);
  if (!newest) return std::nullopt;
  return toCyclePair(std::move(*newest));
}

CyclePair CorbaSkills::adopt(cv::Mat left, cv::Mat right, const RectifiedGeometry& geometry) {
  return placed(PairSource::local(std::move(left), std::move(right)), geometry);
}

ContainerRoi CorbaSkills::fromContainer(const CyclePair& pair, const std::string& container,
                                        const std::optional<ContainerLocator::Corners>& lastSeen,
                                        const CallBudget& budget) {
  return containerRoi(skills_, pixelsOf(pair), pair.geometry, container, budget, lastSeen);
}

ClickRoi CorbaSkills::fromPixel(const CyclePair& pair, cv::Point pixel, const CallBudget& budget) {
  return clickRoi(skills_, pixelsOf(pair), pixel.x, pixel.y, budget);
}

void CorbaSkills::forgetPose(const std::string& container, const CallBudget& budget) {
  forgetContainerPose(skills_, container, budget);
}

CycleSegmentation CorbaSkills::segment(const CyclePair& pair, const cv::Rect& roi, const SegmentationOptions& options,
                                       Masks masks, const CallBudget& budget) {
  SegmentedRoi found = segmentRoi(skills_, pixelsOf(pair), roi, options, corba::WithMasks(masks == Masks::Answered), budget);
  CycleSegmentation out;
  static_cast<Segmentation&>(out) = std::move(found.segmentation);
  out.place = std::make_shared<const HeldBySegment>(found.ref);
  return out;
}

std::vector<ObjectFeatures> CorbaSkills::extract(const CyclePair& pair, const CycleSegmentation& segmentation,
                                                 const CallBudget& budget) {
  return extractFeatures(skills_, pixelsOf(pair), pair.geometry, segmentation.roi, inputOf(segmentation), budget);
}

std::vector<ObjectShape> CorbaSkills::reconstruct(const CyclePair& pair, const CycleSegmentation& segmentation,
                                                  const std::vector<ObjectFeatures>& features,
                                                  const std::vector<std::string>& classes,
                                                  const std::vector<ClassModel>& models, const CallBudget& budget) {
  return fitShapes(skills_, pixelsOf(pair), pair.geometry, pair.frame.mount, segmentation.roi, inputOf(segmentation),
                   features, classes, models, segmentation.objects.size(), budget);
}

}  // namespace fv
