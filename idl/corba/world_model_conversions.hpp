#pragma once
// IDL <-> the World Model's records.
#include "idl/friend_vision.hh"
#include "worldmodel/records.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

/// One stored object as the IDL carries it.
V::StoredObject toIdl(const ObjectSighting& sighting);

}  // namespace fv::corba
