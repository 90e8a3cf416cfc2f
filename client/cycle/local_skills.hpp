#pragma once
// The skills of a cycle in this process, no ORB: each operation of
// client/cycle/cycle_skills.hpp is the step of skills/cycle/vision_cycle.hpp
// a servant calls, with the same arguments, so a cycle computed here equals
// one computed by the skills of a naming service digit for digit. Pairs
// come from a StereoSource, taken as AcquireStereo takes them
// (camera/grab_ahead.hpp), or are adopted; nothing times out.
#include <chrono>
#include <memory>

#include "camera/frame_store.hpp"
#include "camera/grab_ahead.hpp"
#include "client/cycle/cycle_skills.hpp"

namespace fv {

class LocalSkills : public CycleSkills {
 public:
  /// Adopted pairs only (acquire is InvalidInput); containers by `containers`.
  explicit LocalSkills(std::shared_ptr<ContainerLocator> containers);
  /// Pairs of `geometry` from `source` (opened here), which must outlive
  /// this; `grabAhead` as `serve --grab-ahead`.
  LocalSkills(std::shared_ptr<ContainerLocator> containers, StereoSource& source, const RectifiedGeometry& geometry,
              std::chrono::milliseconds grabAhead = {});
  ~LocalSkills() override;

  CyclePair acquire(const CallBudget& budget, std::chrono::milliseconds lease) override;
  void release(const CyclePair& pair, const CallBudget& budget) override;
  CyclePair adopt(cv::Mat left, cv::Mat right, const RectifiedGeometry& geometry) override;
  ContainerRoi fromContainer(const CyclePair& pair, const std::string& container,
                             const std::optional<ContainerLocator::Corners>& lastSeen,
                             const CallBudget& budget) override;
  ClickRoi fromPixel(const CyclePair& pair, cv::Point pixel, const CallBudget& budget) override;
  void forgetPose(const std::string& container, const CallBudget& budget) override;
  /// In process the masks are always here: `masks` changes nothing.
  CycleSegmentation segment(const CyclePair& pair, const cv::Rect& roi, const SegmentationOptions& options, Masks masks,
                            const CallBudget& budget) override;
  std::vector<ObjectFeatures> extract(const CyclePair& pair, const CycleSegmentation& segmentation,
                                      const CallBudget& budget) override;
  std::vector<ObjectShape> reconstruct(const CyclePair& pair, const CycleSegmentation& segmentation,
                                       const std::vector<ObjectFeatures>& features, const std::vector<std::string>& classes,
                                       const std::vector<ClassModel>& models, const CallBudget& budget) override;

  ContainerLocator& containers() { return *containers_; }

 private:
  std::shared_ptr<ContainerLocator> containers_;
  RectifiedGeometry geometry_;
  FrameStore frames_{4};
  std::unique_ptr<GrabAhead> grabber_;  ///< null without a source
};

}  // namespace fv
