#include "client/skill_client/skill_directory.hpp"

#include "idl/corba/object_endpoints.hpp"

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
    : orb_(CORBA::ORB::_duplicate(orb)), root_(std::move(root)) {
  healing_.within(kHealWithin);
}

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
    // Before any call: an impostor bound under the name is never spoken to.
    if (const std::string refusal = allowed_.refusalOf(corba::endpointsOf(object), corba::joinPath(path));
        !refusal.empty())
      throw ConnectionFault(refusal);
    // A server that stops answering must not hold the first contact longer
    // than the call it is for.
    omniORB::setClientCallTimeout(object, static_cast<CORBA::ULong>(timeoutMs));
    translate(skill, timeoutMs, [&] {
      corba::requireInterfaceVersion(object, repoId, corba::joinPath(path));
      return 0;
    });
    found = cache_.emplace(skill, object._retn()).first;
  }
  return CORBA::Object::_duplicate(found->second);
}

// The C++ type follows the IDL exception's type, as each operation's
// raises clause promises it; the code in its ErrorInfo says more within
// that type (docs/idl.md, Error codes) and never moves a fault to another
// type: a peer cannot make an InvalidArgument a retryable failure by its code.
void SkillDirectory::rethrowUserException(const CORBA::UserException& e) {
  if (const auto* x = V::InvalidArgument::_downcast(&e)) throw InvalidInput(x->info.reason.in());
  if (const auto* x = V::FrameGone::_downcast(&e)) throw FrameLost(std::string("frame gone: ") + x->info.reason.in());
  if (const auto* x = V::StoreFailed::_downcast(&e))
    throw StorageFailure(std::string("the World Model: ") + x->info.reason.in());
  if (const auto* x = V::NotFound::_downcast(&e)) throw NotFound(x->info.reason.in());
  if (const auto* x = V::CameraFailure::_downcast(&e))
    throw SkillFailure("CameraFailure", std::string("camera: ") + x->info.reason.in());
  // A certificate without the role: the configuration's fault, not a fault to retry.
  if (const auto* x = V::NotAllowed::_downcast(&e)) throw InvalidInput(std::string("not allowed: ") + x->info.reason.in());
  if (const auto* x = V::SkillBusy::_downcast(&e)) {
    const std::string reason = std::string("busy: ") + x->info.reason.in();
    if (x->info.code == V::PAIRS_LEASED) throw PairsLeased(reason);
    throw SkillFailure("SkillBusy", reason);
  }
  throw RuntimeFailure(std::string("the skill raised ") + e._name());
}

}  // namespace fv
