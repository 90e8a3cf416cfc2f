#include "client/skill_client/skill_directory.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>

#include "idl/corba/interface_version.hpp"
#include "idl/corba/orb_runtime.hpp"
#include "idl/friend_vision.hh"
#include "worldmodel/storage_failure.hpp"

namespace fv {

namespace V = ::FRIEND::Vision;

SkillDirectory::SkillDirectory(CORBA::ORB_ptr orb, std::string root)
    : orb_(CORBA::ORB::_duplicate(orb)), root_(std::move(root)) {}

CORBA::Object_ptr SkillDirectory::resolve(const std::string& skill, const char* repoId, int timeoutMs) {
  auto found = cache_.find(skill);
  if (found == cache_.end()) {
    const auto path = skill == "WorldModel" ? corba::worldModelPath(root_) : corba::skillPath(root_, skill);
    CORBA::Object_var object;
    try {
      object = corba::resolvePath(orb_, path);
    } catch (const NotFound& e) {
      // Not bound (yet, or any more): a server may be (re)starting.
      throw ConnectionFault(e.what());
    } catch (const RuntimeFailure& e) {
      throw ConnectionFault(e.what());
    }
    // A server that stops answering must not hold the first contact longer
    // than the call it is for.
    omniORB::setClientCallTimeout(object, static_cast<CORBA::ULong>(timeoutMs));
    translate([&] {
      corba::requireInterfaceVersion(object, repoId, corba::joinPath(path));
      return 0;
    });
    found = cache_.emplace(skill, object._retn()).first;
  }
  return CORBA::Object::_duplicate(found->second);
}

namespace {

/// The ErrorInfo every exception of the IDL carries; null for another.
const V::ErrorInfo* errorInfoOf(const CORBA::UserException& e) {
  if (const auto* x = V::InvalidArgument::_downcast(&e)) return &x->info;
  if (const auto* x = V::FrameGone::_downcast(&e)) return &x->info;
  if (const auto* x = V::StoreFailed::_downcast(&e)) return &x->info;
  if (const auto* x = V::NotFound::_downcast(&e)) return &x->info;
  if (const auto* x = V::CameraFailure::_downcast(&e)) return &x->info;
  if (const auto* x = V::NotAllowed::_downcast(&e)) return &x->info;
  if (const auto* x = V::SkillBusy::_downcast(&e)) return &x->info;
  return nullptr;
}

}  // namespace

void SkillDirectory::rethrowUserException(const CORBA::UserException& e) {
  const V::ErrorInfo* info = errorInfoOf(e);
  if (!info) throw RuntimeFailure(std::string("the skill raised ") + e._name());
  const std::string reason = info->reason.in();
  switch (info->code) {
    case V::FRAME_NOT_HELD:
    case V::HOLDER_UNREACHABLE:
      throw FrameLost("frame gone: " + reason);
    case V::STORE_FAILED:
      throw StorageFailure("the World Model: " + reason);
    case V::NOT_IN_SCENE:
    case V::NO_RAW_FRAME:
      throw NotFound(reason);
    case V::CAMERA_FAILED:
      throw SkillFailure("CameraFailure", "camera: " + reason);
    case V::SKILL_BUSY:
      throw SkillFailure("SkillBusy", "busy: " + reason);
    case V::ROLE_MISSING:
      // A certificate without the role: the configuration's fault, not a fault to retry.
      throw InvalidInput("not allowed: " + reason);
    default:
      // The caller's input (every other code): what it sent is wrong.
      throw InvalidInput(reason);
  }
}

}  // namespace fv
