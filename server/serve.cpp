#include "server/serve.hpp"

#include <algorithm>
#include <memory>
#include <ostream>

#include "base/data_paths.hpp"
#include "base/errors.hpp"
#include "camera/sources/stereo_sources.hpp"
#include "server/caller_identity.hpp"
#include "server/skill_servants.hpp"
#include "server/world_model_servant.hpp"
#include "skills/cycle/vision_cycle.hpp"
#include "skills/roi/container_catalogue.hpp"

namespace fv {
namespace {

std::vector<std::string> chosenSkills(const std::vector<std::string>& asked, bool haveDb) {
  if (asked.empty()) {
    std::vector<std::string> all = servableSkills();
    if (!haveDb) all.pop_back();  // the WorldModel, last: it needs its file
    return all;
  }
  if (!haveDb && std::find(asked.begin(), asked.end(), "WorldModel") != asked.end())
    throw InvalidInput("the WorldModel needs its file: give --db FILE");
  for (const std::string& name : asked)
    if (std::find(servableSkills().begin(), servableSkills().end(), name) == servableSkills().end()) {
      std::string known;
      for (const std::string& k : servableSkills()) known += (known.empty() ? "" : ", ") + k;
      throw InvalidInput("unknown skill '" + name + "' (skills: " + known + ")");
    }
  return asked;
}

/// The servants of one process; the POA holds raw pointers, so they live
/// here until the ORB is destroyed.
struct Servants {
  std::vector<std::unique_ptr<PortableServer::ServantBase>> owned;
  template <class T, class... Args>
  T* make(Args&&... args) {
    auto servant = std::make_unique<T>(std::forward<Args>(args)...);
    T* raw = servant.get();
    owned.push_back(std::move(servant));
    return raw;
  }
};

bool needsSource(const std::vector<std::string>& skills) {
  return std::find(skills.begin(), skills.end(), "AcquireStereo") != skills.end();
}

/// What the skills of one process share: the configured source (for
/// AcquireStereo) and, when AcquireStereo is one of them, its ring of held
/// pairs; ClosedLoopSegment's ring of segmentations. The others read both
/// in memory (no copy).
struct ProcessParts {
  ConfiguredSource source;
  std::shared_ptr<FrameStore> frames;
  /// Pairs held elsewhere, fetched raw once for all of this process's skills.
  std::shared_ptr<corba::RemoteFrames> remote = std::make_shared<corba::RemoteFrames>();
  std::shared_ptr<SegmentationStore> segmentations = std::make_shared<SegmentationStore>();
  /// Segmentations held elsewhere, fetched once for this process.
  std::shared_ptr<corba::RemoteSegmentations> remoteSegmentations = std::make_shared<corba::RemoteSegmentations>();
  corba::FrameAccess access() const { return corba::FrameAccess(frames, remote); }
  corba::SegmentationAccess segmentationAccess() const {
    return corba::SegmentationAccess(segmentations, remoteSegmentations);
  }
};

PortableServer::Servant makeServant(const std::string& skill, const ServeRequest& request, ProcessParts& parts,
                                    Servants& servants) {
  // Each skill's first call is paid for here, before READY: the first cycle
  // after READY costs what a later one does (docs/results.md).
  if (skill == "ClosedLoopSegment" || skill == "ExtractFeatures") warmUpCycle();
  if (skill == "ClosedLoopSegment")
    return servants.make<corba::ClosedLoopSegmentServant>(parts.access(), parts.segmentations);
  if (skill == "ExtractFeatures")
    return servants.make<corba::ExtractFeaturesServant>(parts.access(), parts.segmentationAccess());
  if (skill == "Reconstruct")
    return servants.make<corba::ReconstructServant>(parts.access(), parts.segmentationAccess());
  if (skill == "WorldModel") {
    WorldModelOptions options;
    options.maxPages = request.dbMaxPages;
    options.retention = request.retention;
    // Over SSL anyone with a certificate of the CA may query; only a
    // writer's may change what the arm believes.
    corba::WritePolicy writers;
    writers.role = request.orb.tls.enabled() ? corba::kWorldModelWriter : "";
    writers.remoteWriters = request.remoteWriters;
    return servants.make<corba::WorldModelServant>(request.db, options, writers, parts.segmentationAccess());
  }
  // Every model of the catalogue is built here, before READY: a container
  // that cannot be served stops the start with its reason, and the first
  // find costs what a later one does.
  if (skill == "DefineROI") {
    auto containers = loadContainerLocator(request.catalogue.empty() ? catalogueDir() : request.catalogue);
    FindOptions searchLimits;
    searchLimits.maxSceneKeypoints = request.maxSceneKeypoints;
    containers->setSearchOptions(searchLimits);
    containers->warmUp();
    return servants.make<corba::DefineROIServant>(std::move(containers), parts.access());
  }
  // Opened before READY: a camera that is not there fails the start, and
  // the first acquire() does not pay for opening (or rendering) it.
  parts.source.source->open();
  std::optional<CameraMount> mount;
  if (!request.mount.empty()) mount = loadCameraMount(request.mount);
  return servants.make<corba::AcquireStereoServant>(std::move(parts.source.source), parts.source.geometry,
                                                    parts.frames, request.grabAhead, mount);
}

}  // namespace

const std::vector<std::string>& servableSkills() {
  static const std::vector<std::string> skills{"AcquireStereo", "DefineROI", "ClosedLoopSegment", "ExtractFeatures",
                                               "Reconstruct", "WorldModel"};
  return skills;
}

void runServe(const ServeRequest& request, std::ostream& out) {
  const std::vector<std::string> skills = chosenSkills(request.skills, !request.db.empty());
  corba::setWireLimits(request.limits);
  corba::OrbConfig orbConfig = request.orb;
  orbConfig.maxMessageBytes = corba::messageBytesFor(request.limits);
  corba::TerminationWatch watch("serve");  // SIGTERM stops it at any stage, the start included
  CORBA::ORB_var orb = corba::initOrb(orbConfig, "friend-vision-serve");
  ProcessParts parts;
  if (needsSource(skills)) {
    parts.source = makeStereoSource(request.source, request.calibration);
    parts.frames = std::make_shared<FrameStore>(request.frames);
  }
  Servants servants;
  std::string ready = "READY";
  {
    corba::Server server(orb, orbConfig);
    for (const std::string& skill : skills) {
      const auto path = skill == "WorldModel" ? corba::worldModelPath(request.orb.root)
                                              : corba::skillPath(request.orb.root, skill);
      PortableServer::Servant servant = makeServant(skill, request, parts, servants);
      CORBA::Object_var object = server.serve(servant, skill, path);
      // Every handle it answers names it, for consumers in other processes.
      if (auto* holder = dynamic_cast<corba::HoldsResults*>(servant)) holder->setSelf(object.in());
      ready += " " + corba::joinPath(path);
    }
    server.publish();
    out << ready << std::endl;
    watch.serving(orb);
    orb->run();
    server.stopRebinding();
  }
  parts.remote->stop();  // its follower calls out through the ORB
  orb->destroy();
}

}  // namespace fv
