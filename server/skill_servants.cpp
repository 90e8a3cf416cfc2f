#include "server/skill_servants.hpp"

#include <iostream>
#include <cstdio>

#include <opencv2/core.hpp>

#include "base/errors.hpp"
#include "base/rect_text.hpp"
#include "base/version.hpp"
#include "camera/errors.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/corba/wire_error.hpp"
#include "server/caller_identity.hpp"
#include "skills/cycle/vision_cycle.hpp"
#include "skills/roi/roi.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

const char* skillVersion() {
  static const std::string text = std::string("friend-vision ") + version();
  return text.c_str();
}

namespace {

/// DefineROI's answers are in the left image's coordinates, and a container
/// or a click needs all of it: a held scene is the whole left image.
void requireWholeLeftImage(const V::ImageInput& scene) {
  if (scene._d() != V::HELD_REGION) return;
  const V::HeldRegion& held = scene.held();
  if (held.side != V::LEFT || held.region.x != 0 || held.region.y != 0)
    throw WireRefusal(V::BAD_VALUE, "scene", "", "a held scene must be the whole left image (a region at 0,0 of the left side)");
}

/// The pixels of `crop`, the ROI `roi` of the left image (ClosedLoopSegment
/// segments it, ExtractFeatures matches its texture): a held crop must be
/// that region of the left side, an inline one must have its size.
HeldPixels leftCropOf(const FrameAccess& frames, const V::ImageInput& crop, const cv::Rect& roi) {
  if (crop._d() == V::HELD_REGION && (crop.held().side != V::LEFT || toRect(crop.held().region) != roi))
    throw WireRefusal(V::INCONSISTENT, "ROI crop", "", "a held ROI crop must be the ROI " + toString(roi) + " of the left image");
  HeldPixels pixels = frames.resolve(crop, "ROI crop");
  if (pixels.image.cols != roi.width || pixels.image.rows != roi.height)
    throw WireRefusal(V::SIZE_MISMATCH, "ROI crop", "", "ROI crop is " + std::to_string(pixels.image.cols) + "x" + std::to_string(pixels.image.rows) +
                       " but the ROI says " + std::to_string(roi.width) + "x" + std::to_string(roi.height));
  return pixels;
}

/// What ExtractFeatures and Reconstruct both read: the segmentation with
/// its masks, the ROI crop of the left image and the right image's band.
struct StereoInputs {
  std::shared_ptr<const Segmentation> segmentation;
  HeldPixels left, right;
};

StereoInputs stereoInputsOf(const SegmentationAccess& segmentations, const FrameAccess& frames,
                            const V::SegmentationInput& segmented, const V::ImageInput& leftCrop,
                            const V::ImageInput& rightBand, const V::Rect& band) {
  StereoInputs in;
  in.segmentation = segmentations.resolve(segmented, WithMasks::Yes, "segmentation");
  in.left = leftCropOf(frames, leftCrop, in.segmentation->roi);
  if (rightBand._d() == V::HELD_REGION && (rightBand.held().side != V::RIGHT || toRect(rightBand.held().region) != toRect(band)))
    throw WireRefusal(V::INCONSISTENT, "right image band", "", "a held right band must be the band " + toString(toRect(band)) + " of the right image");
  in.right = frames.resolve(rightBand, "right image band");
  return in;
}

}  // namespace

SkillCore::StateGuard::StateGuard(SkillCore& core) : core_(core) {
  ++core_.running_;
  core_.state_ = V::BUSY;
}

SkillCore::StateGuard::~StateGuard() {
  if (--core_.running_ == 0) core_.state_ = outcome_;
}

bool SkillCore::currentIsRuntimeFailure() {
  try {
    throw;
  } catch (const fv::InvalidInput&) {
    return false;
  } catch (const V::InvalidArgument&) {
    return false;
  } catch (const V::SkillBusy&) {
    return false;
  } catch (const V::FrameGone&) {
    return false;
  } catch (...) {
    return true;
  }
}

