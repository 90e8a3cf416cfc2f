#pragma once
// The skill calls of a vision cycle, as the Sequencer makes them, `evaluate
// --naming` computes its table with them and the cycle benchmark measures
// them: one home for what travels on each call, and the one place where
// the client converts between IDL and project types (once a call, at the
// boundary). Pixels cross the wire once: a pair AcquireStereo took stays
// in its ring and only its handle travels through the client; each skill
// reads the region it needs where the pair is held (the left image in grey
// for DefineROI, the ROI's crop for ClosedLoopSegment, the right image's
// band for ExtractFeatures). A client with a pair of its own (evaluate, an
// HMI's photo) sends those regions inline instead.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_source.hpp"
#include "client/cycle/cycle_skills.hpp"
#include "client/skill_client/skill_directory.hpp"
#include "idl/corba/segmentation_conversions.hpp"
#include "idl/friend_vision.hh"
#include "skills/features/object_features.hpp"
#include "skills/roi/container_locator.hpp"
#include "skills/segmentation/segmentation.hpp"
#include "worldmodel/records.hpp"

namespace fv {

/// Where a cycle's skills take their pixels from: a pair held by an
/// AcquireStereo (a handle), or a pair in this process (sent inline).
class PairSource {
 public:
  /// The pair `info` names, held where it was taken.
  static PairSource held(const FRIEND::Vision::FrameInfo& info);
  /// A pair of this process's own (8-bit BGR, one size).
  static PairSource local(cv::Mat left, cv::Mat right);

  cv::Size size() const { return size_; }
  /// What a skill is sent for `region` of one image, in `format`.
  FRIEND::Vision::ImageInput input(FRIEND::Vision::ImageSide side, const cv::Rect& region,
                                   FRIEND::Vision::PixelFormat format) const;
  /// What acquire answered for a held pair (null for a local one).
  const FRIEND::Vision::FrameInfo* heldInfo() const { return held_.get(); }

 private:
  cv::Size size_;
  std::shared_ptr<const FRIEND::Vision::FrameInfo> held_;  ///< empty for a local pair
  cv::Mat left_, right_;
};

/// A pair from AcquireStereo: its facts (no pixels: `frame.left` and
/// `frame.right` are empty), its geometry, and where its pixels are.
struct AcquiredPair {
  StereoFrame frame;
  RectifiedGeometry geometry;  ///< all zero when the pair carries no calibration
  PairSource pixels;
};

/// AcquireStereo.acquire: a new pair, leased to this cycle for `lease`
/// (zero: none; at most a minute), so that newer pairs do not push it out
/// of the ring while the cycle reads it. SkillFailure "SkillBusy" when
/// every pair the ring may lease is held ("busy: 7 pairs held by ...").
AcquiredPair acquirePair(SkillDirectory& skills, const CallBudget& budget, std::chrono::milliseconds lease);
/// Ends the lease acquirePair took on `pair`: true when one ended (false:
/// none was held, e.g. its time was up, or the holder restarted).
bool releasePair(SkillDirectory& skills, const PairSource& pair, const CallBudget& budget);
/// AcquireStereo.latest: the newest pair its ring holds, without taking
/// one or a lease (a viewer's); nullopt while the ring is empty.
std::optional<AcquiredPair> latestPair(SkillDirectory& skills, const CallBudget& budget);

/// The whole left image of a held pair, in colour, from the AcquireStereo
/// that holds it (AcquireStereo.pixels): what the HMI shows. InvalidInput
/// for a pair of this process's own (it has its pixels already).
cv::Mat heldLeftImage(SkillDirectory& skills, const PairSource& pair, const CallBudget& budget);

/// `container`'s ROI in the left image of a pair with `geometry`, tried
/// first where it was `lastSeen` when DefineROI remembers no pose of its own.
ContainerRoi containerRoi(SkillDirectory& skills, const PairSource& pair, const RectifiedGeometry& geometry,
                          const std::string& container, const CallBudget& budget,
                          const std::optional<ContainerLocator::Corners>& lastSeen = std::nullopt);

/// DefineROI forgets `container`'s remembered pose ("": every one's).
void forgetContainerPose(SkillDirectory& skills, const std::string& container, const CallBudget& budget);

/// A segmentation as ClosedLoopSegment answered it, and its handle there.
struct SegmentedRoi {
  Segmentation segmentation;  ///< the objects' masks empty unless asked for
  ::FRIEND::Vision::SegmentationRef ref;
};

/// The segmentation of `roi` of the left image, asked for with `options`'
/// mode, width and seed (the rest are the skill's, the same defaults as in
/// process), its masks answered when `masks` says so. InvalidInput when
/// `roi` is not inside the image.
SegmentedRoi segmentRoi(SkillDirectory& skills, const PairSource& pair, const cv::Rect& roi,
                        const SegmentationOptions& options, corba::WithMasks masks, const CallBudget& budget);

/// The features of every object of `segmented`, a segmentation of `roi`,
/// measured in 3D with the right image's band of the ROI and the pair's
/// geometry.
std::vector<ObjectFeatures> extractFeatures(SkillDirectory& skills, const PairSource& pair,
                                            const RectifiedGeometry& geometry, const cv::Rect& roi,
                                            const ::FRIEND::Vision::SegmentationInput& segmented,
                                            const CallBudget& budget);

/// Reconstruct: each classified object's shape in the base frame of
/// `mount`, from the same images as extractFeatures and the `features` it
/// answered (`objects`: how many the segmentation has, which bounds what
/// may come back).
std::vector<ObjectShape> fitShapes(SkillDirectory& skills, const PairSource& pair, const RectifiedGeometry& geometry,
                                   const CameraMount& mount, const cv::Rect& roi, const ::FRIEND::Vision::SegmentationInput& segmented,
                                   const std::vector<ObjectFeatures>& features, const std::vector<std::string>& classes,
                                   const std::vector<ClassModel>& models, std::size_t objects, const CallBudget& budget);

/// The ROI DefineROI defines around the object under pixel (x, y) of the
/// pair's left image (the HMI's click).
ClickRoi clickRoi(SkillDirectory& skills, const PairSource& pair, int x, int y, const CallBudget& budget);

/// One look into the container of `roi`, stored by the World Model servant
/// in one transaction (a client that does not hold the World Model's file:
/// the load benchmark and the tests; the Sequencer writes its own file): the pair's facts, the ROI, its segmentation (held or inline), and per object its
/// features and class ("" unclassified; either list may be shorter). The
/// row ids the look got.
StoredLook storeLook(SkillDirectory& skills, const CyclePair& pair, const ContainerRoi& roi,
                     const ::FRIEND::Vision::SegmentationInput& segmented, const std::vector<ObjectFeatures>& features,
                     const std::vector<std::string>& classes, const std::vector<ObjectShape>& shapes,
                     const CallBudget& budget);

/// Stores `look` as it is (a client that keeps its own looks, a retry
/// under the same key); the row ids it got.
StoredLook storeLook(SkillDirectory& skills, const ::FRIEND::Vision::Look& look, const CallBudget& budget);

}  // namespace fv
