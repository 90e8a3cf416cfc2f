#include "client/sequencer/skill_directory.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>

#include "idl/corba/orb_runtime.hpp"
#include "idl/friend_vision.hh"
#include "worldmodel/storage_failure.hpp"

namespace fv {

namespace V = ::FRIEND::Vision;

SkillDirectory::SkillDirectory(CORBA::ORB_ptr orb, std::string root)
    : orb_(CORBA::ORB::_duplicate(orb)), root_(std::move(root)) {}

CORBA::Object_ptr SkillDirectory::resolve(const std::string& skill) {
  auto found = cache_.find(skill);
  if (found == cache_.end()) {
    const auto path = skill == "WorldModel" ? corba::worldModelPath(root_) : corba::skillPath(root_, skill);
    try {
      found = cache_.emplace(skill, corba::resolvePath(orb_, path)).first;
    } catch (const NotFound& e) {
      // Not bound (yet, or any more): a server may be (re)starting.
      throw ConnectionFault(e.what());
    } catch (const RuntimeFailure& e) {
      throw ConnectionFault(e.what());
    }
  }
  return CORBA::Object::_duplicate(found->second);
}

void SkillDirectory::rethrowUserException(const CORBA::UserException& e) {
  if (const auto* x = V::InvalidArgument::_downcast(&e)) throw InvalidInput(x->reason.in());
  if (const auto* x = V::FrameGone::_downcast(&e)) throw FrameLost(std::string("frame gone: ") + x->reason.in());
  if (const auto* x = V::StoreFailed::_downcast(&e)) throw StorageFailure(std::string("the World Model: ") + x->reason.in());
  if (const auto* x = V::NotFound::_downcast(&e)) throw NotFound(x->reason.in());
  if (const auto* x = V::CameraFailure::_downcast(&e))
    throw SkillFailure("CameraFailure", std::string("camera: ") + x->reason.in());
  // A certificate without the role: the configuration's fault, not a fault to retry.
  if (const auto* x = V::NotAllowed::_downcast(&e)) throw InvalidInput(std::string("not allowed: ") + x->reason.in());
  if (const auto* x = V::SkillBusy::_downcast(&e)) throw SkillFailure("SkillBusy", std::string("busy: ") + x->reason.in());
  throw RuntimeFailure(std::string("the skill raised ") + e._name());
}

}  // namespace fv