void SkillCore::rethrowAsIdl(unsigned raises) {
  try {
    throw;
  } catch (const CORBA::UserException&) {
    throw;  // already an IDL exception
  } catch (const CORBA::SystemException&) {
    throw;
  } catch (const fv::FrameGone& e) {
    const bool segmentation = dynamic_cast<const SegmentationGone*>(&e) != nullptr;
    const V::ErrorInfo info = segmentation ? errorInfo(V::SEGMENTATION_NOT_HELD, e.what(), "segmentation")
                                           : errorInfo(V::FRAME_NOT_HELD, e.what(), "frame");
    if (raises & kFrameGone) throw V::FrameGone(info);
    if (raises & kInvalidArgument) throw V::InvalidArgument(info);
    std::cerr << name_ << ": " << e.what() << "\n";
    throw CORBA::BAD_PARAM(0, CORBA::COMPLETED_NO);
  } catch (const fv::InvalidInput& e) {
    if (raises & kInvalidArgument) throw V::InvalidArgument(invalidInputInfo(e));
    std::cerr << name_ << ": invalid input where none was expected: " << e.what() << "\n";
    throw CORBA::BAD_PARAM(0, CORBA::COMPLETED_NO);
  } catch (const fv::NotFound& e) {
    if (raises & kNotFound) throw V::NotFound(errorInfo(V::NOT_IN_SCENE, e.what()));
    // acquire: a source with nothing left to give is a camera that cannot deliver.
    if (raises & kCameraFailure) throw V::CameraFailure(errorInfo(V::CAMERA_FAILED, e.what(), "camera"));
    std::cerr << name_ << ": " << e.what() << "\n";
    throw CORBA::INTERNAL(0, CORBA::COMPLETED_YES);
  } catch (const fv::CameraFailure& e) {
    if (raises & kCameraFailure) throw V::CameraFailure(errorInfo(V::CAMERA_FAILED, e.what(), "camera"));
    std::cerr << name_ << ": " << e.what() << "\n";
    throw CORBA::INTERNAL(0, CORBA::COMPLETED_YES);
  } catch (const std::bad_alloc&) {
    std::cerr << name_ << ": out of memory\n";
    throw CORBA::NO_MEMORY(0, CORBA::COMPLETED_NO);
  } catch (const std::exception& e) {
    // A run-time failure the operation has no IDL exception for, or a bug
    // (a cv::Exception past the checks): logged here, INTERNAL for the peer.
    std::cerr << name_ << ": internal error: " << e.what() << "\n";
    throw CORBA::INTERNAL(0, CORBA::COMPLETED_MAYBE);
  } catch (...) {
    std::cerr << name_ << ": unknown internal error\n";
    throw CORBA::UNKNOWN(0, CORBA::COMPLETED_MAYBE);
  }
}

V::HeldSegmentation* ClosedLoopSegmentServant::segment(const V::ImageInput& crop, const V::Rect& region,
                                                       const V::SegmentRequest& request) {
  return core_.run(SkillCore::kInvalidArgument | SkillCore::kFrameGone, [&] {
    const cv::Rect roi = toRect(region);
    const HeldPixels pixels = leftCropOf(frames_, crop, roi);
    // Where the crop lies in its frame: a segmentation elsewhere (x = -10)
    // would only be refused later, by the skills it is passed to.
    requireRoiWithinLimits(roi, "the region to segment");
    const cv::Mat& image = pixels.image;
    SegmentationOptions options;
    options.mode = toMode(request.mode);
    options.width = request.width;
    if (request.seeded) options.seed = toInterval(request.seed);
    Segmentation segmentation = segmentStep(image, roi.tl(), options);
    auto* out = new V::HeldSegmentation;
    out->segmented = toIdl(segmentation, WithMasks(request.withMasks));
    out->ref.store = store_->id().c_str();
    out->ref.id = store_->put(std::move(segmentation));
    out->ref.holder = V::ClosedLoopSegment::_duplicate(self_.in());
    return out;
  });
}

V::Segmentation* ClosedLoopSegmentServant::held(const V::SegmentationRef& ref, CORBA::Boolean withMasks) {
  return core_.run(SkillCore::kFrameGone, [&] {
    // The caller's store name is not echoed: it may be of any length.
    if (store_->id() != ref.store.in())
      throw SegmentationGone("segmentation " + std::to_string(ref.id) +
                             " names another ring than this ClosedLoopSegment's");
    return new V::Segmentation(toIdl(*store_->get(ref.id), WithMasks(withMasks)));
  });
}

V::FeatureList* ExtractFeaturesServant::extract(const V::SegmentationInput& segmented, const V::ImageInput& leftCrop,
                                                const V::ImageInput& rightBand, const V::Rect& band,
                                                const V::Geometry& stereo) {
  return core_.run(SkillCore::kInvalidArgument | SkillCore::kFrameGone, [&] {
    const StereoInputs in = stereoInputsOf(segmentations_, frames_, segmented, leftCrop, rightBand, band);
    const std::vector<ObjectFeatures> features =
        featuresStep(*in.segmentation, in.left.image, in.right.image, toRect(band), toGeometry(stereo));
    auto* out = new V::FeatureList;
    out->length(static_cast<CORBA::ULong>(features.size()));
    for (std::size_t k = 0; k < features.size(); ++k) (*out)[k] = toIdl(features[k]);
    return out;
  });
}

