#pragma once
// IDL <-> object features (2D and metric).
#include "idl/friend_vision.hh"
#include "skills/features/object_features.hpp"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

V::ObjectFeatures toIdl(const ObjectFeatures& f);
ObjectFeatures toFeatures(const V::ObjectFeatures& f);

}  // namespace fv::corba
