#pragma once
// The first contact with a peer: whether it speaks this client's interface
// version (docs/idl.md, Versions). Every repository id carries the version
// (IDL:FRIEND/Vision/DefineROI:2.0); a peer built from another IDL answers
// another id, and is refused here by name and version instead of failing
// later with MARSHAL, UNKNOWN or BAD_OPERATION on its first call.
#include <string>

#include <omniORB4/CORBA.h>

#include "base/errors.hpp"

namespace fv::corba {

/// A peer of another interface version: a deployment error (one host was
/// updated, another not), which no retry mends.
class InterfaceVersionMismatch : public InvalidInput {
 public:
  InterfaceVersionMismatch(const std::string& name, unsigned peerVersion, unsigned ownVersion);
  unsigned peerVersion() const { return peerVersion_; }

 private:
  unsigned peerVersion_;
};

/// The repository id of the skill (or "WorldModel") named `skill` in this
/// client's IDL; "" for a name the IDL has no interface of.
std::string repositoryIdOf(const std::string& skill);

/// Checks that `object`, bound as `name` (e.g. "FRIEND/Vision/DefineROI"),
/// is a `repoId` of this client's version: InterfaceVersionMismatch for a
/// peer of an older id or one that answers another interfaceVersion. A peer
/// that is no kind of `repoId` passes: narrowing it gives nil, which the
/// caller reports. CORBA system exceptions of the remote questions pass.
void requireInterfaceVersion(CORBA::Object_ptr object, const char* repoId, const std::string& name);

}  // namespace fv::corba
