#pragma once
// The skill servants: thin. Each converts IDL to skills types (checking
// every argument, idl/corba/idl_conversions.hpp), calls the algorithm, and
// maps errors to the operation's IDL exceptions with the reason. Nothing a
// remote caller sends can crash the server: every exception is caught.
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "camera/frame_store.hpp"
#include "camera/grab_ahead.hpp"
#include "camera/stereo_source.hpp"
#include "idl/friend_vision.hh"
#include "server/frame_access.hpp"
#include "server/segmentation_access.hpp"
#include "server/segmentation_store.hpp"
#include "skills/roi/container_locator.hpp"
#include "skills/segmentation/segmentation.hpp"
#include "skills/stereo/stereo.hpp"

namespace fv::corba {

/// Name, state and version of every skill; the state is BUSY while a call
/// runs and FAILED after a call failed at run time (not for bad input).
class SkillCore {
 public:
  explicit SkillCore(std::string name) : name_(std::move(name)) {}
  const std::string& name() const { return name_; }
  ::FRIEND::Vision::SkillState state() const { return state_.load(); }

  /// Which IDL user exceptions an operation may raise.
  enum Raises : unsigned { kInvalidArgument = 1, kNotFound = 2, kCameraFailure = 4, kBusy = 8, kFrameGone = 16 };

  /// Runs `work`, keeping the state and turning every C++ exception into
  /// one the operation may raise (or a CORBA system exception).
  template <class Work>
  auto run(unsigned raises, Work&& work) -> decltype(work()) {
    StateGuard guard(*this);
    try {
      auto result = work();
      guard.succeeded();
      return result;
    } catch (...) {
      guard.failed(currentIsRuntimeFailure());
      rethrowAsIdl(raises);
    }
  }

 private:
  class StateGuard {
   public:
    explicit StateGuard(SkillCore& core);
    ~StateGuard();
    void succeeded() { outcome_ = ::FRIEND::Vision::IDLE; }
    void failed(bool runtime) { outcome_ = runtime ? ::FRIEND::Vision::FAILED : ::FRIEND::Vision::IDLE; }

   private:
    SkillCore& core_;
    ::FRIEND::Vision::SkillState outcome_ = ::FRIEND::Vision::FAILED;
  };
  /// False when the exception being handled says the caller's input was
  /// bad: the skill itself is fine then.
  static bool currentIsRuntimeFailure();
  /// Translates the exception being handled into an IDL one.
  [[noreturn]] void rethrowAsIdl(unsigned raises);

  std::string name_;
  std::atomic<int> running_{0};
  std::atomic<::FRIEND::Vision::SkillState> state_{::FRIEND::Vision::IDLE};
};

/// The version every servant reports.
const char* skillVersion();

/// A servant whose answers carry its own object reference (a handle's
/// holder, for consumers in other processes): set once it is activated,
/// before it is published.
class HoldsResults {
 public:
  virtual ~HoldsResults() = default;
  virtual void setSelf(CORBA::Object_ptr self) = 0;
};

/// Keeps each segmentation in `store` (which the process's ExtractFeatures
/// and WorldModel read in memory) and answers its handle; the masks go to
/// the caller only when it asks for them.
class ClosedLoopSegmentServant : public POA_FRIEND::Vision::ClosedLoopSegment, public HoldsResults {
 public:
  explicit ClosedLoopSegmentServant(FrameAccess frames = FrameAccess(),
                                    std::shared_ptr<SegmentationStore> store = std::make_shared<SegmentationStore>())
      : core_("ClosedLoopSegment"), frames_(std::move(frames)), store_(std::move(store)) {}
  void setSelf(CORBA::Object_ptr self) override { self_ = ::FRIEND::Vision::ClosedLoopSegment::_narrow(self); }
  char* name() override { return CORBA::string_dup(core_.name().c_str()); }
  ::FRIEND::Vision::SkillState state() override { return core_.state(); }
  char* version() override { return CORBA::string_dup(skillVersion()); }
  CORBA::UShort interfaceVersion() override { return ::FRIEND::Vision::INTERFACE_VERSION; }
  ::FRIEND::Vision::HeldSegmentation* segment(const ::FRIEND::Vision::ImageInput& crop,
                                              const ::FRIEND::Vision::Rect& region,
                                              const ::FRIEND::Vision::SegmentRequest& request) override;
  ::FRIEND::Vision::Segmentation* held(const ::FRIEND::Vision::SegmentationRef& ref, CORBA::Boolean withMasks) override;

