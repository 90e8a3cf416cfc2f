#include "idl/corba/interface_version.hpp"

#include "idl/friend_vision.hh"

namespace fv::corba {

namespace V = ::FRIEND::Vision;

namespace {

/// "IDL:FRIEND/Vision/DefineROI:2.0" with another major version: ":1.0".
std::string withVersion(const std::string& repoId, unsigned major) {
  return repoId.substr(0, repoId.rfind(':') + 1) + std::to_string(major) + ".0";
}

}  // namespace

InterfaceVersionMismatch::InterfaceVersionMismatch(const std::string& name, unsigned peerVersion, unsigned ownVersion)
    : InvalidInput(name + " speaks interface version " + std::to_string(peerVersion) + ", this client speaks " +
                   std::to_string(ownVersion)),
      peerVersion_(peerVersion) {}

std::string repositoryIdOf(const std::string& skill) {
  if (skill == "AcquireStereo") return V::AcquireStereo::_PD_repoId;
  if (skill == "DefineROI") return V::DefineROI::_PD_repoId;
  if (skill == "ClosedLoopSegment") return V::ClosedLoopSegment::_PD_repoId;
  if (skill == "ExtractFeatures") return V::ExtractFeatures::_PD_repoId;
  if (skill == "WorldModel") return V::WorldModel::_PD_repoId;
  return "";
}

void requireInterfaceVersion(CORBA::Object_ptr object, const char* repoId, const std::string& name) {
  if (object->_is_a(repoId)) {
    V::Versioned_var versioned = V::Versioned::_narrow(object);
    const unsigned answered = versioned->interfaceVersion();
    if (answered != V::INTERFACE_VERSION) throw InterfaceVersionMismatch(name, answered, V::INTERFACE_VERSION);
    return;
  }
  // An older peer answers no attribute of ours: its repository id says
  // which version it speaks.
  for (unsigned older = V::INTERFACE_VERSION - 1; older >= 1; --older)
    if (object->_is_a(withVersion(repoId, older).c_str()))
      throw InterfaceVersionMismatch(name, older, V::INTERFACE_VERSION);
}

}  // namespace fv::corba