V::ObjectShapes* ReconstructServant::fitShapes(const V::SegmentationInput& segmented, const V::ImageInput& leftCrop,
                                               const V::ImageInput& rightBand, const V::Rect& band,
                                               const V::Geometry& stereo, const V::Mount& cameraMount,
                                               const V::FeatureList& featureList, const V::Strings& classList,
                                               const V::ClassModelList& modelList) {
  return core_.run(SkillCore::kInvalidArgument | SkillCore::kFrameGone, [&] {
    // The cheap checks first: nothing is fetched for a request refused anyway.
    const CameraMount mount = toMount(cameraMount, "camera mount");
    const std::vector<ClassModel> models = toClassModels(modelList);
    if (featureList.length() != classList.length())
      throw WireRefusal(V::SIZE_MISMATCH, "classes", std::to_string(featureList.length()),
                        "classes: expected one per feature set (" + std::to_string(featureList.length()) + "), got " +
                            std::to_string(classList.length()));
    const StereoInputs in = stereoInputsOf(segmentations_, frames_, segmented, leftCrop, rightBand, band);
    const Segmentation& seg = *in.segmentation;
    if (featureList.length() != seg.objects.size())
      throw WireRefusal(V::SIZE_MISMATCH, "features", std::to_string(seg.objects.size()),
                        "features: expected one per segmented object (" + std::to_string(seg.objects.size()) + "), got " +
                            std::to_string(featureList.length()));
    std::vector<ObjectFeatures> features;
    std::vector<std::string> classes;
    for (CORBA::ULong k = 0; k < featureList.length(); ++k) {
      features.push_back(toFeatures(featureList[k]));
      classes.push_back(toName(classList[k].in(), "class"));
    }
    return new V::ObjectShapes(toIdl(reconstructStep(seg, features, classes, models, in.left.image, in.right.image,
                                                     toRect(band), toGeometry(stereo), mount)));
  });
}

AcquireStereoServant::AcquireStereoServant(std::unique_ptr<StereoSource> source, RectifiedGeometry geometry,
                                           std::shared_ptr<FrameStore> frames, std::chrono::milliseconds grabAhead,
                                           std::optional<CameraMount> mount)
    : core_("AcquireStereo"),
      source_(std::move(source)),
      geometry_(geometry),
      mount_(mount),
      frames_(std::move(frames)),
      grabber_(std::make_unique<GrabAhead>(*source_, *frames_, grabAhead)) {}

AcquireStereoServant::~AcquireStereoServant() {
  grabber_.reset();  // its look-ahead grab ends before the source closes
  source_->close();
}

V::FrameInfo* AcquireStereoServant::acquire(CORBA::ULong leaseMs) {
  return core_.run(SkillCore::kCameraFailure | SkillCore::kBusy | SkillCore::kInvalidArgument, [&] {
    if (leaseMs > V::MAX_LEASE_MS)
      throw WireRefusal(V::TOO_LARGE, "leaseMs", std::to_string(V::MAX_LEASE_MS) + " ms",
                        "a pair is leased for at most " + std::to_string(V::MAX_LEASE_MS) + " ms, asked " +
                            std::to_string(leaseMs) + " ms");
    std::unique_lock<std::mutex> lock(grabbing_, std::try_to_lock);
    if (!lock.owns_lock())
      throw V::SkillBusy(errorInfo(V::SKILL_BUSY, "AcquireStereo is grabbing a pair for another caller"));
    if (leaseMs > 0) requireALeaseFree();
    const GrabAhead::Acquired pair = grabber_->acquire();
    if (leaseMs > 0) leaseTo(pair.handle, std::chrono::milliseconds(leaseMs));
    return infoOf(*pair.frame, pair.handle);
  });
}

void AcquireStereoServant::requireALeaseFree() const {
  const FrameStore::Ring::Leases leases = frames_->leases();
  if (leases.held < frames_->maxLeases()) return;
  const double endsInS = std::chrono::duration<double>(leases.firstEndsIn).count();
  char first[32];
  std::snprintf(first, sizeof first, "%.1f", endsInS);
  throw V::SkillBusy(errorInfo(
      V::PAIRS_LEASED,
      "busy: " + std::to_string(leases.held) + " pairs held by " + std::to_string(leases.held) + " cycles of " +
          std::to_string(leases.holders) + (leases.holders == 1 ? " client" : " clients") +
          "; the first lease ends within " + first + " s (a ring of " + std::to_string(frames_->capacity()) +
          " pairs leases at most " + std::to_string(frames_->maxLeases()) + ": serve --frames)",
      "leaseMs", std::to_string(frames_->maxLeases()) + " leased pairs"));
}