 private:
  SkillCore core_;
  FrameAccess frames_;
  std::shared_ptr<SegmentationStore> store_;
  ::FRIEND::Vision::ClosedLoopSegment_var self_;
};

class ExtractFeaturesServant : public POA_FRIEND::Vision::ExtractFeatures {
 public:
  explicit ExtractFeaturesServant(FrameAccess frames = FrameAccess(), SegmentationAccess segmentations = SegmentationAccess())
      : core_("ExtractFeatures"), frames_(std::move(frames)), segmentations_(std::move(segmentations)) {}
  char* name() override { return CORBA::string_dup(core_.name().c_str()); }
  ::FRIEND::Vision::SkillState state() override { return core_.state(); }
  char* version() override { return CORBA::string_dup(skillVersion()); }
  CORBA::UShort interfaceVersion() override { return ::FRIEND::Vision::INTERFACE_VERSION; }
  ::FRIEND::Vision::FeatureList* extract(const ::FRIEND::Vision::SegmentationInput& segmented,
                                         const ::FRIEND::Vision::ImageInput& leftCrop,
                                         const ::FRIEND::Vision::ImageInput& rightBand,
                                         const ::FRIEND::Vision::Rect& band,
                                         const ::FRIEND::Vision::Geometry& stereo) override;

 private:
  SkillCore core_;
  FrameAccess frames_;
  SegmentationAccess segmentations_;
};

/// Fits each classified object's class shape (the fifth skill, after
/// classify): reads the segmentation and the images as ExtractFeatures does
/// and calls reconstructStep; the class models come with the request (the
/// Sequencer has them from the World Model) and are checked as a file's.
class ReconstructServant : public POA_FRIEND::Vision::Reconstruct {
 public:
  explicit ReconstructServant(FrameAccess frames = FrameAccess(), SegmentationAccess segmentations = SegmentationAccess())
      : core_("Reconstruct"), frames_(std::move(frames)), segmentations_(std::move(segmentations)) {}
  char* name() override { return CORBA::string_dup(core_.name().c_str()); }
  ::FRIEND::Vision::SkillState state() override { return core_.state(); }
  char* version() override { return CORBA::string_dup(skillVersion()); }
  CORBA::UShort interfaceVersion() override { return ::FRIEND::Vision::INTERFACE_VERSION; }
  ::FRIEND::Vision::ObjectShapes* fitShapes(const ::FRIEND::Vision::SegmentationInput& segmented,
                                            const ::FRIEND::Vision::ImageInput& leftCrop,
                                            const ::FRIEND::Vision::ImageInput& rightBand,
                                            const ::FRIEND::Vision::Rect& band, const ::FRIEND::Vision::Geometry& stereo,
                                            const ::FRIEND::Vision::Mount& cameraMount,
                                            const ::FRIEND::Vision::FeatureList& features,
                                            const ::FRIEND::Vision::Strings& classes,
                                            const ::FRIEND::Vision::ClassModelList& models) override;

 private:
  SkillCore core_;
  FrameAccess frames_;
  SegmentationAccess segmentations_;
};

/// Serves one StereoSource into a ring of held pairs (`frames`, which the
/// process's other skills read in memory); acquire answers a handle. Grabs
/// are serialised (a camera grabs one pair at a time), a second concurrent
/// acquire gets SkillBusy; pixels() serves any number of callers.
class AcquireStereoServant : public POA_FRIEND::Vision::AcquireStereo, public HoldsResults {
 public:
  /// `grabAhead`: how old a look-ahead pair may be when it is answered
  /// (camera/grab_ahead.hpp); zero grabs each pair when it is asked for.
  /// `mount`, when given, is every pair's camera mount (serve --mount);
  /// else each pair's own (StereoFrame::mount).
  AcquireStereoServant(std::unique_ptr<StereoSource> source, RectifiedGeometry geometry,
                       std::shared_ptr<FrameStore> frames, std::chrono::milliseconds grabAhead = {},
                       std::optional<CameraMount> mount = std::nullopt);
  ~AcquireStereoServant() override;
  /// Its own object reference, which every FrameRef it answers carries.
  void setSelf(CORBA::Object_ptr self) override { self_ = ::FRIEND::Vision::AcquireStereo::_narrow(self); }
  char* name() override { return CORBA::string_dup(core_.name().c_str()); }
  ::FRIEND::Vision::SkillState state() override { return core_.state(); }
  char* version() override { return CORBA::string_dup(skillVersion()); }
  CORBA::UShort interfaceVersion() override { return ::FRIEND::Vision::INTERFACE_VERSION; }
  ::FRIEND::Vision::FrameInfo* acquire(CORBA::ULong leaseMs) override;
  CORBA::Boolean release(const ::FRIEND::Vision::FrameRef& frame) override;
  ::FRIEND::Vision::FrameInfo* latest() override;
  /// Keeps the caller (server/caller_identity.hpp) for the upcall.
  CORBA::Boolean _dispatch(omniCallHandle& handle) override;

