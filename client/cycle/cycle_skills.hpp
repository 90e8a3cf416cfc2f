#pragma once
// The one seam between a vision cycle's callers (the Sequencer, the HMI,
// `evaluate`, the benchmarks) and the skills that compute it: the
// operations of AcquireStereo, DefineROI, ClosedLoopSegment,
// ExtractFeatures and Reconstruct in project types. Two implementations: in process
// (client/cycle/local_skills.hpp: the steps of skills/cycle/vision_cycle.hpp,
// no ORB) and over CORBA (client/skill_client/corba_skills.hpp: the calls of
// skill_calls.hpp by name through the naming service). Both throw
// InvalidInput for bad arguments and NotFound or RuntimeFailure when the
// work fails; over a network also the types of skill_errors.hpp, and
// SystemFailure (client/skill_client/skill_directory.hpp) for a CORBA
// system exception that is neither a timeout nor a connection fault.
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_source.hpp"
#include "client/cycle/skill_errors.hpp"
#include "skills/cycle/vision_cycle.hpp"
#include "skills/features/object_features.hpp"
#include "skills/roi/container_locator.hpp"
#include "skills/segmentation/segmentation.hpp"
#include "worldmodel/records.hpp"

namespace fv {

/// How one call may go: its timeout, how many connection attempts, and who
/// hears of a retry (the event log). In process nothing times out.
struct CallBudget {
  int timeoutMs = 10000;
  int attempts = 1;
  std::function<void(const std::string&)> onRetry;
};

/// Where a pair's pixels are, as the implementation that took it knows.
class PairPlace {
 public:
  virtual ~PairPlace() = default;
};

/// A pair a cycle works on: its facts, its geometry, its size and where its
/// pixels are. Only the implementation that made it can use it.
struct CyclePair {
  StereoFrame frame;           ///< `left` and `right` hold pixels only in process
  RectifiedGeometry geometry;  ///< all zero when the pair carries no calibration
  cv::Size size;
  std::string source;  ///< who took it, for the World Model's frame record
  std::shared_ptr<const PairPlace> place;
};

/// Where a segmentation is held, as the implementation that made it knows.
class SegmentationPlace {
 public:
  virtual ~SegmentationPlace() = default;
};

/// A segmentation a cycle works on: the result and where it is held. Over
/// CORBA its masks stay with ClosedLoopSegment unless they were asked for
/// (the objects' masks are empty then); ExtractFeatures reads them there.
struct CycleSegmentation : Segmentation {
  std::shared_ptr<const SegmentationPlace> place;
};

/// Whether a caller needs a segmentation's masks itself (the HMI's click,
/// `evaluate` against the truth, reports), or only passes it on.
enum class Masks : bool { Held, Answered };

/// The ROI DefineROI defines around the object under a pixel of the left
/// image (the HMI's click): box and closed-loop iterations.
struct ClickRoi {
  cv::Rect box;
  int iterations = 0;
};

/// A cycle's lease on its pair ends when the cycle releases it, or once
/// no skill has read the pair for this long: longer than a call of a
/// cycle takes (10 s timeouts), so a working cycle keeps its pair; short
/// enough that a Sequencer that died frees it soon.
constexpr std::chrono::milliseconds kCycleLease{15000};
/// A pair taken only to be looked at (the HMI's live image): no lease.
constexpr std::chrono::milliseconds kNoLease{0};

class CycleSkills {
 public:
  virtual ~CycleSkills() = default;

  /// AcquireStereo: a new pair, leased to the caller for `lease` (zero:
  /// none) where another process holds it, so that others' pairs do not
  /// push it out of the ring before the cycle's last read; in process the
  /// pair is the caller's own and needs none.
  virtual CyclePair acquire(const CallBudget& budget, std::chrono::milliseconds lease) = 0;
  /// Ends the lease `acquire` took on `pair`, if any (none in process):
  /// after the cycle's last read or store of it. A lease that is not
  /// released ends in its time.
  virtual void release(const CyclePair& pair, const CallBudget& budget) = 0;
  /// A pair of this process's own (8-bit BGR, one size; InvalidInput
  /// otherwise), e.g. a rendered scene: its regions are sent inline.
  virtual CyclePair adopt(cv::Mat left, cv::Mat right, const RectifiedGeometry& geometry) = 0;

  /// DefineROI by container: `container` in the pair's left image, tried
  /// first where it was `lastSeen` when DefineROI remembers no pose of its own.
  virtual ContainerRoi fromContainer(const CyclePair& pair, const std::string& container,
                                     const std::optional<ContainerLocator::Corners>& lastSeen,
                                     const CallBudget& budget) = 0;
  /// DefineROI by click: the object under `pixel` of the left image.
  virtual ClickRoi fromPixel(const CyclePair& pair, cv::Point pixel, const CallBudget& budget) = 0;
  /// DefineROI forgets `container`'s remembered pose ("": every one's).
  virtual void forgetPose(const std::string& container, const CallBudget& budget) = 0;

  /// ClosedLoopSegment of `roi` of the left image (InvalidInput when it is
  /// not inside), in the frame's coordinates; its masks here when `masks`
  /// is Answered (in process they always are).
  virtual CycleSegmentation segment(const CyclePair& pair, const cv::Rect& roi, const SegmentationOptions& options,
                                    Masks masks, const CallBudget& budget) = 0;
  /// ExtractFeatures of every segmented object, in 3D with the right
  /// image's band of the segmentation's ROI when the pair has a geometry.
  virtual std::vector<ObjectFeatures> extract(const CyclePair& pair, const CycleSegmentation& segmentation,
                                              const CallBudget& budget) = 0;
  /// Reconstruct: each object whose class (`classes`, one per feature set;
  /// "" unclassified) has a model in `models`, as its shape in the base
  /// frame of the pair's mount (CyclePair::frame.mount).
  virtual std::vector<ObjectShape> reconstruct(const CyclePair& pair, const CycleSegmentation& segmentation,
                                               const std::vector<ObjectFeatures>& features,
                                               const std::vector<std::string>& classes,
                                               const std::vector<ClassModel>& models, const CallBudget& budget) = 0;
};

/// InvalidInput unless `left` and `right` are 8-bit BGR images of one size.
void requireColourPair(const cv::Mat& left, const cv::Mat& right);

/// The World Model's record of a pair of `size` taken by `source` (e.g.
/// "AcquireStereo").
FrameRecord frameRecordOf(const StereoFrame& frame, const cv::Size& size, const std::string& source);

}  // namespace fv
