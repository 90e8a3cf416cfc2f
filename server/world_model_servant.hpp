#pragma once
// The World Model for remote readers (the HMI) and writers: thin, like the
// skills. Over SSL a store needs a writer's certificate (docs/operations.md,
// Who may call): storeLook changes what the arm believes, a query does not.
#include <mutex>
#include <optional>
#include <vector>
#include <string>

#include "idl/friend_vision.hh"
#include "server/segmentation_access.hpp"
#include "skills/roi/container.hpp"
#include "worldmodel/world_model.hpp"

namespace fv::corba {

/// Who may storeLook. Over SSL: a caller whose certificate carries
/// OU=`role`. On plain TCP (`role` empty) nobody can be told from anybody,
/// so by default only this host's own clients (in process, a Unix socket,
/// loopback) may; `remoteWriters` lets every host that reaches the port.
struct WritePolicy {
  std::string role;
  bool remoteWriters = false;
};

class WorldModelServant : public POA_FRIEND::Vision::WorldModel {
 public:
  /// Opens (or creates) the World Model file. `writers`: who may
  /// storeLook (NotAllowed otherwise). `segmentations`: where a look's held
  /// segmentation is read (in memory from this process's ClosedLoopSegment,
  /// else fetched from its holder).
  explicit WorldModelServant(const std::string& path, const WorldModelOptions& options = {},
                             WritePolicy writers = {}, SegmentationAccess segmentations = SegmentationAccess());
  /// Remembers who calls, for the role check, then dispatches as generated.
  CORBA::Boolean _dispatch(omniCallHandle& handle) override;
  CORBA::UShort interfaceVersion() override { return ::FRIEND::Vision::INTERFACE_VERSION; }
  ::FRIEND::Vision::StoredLook* storeLook(const ::FRIEND::Vision::Look& look) override;
  ::FRIEND::Vision::StoredObjects* latestInContainer(const char* container, const char* colour,
                                                     CORBA::Long limit) override;
  ::FRIEND::Vision::StoredObjects* latestOfClass(const char* objectClass, CORBA::Long limit) override;
  ::FRIEND::Vision::ClassModel* describeClass(const char* objectClass) override;
  ::FRIEND::Vision::ClassModelList* listClasses() override;
  /// The scene of each container's latest look (docs/scene.md).
  ::FRIEND::Vision::PlanningScene* scene(const ::FRIEND::Vision::Strings& containers) override;

 private:
  WritePolicy writers_;
  SegmentationAccess segmentations_;
  std::mutex mutex_;  ///< one SQLite connection, calls from several ORB threads
  fv::WorldModel world_;
  std::optional<std::vector<ContainerSpec>> catalogue_;  ///< read at the first scene (under mutex_)
};

}  // namespace fv::corba
