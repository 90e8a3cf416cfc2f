#pragma once
// The skills of a cycle over CORBA: client/cycle/cycle_skills.hpp's
// operations as the calls of skill_calls.hpp, by name through a
// SkillDirectory (timeouts, retries, healing). A pair AcquireStereo took
// stays in its ring and only its handle travels; an adopted pair's regions
// are sent inline.
#include "client/cycle/cycle_skills.hpp"
#include "client/skill_client/skill_calls.hpp"

namespace fv {

class CorbaSkills : public CycleSkills {
 public:
  explicit CorbaSkills(SkillDirectory& skills) : skills_(skills) {}

  CyclePair acquire(const CallBudget& budget, std::chrono::milliseconds lease) override;
  void release(const CyclePair& pair, const CallBudget& budget) override;
  CyclePair adopt(cv::Mat left, cv::Mat right, const RectifiedGeometry& geometry) override;
  ContainerRoi fromContainer(const CyclePair& pair, const std::string& container,
                             const std::optional<ContainerLocator::Corners>& lastSeen,
                             const CallBudget& budget) override;
  ClickRoi fromPixel(const CyclePair& pair, cv::Point pixel, const CallBudget& budget) override;
  void forgetPose(const std::string& container, const CallBudget& budget) override;
  CycleSegmentation segment(const CyclePair& pair, const cv::Rect& roi, const SegmentationOptions& options,
                            Masks masks, const CallBudget& budget) override;
  std::vector<ObjectFeatures> extract(const CyclePair& pair, const CycleSegmentation& segmentation,
                                      const CallBudget& budget) override;
  std::vector<ObjectShape> reconstruct(const CyclePair& pair, const CycleSegmentation& segmentation,
                                       const std::vector<ObjectFeatures>& features, const std::vector<std::string>& classes,
                                       const std::vector<ClassModel>& models, const CallBudget& budget) override;

  /// The newest pair AcquireStereo holds, without taking one or a lease:
  /// what a viewer shows while cycles acquire; nullopt while none is held.
  std::optional<CyclePair> latest(const CallBudget& budget);

  /// Where a pair of these skills is (InvalidInput for another's).
  static const PairSource& pixelsOf(const CyclePair& pair);
  /// How ExtractFeatures and the WorldModel get `segmentation`: its handle
  /// when ClosedLoopSegment holds it, else whole, masks included.
  static ::FRIEND::Vision::SegmentationInput inputOf(const CycleSegmentation& segmentation);
  SkillDirectory& directory() { return skills_; }

 private:
  SkillDirectory& skills_;
};

}  // namespace fv
