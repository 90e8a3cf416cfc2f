#include "server/skill_servants.hpp"

#include <iostream>

#include <opencv2/core.hpp>

#include "camera/errors.hpp"
#include "server/idl_conversions.hpp"
#include "skills/errors.hpp"
#include "skills/roi.hpp"
#include "skills/vision_cycle.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

const char* skillVersion() { return "friend-vision 0.1.0"; }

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
  } catch (...) {
    return true;
  }
}

void SkillCore::rethrowAsIdl(unsigned raises) {
  auto reason = [](const std::exception& e) { return CORBA::string_dup(e.what()); };
  try {
    throw;
  } catch (const CORBA::UserException&) {
    throw;  // already an IDL exception
  } catch (const CORBA::SystemException&) {
    throw;
  } catch (const fv::InvalidInput& e) {
    if (raises & kInvalidArgument) throw V::InvalidArgument(reason(e));
    std::cerr << name_ << ": invalid input where none was expected: " << e.what() << "\n";
    throw CORBA::BAD_PARAM(0, CORBA::COMPLETED_NO);
  } catch (const fv::NotFound& e) {
    if (raises & kNotFound) throw V::NotFound(reason(e));
    if (raises & kCameraFailure) throw V::CameraFailure(reason(e));
    std::cerr << name_ << ": " << e.what() << "\n";
    throw CORBA::INTERNAL(0, CORBA::COMPLETED_YES);
  } catch (const fv::CameraFailure& e) {
    if (raises & kCameraFailure) throw V::CameraFailure(reason(e));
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

V::Segmentation* ClosedLoopSegmentServant::segment(const V::Image& crop, const V::Rect& region,
                                                   const V::SegmentRequest& request) {
  return core_.run(SkillCore::kInvalidArgument, [&] {
    const cv::Mat image = toMat(crop, "ROI crop");
    const cv::Rect roi = toRect(region);
    if (image.cols != roi.width || image.rows != roi.height)
      throw InvalidInput("ROI crop is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                         " but the ROI says " + std::to_string(roi.width) + "x" + std::to_string(roi.height));
    SegmentationOptions options;
    options.mode = toMode(request.mode);
    options.width = request.width;
    if (request.seeded) options.seed = toInterval(request.seed);
    return new V::Segmentation(toIdl(segmentStep(image, roi.tl(), options)));
  });
}

V::FeatureList* ExtractFeaturesServant::extract(const V::Segmentation& segmented, const V::Image& rightBand,
                                                const V::Rect& band, const V::Geometry& stereo) {
  return core_.run(SkillCore::kInvalidArgument, [&] {
    const Segmentation seg = toSegmentation(segmented);
    const cv::Mat right = toMat(rightBand, "right image band");
    const std::vector<ObjectFeatures> features = featuresStep(seg, right, toRect(band), toGeometry(stereo));
    auto* out = new V::FeatureList;
    out->length(static_cast<CORBA::ULong>(features.size()));
    for (std::size_t k = 0; k < features.size(); ++k) (*out)[k] = toIdl(features[k]);
    return out;
  });
}

AcquireStereoServant::AcquireStereoServant(std::unique_ptr<StereoSource> source, RectifiedGeometry geometry)
    : core_("AcquireStereo"), source_(std::move(source)), geometry_(geometry) {}

AcquireStereoServant::~AcquireStereoServant() { source_->close(); }

V::StereoFrame* AcquireStereoServant::acquire() {
  return core_.run(SkillCore::kCameraFailure | SkillCore::kBusy, [&] {
    std::unique_lock<std::mutex> lock(grabbing_, std::try_to_lock);
    if (!lock.owns_lock()) throw V::SkillBusy("AcquireStereo is grabbing a pair for another caller");
    if (!source_->isOpen()) source_->open();
    return new V::StereoFrame(toIdl(source_->grab(), geometry_));
  });
}

char* AcquireStereoServant::sourceDescription() {
  return core_.run(0, [&] { return CORBA::string_dup(source_->description().c_str()); });
}

DefineROIServant::DefineROIServant(std::shared_ptr<ContainerLocator> containers)
    : core_("DefineROI"), containers_(std::move(containers)) {}

V::ROI* DefineROIServant::fromContainer(const V::Image& scene, const V::Geometry& camera, const char* container,
                                        const V::Points& lastSeen) {
  return core_.run(SkillCore::kInvalidArgument | SkillCore::kNotFound, [&] {
    const cv::Mat image = toMat(scene, "scene");
    return new V::ROI(
        toIdl(containerRoiStep(*containers_, container, image, toGeometry(camera), toCorners(lastSeen))));
  });
}

void DefineROIServant::forgetPose(const char* container) {
  core_.run(SkillCore::kInvalidArgument, [&] {
    containers_->forgetPose(container);
    return 0;
  });
}

V::ROI* DefineROIServant::fromPixel(const V::Image& scene, CORBA::Long x, CORBA::Long y) {
  return core_.run(SkillCore::kInvalidArgument | SkillCore::kNotFound, [&] {
    const cv::Mat image = toMat(scene, "scene");
    const PixelRoi found = roiFromPixel(image, {x, y});
    auto* out = new V::ROI;
    out->box = toIdl(found.roi);
    out->source = V::FROM_PIXEL;
    out->container = "";
    out->corners.length(0);
    out->inliers = 0;
    out->confidence = 1.0;
    out->iterations = found.iterations;
    out->method = "click";
    return out;
  });
}

}  // namespace fv::corba
