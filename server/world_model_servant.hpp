#pragma once
// The World Model for remote readers (the HMI): thin, like the skills.
#include <mutex>
#include <string>

#include "idl/friend_vision.hh"
#include "worldmodel/world_model.hpp"

namespace fv::corba {

class WorldModelServant : public POA_FRIEND::Vision::WorldModel {
 public:
  /// Opens (or creates) the World Model file.
  explicit WorldModelServant(const std::string& path, const WorldModelOptions& options = {});
  ::FRIEND::Vision::StoredLook* storeLook(const ::FRIEND::Vision::Look& look) override;
  ::FRIEND::Vision::StoredObjects* latestInContainer(const char* container, const char* colour,
                                                     CORBA::Long limit) override;
  ::FRIEND::Vision::StoredObjects* latestOfClass(const char* objectClass, CORBA::Long limit) override;

 private:
  std::mutex mutex_;  ///< one SQLite connection, calls from several ORB threads
  fv::WorldModel world_;
};

/// One stored object as the IDL carries it.
::FRIEND::Vision::StoredObject toIdl(const ObjectSighting& sighting);

}  // namespace fv::corba