  ::FRIEND::Vision::Image* pixels(const ::FRIEND::Vision::FrameRef& frame, ::FRIEND::Vision::ImageSide side,
                                  const ::FRIEND::Vision::Rect& region, ::FRIEND::Vision::PixelFormat format) override;
  ::FRIEND::Vision::RawStereoFrame* rawPair(const ::FRIEND::Vision::FrameRef& frame) override;
  ::FRIEND::Vision::RawStereoFrame* rawRows(const ::FRIEND::Vision::FrameRef& frame, CORBA::ULong firstRow,
                                            CORBA::ULong rowCount) override;
  CORBA::Boolean awaitNewer(CORBA::ULongLong after, CORBA::ULong waitMs,
                            ::FRIEND::Vision::FrameRef_out frame) override;
  char* sourceDescription() override;

 private:
  SkillCore core_;
  std::unique_ptr<StereoSource> source_;
  RectifiedGeometry geometry_;
  std::optional<CameraMount> mount_;
  std::shared_ptr<FrameStore> frames_;
  std::unique_ptr<GrabAhead> grabber_;  ///< reset before source_ closes
  ::FRIEND::Vision::AcquireStereo_var self_;
  std::mutex grabbing_;
  std::atomic<int> waiting_{0};  ///< awaitNewer callers held now

  ::FRIEND::Vision::FrameRef refTo(std::uint64_t handle) const;
  ::FRIEND::Vision::FrameInfo* infoOf(const StereoFrame& pair, std::uint64_t handle) const;
  /// SkillBusy (PAIRS_LEASED) when the ring leases no more pairs.
  void requireALeaseFree() const;
  void leaseTo(std::uint64_t handle, std::chrono::milliseconds length);

 public:
  /// The longest wait awaitNewer takes (longer is InvalidArgument): a
  /// caller's thread in this server is held that long at most.
  static constexpr CORBA::ULong kMaxAwaitMs = 10000;
  /// How many awaitNewer callers are held at once (a follower per skill
  /// process of the robot needs one each). Past them a caller is answered
  /// at once, with a pair newer than `after` if one is there: a thousand
  /// callers waiting 10 s each held every thread of the server's pool, and
  /// good calls waited (issue 23).
  static constexpr int kMaxWaiters = 8;

  /// The held pair `frame` names: FrameGone for another ring's handle.
  std::shared_ptr<const StereoFrame> held(const ::FRIEND::Vision::FrameRef& frame) const;
  /// The raw frame of a held pair; NotFound when its source keeps none.
  std::shared_ptr<const RawStereo> heldRaw(const ::FRIEND::Vision::FrameRef& frame) const;
};

/// Containers by their model image (the catalogue's models, built before
/// the server says READY; the last pose remembered as the prior of the
/// next search: containers do not move) and objects by a clicked pixel.
class DefineROIServant : public POA_FRIEND::Vision::DefineROI {
 public:
  explicit DefineROIServant(std::shared_ptr<ContainerLocator> containers, FrameAccess frames = FrameAccess());
  char* name() override { return CORBA::string_dup(core_.name().c_str()); }
  ::FRIEND::Vision::SkillState state() override { return core_.state(); }
  char* version() override { return CORBA::string_dup(skillVersion()); }
  CORBA::UShort interfaceVersion() override { return ::FRIEND::Vision::INTERFACE_VERSION; }
  ::FRIEND::Vision::ROI* fromContainer(const ::FRIEND::Vision::ImageInput& scene, const ::FRIEND::Vision::Geometry& camera,
                                       const char* container, const ::FRIEND::Vision::Points& lastSeen) override;
  void forgetPose(const char* container) override;
  ::FRIEND::Vision::ROI* fromPixel(const ::FRIEND::Vision::ImageInput& scene, CORBA::Long x, CORBA::Long y) override;

 private:
  SkillCore core_;
  std::shared_ptr<ContainerLocator> containers_;
  FrameAccess frames_;
};

}  // namespace fv::corba