void AcquireStereoServant::leaseTo(std::uint64_t handle, std::chrono::milliseconds length) {
  // The caller's address, not only its host: two clients of one host are
  // two holders in the busy answer.
  const std::string holder = callerHost() + " " + callerAddress();
  const auto outcome = frames_->lease(handle, length, holder);
  if (outcome != FrameStore::Ring::LeaseOutcome::Leased)  // only this thread leases, after the check
    throw RuntimeFailure("frame " + std::to_string(handle) + " could not be leased: " +
                         (outcome == FrameStore::Ring::LeaseOutcome::NotHeld ? "it left the ring first"
                                                                             : "every pair is leased"));
}

CORBA::Boolean AcquireStereoServant::release(const V::FrameRef& frame) {
  return core_.run(0, [&]() -> CORBA::Boolean {
    if (frames_->id() != frame.store.in()) return false;
    const std::string host = callerHost() + " ";
    return frames_->release(frame.id, [&](const std::string& holder) { return holder.rfind(host, 0) == 0; });
  });
}

V::FrameInfo* AcquireStereoServant::latest() {
  return core_.run(SkillCore::kNotFound, [&] {
    // The newest may leave between the two looks: then the one after it is newer still.
    for (;;) {
      const std::optional<std::uint64_t> newest = frames_->newest();
      if (!newest) throw V::NotFound(errorInfo(V::NOT_IN_SCENE, "AcquireStereo holds no pair yet: acquire one first"));
      if (const std::shared_ptr<const StereoFrame> pair = frames_->find(*newest)) return infoOf(*pair, *newest);
    }
  });
}

V::FrameInfo* AcquireStereoServant::infoOf(const StereoFrame& pair, std::uint64_t handle) const {
  auto* info = new V::FrameInfo(toFrameInfo(pair, geometry_, frames_->id(), handle, self_.in()));
  if (mount_) info->cameraMount = toIdl(*mount_);
  return info;
}

CORBA::Boolean AcquireStereoServant::_dispatch(omniCallHandle& handle) {
  const CallerScope caller(handle);  // who takes and releases a lease
  return POA_FRIEND::Vision::AcquireStereo::_dispatch(handle);
}

V::Image* AcquireStereoServant::pixels(const V::FrameRef& frame, V::ImageSide side, const V::Rect& region,
                                       V::PixelFormat format) {
  return core_.run(SkillCore::kInvalidArgument | SkillCore::kFrameGone, [&] {
    held(frame);  // another ring's handle is FrameGone, not "not held"
    const HeldPixels pixels = heldRegion(*frames_, frame.id, side, toRect(region), format);
    return new V::Image(toIdl(pixels.image));
  });
}

V::RawStereoFrame* AcquireStereoServant::rawPair(const V::FrameRef& frame) {
  return core_.run(SkillCore::kFrameGone | SkillCore::kNotFound, [&] {
    const std::shared_ptr<const RawStereo> raw = heldRaw(frame);
    return new V::RawStereoFrame(toIdl(*raw, 0, raw->bytes.rows));
  });
}

V::RawStereoFrame* AcquireStereoServant::rawRows(const V::FrameRef& frame, CORBA::ULong firstRow,
                                                 CORBA::ULong rowCount) {
  return core_.run(SkillCore::kFrameGone | SkillCore::kNotFound | SkillCore::kInvalidArgument, [&] {
    const std::shared_ptr<const RawStereo> raw = heldRaw(frame);
    const CORBA::ULong rows = static_cast<CORBA::ULong>(raw->bytes.rows);
    if (rowCount == 0 || firstRow >= rows)
      throw WireRefusal(V::OUTSIDE_IMAGE, "firstRow, rowCount", "rows 0.." + std::to_string(rows - 1), "raw rows from " + std::to_string(firstRow) + ", " + std::to_string(rowCount) +
                         " of them: expected at least one row of the frame's 0.." + std::to_string(rows - 1));
    return new V::RawStereoFrame(
        toIdl(*raw, static_cast<int>(firstRow), static_cast<int>(std::min(rowCount, rows - firstRow))));
  });
}

