#include "server/world_model_servant.hpp"

#include <iostream>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "base/rect_text.hpp"
#include "client/scene/scene_from_looks.hpp"
#include "idl/corba/idl_conversions.hpp"
#include "idl/corba/wire_error.hpp"
#include "server/caller_identity.hpp"
#include "skills/roi/container_catalogue.hpp"
#include "worldmodel/from_skills.hpp"
#include "worldmodel/storage_failure.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

namespace {

/// Runs `work`, its failures mapped for the peer: InvalidInput to
/// InvalidArgument with the reason, anything else logged here and
/// NO_MEMORY or INTERNAL there. IDL exceptions `work` raises pass through.
template <class Work>
auto guarded(Work&& work) -> decltype(work()) {
  try {
    return work();
  } catch (const SegmentationGone& e) {  // the look's held segmentation: a new cycle helps
    throw V::FrameGone(errorInfo(V::SEGMENTATION_NOT_HELD, e.what(), "the look's segmentation"));
  } catch (const InvalidInput& e) {
    throw V::InvalidArgument(invalidInputInfo(e));
  } catch (const std::bad_alloc&) {
    std::cerr << "WorldModel: out of memory\n";
    throw CORBA::NO_MEMORY(0, CORBA::COMPLETED_NO);
  } catch (const std::exception& e) {
    std::cerr << "WorldModel: " << e.what() << "\n";
    throw CORBA::INTERNAL(0, CORBA::COMPLETED_NO);
  }
}

/// Runs a query and puts what it found on the wire.
template <class Query>
V::StoredObjects* answer(Query&& query) {
  return guarded([&] {
    std::vector<ObjectSighting> found = query();
    auto* out = new V::StoredObjects;
    out->length(static_cast<CORBA::ULong>(found.size()));
    for (std::size_t k = 0; k < found.size(); ++k) (*out)[k] = toIdl(found[k]);
    return out;
  });
}

RoiRecord toRoiRecord(const V::ROI& roi) {
  if (roi.source == V::FROM_CONTAINER) return toRecord(toContainerRoi(roi), 0);
  RoiRecord record;
  record.source = toRoiSource(roi.source);
  record.container = toName(roi.container.in(), "the look's container");
  record.rect = toPixelRect(toRect(roi.box));
  return record;
}

FrameRecord toFrameRecord(const V::Look& look) {
  if (look.width > wireLimits().maxImageSide || look.height > wireLimits().maxImageSide)
    throw WireRefusal(V::TOO_LARGE, "the look's frame", std::to_string(wireLimits().maxImageSide) + " a side", "the look's frame is " + std::to_string(look.width) + "x" + std::to_string(look.height) +
                       ", larger than the limit of " + std::to_string(wireLimits().maxImageSide) + " a side");
  FrameRecord frame;
  frame.stamp = toSeconds(toTimePoint(look.stamp));
  frame.source = toName(look.source.in(), "the look's source");
  frame.calibrationId = toName(look.calibrationId.in(), "the look's calibration id");
  frame.width = static_cast<int>(look.width);
  frame.height = static_cast<int>(look.height);
  // An all-zero mount is a writer that knows none (a client of before
  // the mount, a camera never calibrated).
  if (const auto mount = toOptionalMount(look.cameraMount, "the look's camera mount")) frame.mount = toRecord(*mount);
  return frame;
}

/// Per object findings of the look; a list longer than the objects is an
/// error of the caller's (which object would it belong to?).
ObjectFindings findingsOf(const V::Look& look, const Segmentation& seg, const std::string& container) {
  const std::size_t objects = seg.objects.size();
  if (look.features.length() > objects || look.classes.length() > objects)
    throw WireRefusal(V::INCONSISTENT, "the look's features and classes", "", "the look has " + std::to_string(objects) + " objects but " +
                       std::to_string(look.features.length()) + " features and " +
                       std::to_string(look.classes.length()) + " classes");
  ObjectFindings findings;
  for (CORBA::ULong k = 0; k < look.features.length(); ++k) findings.features.push_back(toFeatures(look.features[k]));
  for (CORBA::ULong k = 0; k < look.classes.length(); ++k)
    findings.classes.push_back(toName(look.classes[k].in(), "an object class"));
  findings.container = container;
  findings.shapes = toObjectShapes(look.shapes, objects);
  return findings;
}

/// The look as the World Model stores it. Its segmentation is read where
/// it is held (in memory when this process segmented it), without masks:
/// the World Model keeps none.
LookRecord toLookRecord(const V::Look& look, const SegmentationAccess& segmentations) {
  const FrameRecord frame = toFrameRecord(look);
  const RoiRecord roi = toRoiRecord(look.region);
  const std::shared_ptr<const Segmentation> seg =
      segmentations.resolve(look.segmented, WithMasks::No, "the look's segmentation");
  if (seg->roi != toCvRect(roi.rect))
    throw WireRefusal(V::INCONSISTENT, "the look's segmentation", "", "the segmentation's ROI " + toString(seg->roi) + " is not the look's ROI " +
                       toString(toCvRect(roi.rect)));
  return lookRecordOf(frame, roi, *seg, findingsOf(look, *seg, roi.container), toName(look.key.in(), "the look's key"));
}

V::StoredLook* toIdl(const StoredLook& stored) {
  auto* out = new V::StoredLook;
  out->frame = stored.frame;
  out->roi = stored.roi;
  out->segmentation = stored.segmentation.segmentation;
  out->objects.length(static_cast<CORBA::ULong>(stored.segmentation.objects.size()));
  for (std::size_t k = 0; k < stored.segmentation.objects.size(); ++k) out->objects[k] = stored.segmentation.objects[k];
  return out;
}

void requireLimit(CORBA::Long limit) {
  if (limit < 1 || limit > 1000) throw WireRefusal(V::BAD_VALUE, "limit", "1..1000", "limit must be in [1,1000], got " + std::to_string(limit));
}

}  // namespace


