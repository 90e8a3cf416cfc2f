#pragma once
// The skill calls of a vision cycle, as the Sequencer makes them and the
// cycle benchmark measures them: one home for what travels on each call.
// Only what a skill needs goes on the wire: the left image in grey to
// DefineROI (SIFT needs no colour: a third of the bytes), the ROI's crop to
// ClosedLoopSegment, the right image's band to ExtractFeatures. Every call
// returns what the operation returns; the caller owns it (keep it in a _var).
#include <functional>
#include <string>

#include <opencv2/core.hpp>

#include "client/skill_directory.hpp"
#include "idl/friend_vision.hh"
#include "worldmodel/records.hpp"

namespace fv {

/// How one call may go: its timeout, how many connection attempts, and who
/// hears of a retry (the event log).
struct CallBudget {
  int timeoutMs = 10000;
  int attempts = 1;
  std::function<void(const std::string&)> onRetry;
};

FRIEND::Vision::StereoFrame* acquirePair(SkillDirectory& skills, const CallBudget& budget);

/// `container`'s ROI in the frame's left image.
FRIEND::Vision::ROI* containerRoi(SkillDirectory& skills, const FRIEND::Vision::StereoFrame& frame,
                                  const std::string& container, const CallBudget& budget);

/// The segmentation of `roi` of the frame's left image. InvalidInput when
/// `roi` is not inside it.
FRIEND::Vision::Segmentation* segmentRoi(SkillDirectory& skills, const FRIEND::Vision::StereoFrame& frame,
                                         const cv::Rect& roi, const FRIEND::Vision::SegmentRequest& request,
                                         const CallBudget& budget);

/// The features of every segmented object, measured in 3D with the right
/// image's band of the segmentation's ROI.
FRIEND::Vision::FeatureList* extractFeatures(SkillDirectory& skills, const FRIEND::Vision::StereoFrame& frame,
                                             const FRIEND::Vision::Segmentation& segmentation,
                                             const CallBudget& budget);

/// The World Model's record of a pair from AcquireStereo.
FrameRecord frameRecordOf(const FRIEND::Vision::StereoFrame& frame);

}  // namespace fv
