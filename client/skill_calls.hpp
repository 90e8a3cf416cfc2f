#pragma once
// The skill calls of a vision cycle, as the Sequencer makes them, `evaluate
// --naming` computes its table with them and the cycle benchmark measures
// them: one home for what travels on each call, and the one place where
// the client converts between IDL and project types (once a call, at the
// boundary). Only what a skill needs goes on the wire: the left image in
// grey with the pair's geometry to DefineROI (SIFT needs no colour: a
// third of the bytes), the ROI's crop to ClosedLoopSegment, the right
// image's band to ExtractFeatures.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_source.hpp"
#include "client/skill_directory.hpp"
#include "skills/container_locator.hpp"
#include "skills/object_features.hpp"
#include "skills/segmentation.hpp"
#include "worldmodel/records.hpp"

namespace fv {

/// How one call may go: its timeout, how many connection attempts, and who
/// hears of a retry (the event log).
struct CallBudget {
  int timeoutMs = 10000;
  int attempts = 1;
  std::function<void(const std::string&)> onRetry;
};

/// A pair from AcquireStereo: its images are views into the reply's bytes,
/// which `reply` keeps alive (no copy of 4.7 MB).
struct AcquiredPair {
  StereoFrame frame;
  RectifiedGeometry geometry;  ///< all zero when the pair carries no calibration
  std::shared_ptr<const void> reply;
};

AcquiredPair acquirePair(SkillDirectory& skills, const CallBudget& budget);

/// `container`'s ROI in the left image of a pair with `geometry`, tried
/// first where it was `lastSeen` when DefineROI remembers no pose of its own.
ContainerRoi containerRoi(SkillDirectory& skills, const cv::Mat& left, const RectifiedGeometry& geometry,
                          const std::string& container, const CallBudget& budget,
                          const std::optional<ContainerLocator::Corners>& lastSeen = std::nullopt);

/// DefineROI forgets `container`'s remembered pose ("": every one's).
void forgetContainerPose(SkillDirectory& skills, const std::string& container, const CallBudget& budget);

/// The segmentation of `roi` of the left image, asked for with `options`'
/// mode, width and seed (the rest are the skill's, the same defaults as in
/// process). InvalidInput when `roi` is not inside the image.
Segmentation segmentRoi(SkillDirectory& skills, const cv::Mat& left, const cv::Rect& roi,
                        const SegmentationOptions& options, const CallBudget& budget);

/// The features of every segmented object, measured in 3D with the right
/// image's band of the segmentation's ROI and the pair's geometry.
std::vector<ObjectFeatures> extractFeatures(SkillDirectory& skills, const cv::Mat& right,
                                            const RectifiedGeometry& geometry, const Segmentation& segmentation,
                                            const CallBudget& budget);

/// The World Model's record of a pair taken by `source` (e.g. "AcquireStereo").
FrameRecord frameRecordOf(const StereoFrame& frame, const std::string& source);

}  // namespace fv
