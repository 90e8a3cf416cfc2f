#pragma once
// IDL <-> the World Model's records.
#include "idl/friend_vision.hh"
#include "skills/reconstruction/class_model.hpp"
#include "worldmodel/records.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

/// One stored object as the IDL carries it.
V::StoredObject toIdl(const ObjectSighting& sighting);

/// A class model as the IDL carries it: its sizes in the shape's order of
/// dimensions.
V::ClassModel toIdl(const ClassModel& model);

}  // namespace fv::corba