std::shared_ptr<const RawStereo> AcquireStereoServant::heldRaw(const V::FrameRef& frame) const {
  const std::shared_ptr<const StereoFrame> pair = held(frame);
  if (!pair->raw)
    throw V::NotFound(errorInfo(V::NO_RAW_FRAME, "frame " + std::to_string(frame.id) + " has no raw frame: " +
                                                     source_->description() + " gives decoded pairs only"));
  return pair->raw;  // kept while it is copied, should the pair leave the ring meanwhile
}

CORBA::Boolean AcquireStereoServant::awaitNewer(CORBA::ULongLong after, CORBA::ULong waitMs, V::FrameRef_out frame) {
  // Not through core_.run: a follower waits here most of the time, and the
  // skill is not BUSY for it.
  if (waitMs > kMaxAwaitMs)
    throw V::InvalidArgument(errorInfo(V::TOO_LARGE,
                                       "awaitNewer waits at most " + std::to_string(kMaxAwaitMs) + " ms, asked " +
                                           std::to_string(waitMs) + " ms",
                                       "waitMs", std::to_string(kMaxAwaitMs) + " ms"));
  struct Waiting {  // counted while held, whatever ends the wait
    std::atomic<int>& count;
    const bool held;
    explicit Waiting(std::atomic<int>& c) : count(c), held(++c <= kMaxWaiters) {}
    ~Waiting() { --count; }
  } waiting(waiting_);
  const std::chrono::milliseconds wait(waiting.held ? waitMs : 0);
  const std::optional<std::uint64_t> newer = frames_->newestAfter(after, wait);
  frame = new V::FrameRef(refTo(newer.value_or(0)));
  return newer.has_value();
}

V::FrameRef AcquireStereoServant::refTo(std::uint64_t handle) const {
  V::FrameRef ref;
  ref.store = frames_->id().c_str();
  ref.id = handle;
  ref.source = V::AcquireStereo::_duplicate(self_.in());
  return ref;
}

std::shared_ptr<const StereoFrame> AcquireStereoServant::held(const V::FrameRef& frame) const {
  if (frames_->id() != frame.store.in())
    throw FrameGone("frame " + std::to_string(frame.id) + " belongs to the ring '" + capped(frame.store.in(), kMaxFieldBytes) +
                    "', this AcquireStereo holds '" + frames_->id() + "' (restarted since?)");
  return frames_->get(frame.id);
}

char* AcquireStereoServant::sourceDescription() {
  return core_.run(0, [&] { return CORBA::string_dup(source_->description().c_str()); });
}

DefineROIServant::DefineROIServant(std::shared_ptr<ContainerLocator> containers, FrameAccess frames)
    : core_("DefineROI"), containers_(std::move(containers)), frames_(std::move(frames)) {}

V::ROI* DefineROIServant::fromContainer(const V::ImageInput& scene, const V::Geometry& camera, const char* container,
                                        const V::Points& lastSeen) {
  return core_.run(SkillCore::kInvalidArgument | SkillCore::kNotFound | SkillCore::kFrameGone, [&] {
    requireWholeLeftImage(scene);
    const HeldPixels image = frames_.resolve(scene, "scene");
    // A held pair's right image too: the container's pose from both.
    HeldPixels right;
    if (scene._d() == V::HELD_REGION) {
      V::HeldRegion other = scene.held();
      other.side = V::RIGHT;
      V::ImageInput input;
      input.held(other);
      right = frames_.resolve(input, "the scene's right image");
    }
    return new V::ROI(toIdl(containerRoiStep(*containers_, toName(container, "a container name"), image.image,
                                             toGeometry(camera), toCorners(lastSeen), right.image)));
  });
}

void DefineROIServant::forgetPose(const char* container) {
  core_.run(SkillCore::kInvalidArgument, [&] {
    containers_->forgetPose(toName(container, "a container name"));
    return 0;
  });
}

V::ROI* DefineROIServant::fromPixel(const V::ImageInput& scene, CORBA::Long x, CORBA::Long y) {
  return core_.run(SkillCore::kInvalidArgument | SkillCore::kNotFound | SkillCore::kFrameGone, [&] {
    requireWholeLeftImage(scene);
    const HeldPixels image = frames_.resolve(scene, "scene");
    const PixelRoi found = roiFromPixel(image.image, {x, y});
    auto* out = new V::ROI;
    out->box = toIdl(found.roi);
    out->source = V::FROM_PIXEL;
    out->container = "";
    out->corners.length(0);
    out->inliers = 0;
    out->confidence = 1.0;
    out->iterations = found.iterations;
    out->method = V::CLICK;
    out->modelPose = toIdl(std::optional<CameraMount>());
    return out;
  });
}

}  // namespace fv::corba