WorldModelServant::WorldModelServant(const std::string& path, const WorldModelOptions& options, WritePolicy writers,
                                     SegmentationAccess segmentations)
    : writers_(std::move(writers)), segmentations_(std::move(segmentations)), world_(path, options) {}

CORBA::Boolean WorldModelServant::_dispatch(omniCallHandle& handle) {
  const CallerScope caller(handle);
  return POA_FRIEND::Vision::WorldModel::_dispatch(handle);
}

V::StoredLook* WorldModelServant::storeLook(const V::Look& look) {
  // Checked first: a refused look is neither checked nor stored, and the
  // caller is told which role it lacks, not what is wrong with its look.
  if (!writers_.role.empty()) {
    if (const std::string why = refusalOf("storeLook", writers_.role); !why.empty()) {
      std::cerr << "WorldModel: refused: " << why << "\n";
      throw V::NotAllowed(errorInfo(V::ROLE_MISSING, why, "the caller's certificate", "OU=" + writers_.role));
    }
  } else if (!writers_.remoteWriters && !callerOnThisHost()) {
    const std::string why = "storeLook on plain TCP is for this host's own clients; the caller is at " +
                            callerAddress() +
                            " (serve --remote-writers lets any host that reaches the port store, or serve with "
                            "--tls-ca and give writers a certificate with OU=" + std::string(kWorldModelWriter) + ")";
    std::cerr << "WorldModel: refused: " << why << "\n";
    throw V::NotAllowed(errorInfo(V::ROLE_MISSING, why, "the caller's host", "this host"));
  }
  return guarded([&] {
    const LookRecord record = toLookRecord(look, segmentations_);
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      return toIdl(world_.storeLook(record));
    } catch (const StorageFailure& e) {  // the file's fault, not the look's: the peer may retry later
      std::cerr << "WorldModel: " << e.what() << "\n";
      throw V::StoreFailed(errorInfo(V::STORE_FAILED, e.what()));
    }
  });
}

V::StoredObjects* WorldModelServant::latestInContainer(const char* container, const char* colour, CORBA::Long limit) {
  return answer([&] {
    requireLimit(limit);
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<ObjectSighting> found;
    const std::string wanted = toName(colour, "a colour name");
    for (ObjectSighting& s : world_.latestObjectsIn(toName(container, "a container name")))
      if ((wanted.empty() || s.object.colour == wanted) && static_cast<CORBA::Long>(found.size()) < limit)
        found.push_back(std::move(s));
    return found;
  });
}

V::StoredObjects* WorldModelServant::latestOfClass(const char* objectClass, CORBA::Long limit) {
  return answer([&] {
    requireLimit(limit);
    std::lock_guard<std::mutex> lock(mutex_);
    return world_.objectsOfClass(toName(objectClass, "an object class"), limit);
  });
}

V::ClassModel* WorldModelServant::describeClass(const char* objectClass) {
  return guarded([&] {
    const std::string name = toName(objectClass, "an object class");
    std::lock_guard<std::mutex> lock(mutex_);
    return new V::ClassModel(toIdl(world_.classModel(name)));
  });
}

V::ClassModelList* WorldModelServant::listClasses() {
  return guarded([&] {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::vector<ClassModel>& models = world_.classModels();
    auto* out = new V::ClassModelList;
    out->length(static_cast<CORBA::ULong>(models.size()));
    for (std::size_t k = 0; k < models.size(); ++k) (*out)[k] = toIdl(models[k]);
    return out;
  });
}

V::PlanningScene* WorldModelServant::scene(const V::Strings& containers) {
  return guarded([&] {
    if (containers.length() > kMaxSceneContainers)
      throw WireRefusal(V::TOO_LARGE, "containers", std::to_string(kMaxSceneContainers),
                        "a scene of " + std::to_string(containers.length()) + " containers asked, at most " +
                            std::to_string(kMaxSceneContainers));
    std::vector<std::string> names;
    for (CORBA::ULong k = 0; k < containers.length(); ++k) names.push_back(toName(containers[k].in(), "a container name"));
    std::lock_guard<std::mutex> lock(mutex_);
    // The catalogue is data beside the program: read at the first scene.
    if (!catalogue_) catalogue_ = loadCatalogue(catalogueDir());
    const planning::Scene scene =
        planning::sceneOf(planning::latestLooks(world_, *catalogue_, names), *catalogue_, world_.classModels());
    return new V::PlanningScene(toIdl(scene));
  });
}

}  // namespace fv::corba
