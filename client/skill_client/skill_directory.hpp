#pragma once
// How the Sequencer reaches the skills: by name through the naming service,
// with a timeout on every call, and recovery from the faults a distributed
// robot sees (docs/architecture.md, The Sequencer): a server down (TRANSIENT), killed
// during a call (COMM_FAILURE) or restarted without its objects
// (OBJECT_NOT_EXIST), or the naming service itself down -> re-resolve the
// name, back off, retry within the budget: a number of attempts and a time
// to heal in (healWithin), whichever lasts longer. Every skill operation is
// idempotent, so a retry is safe; a World Model store carries its
// idempotency key (docs/idl.md).
#include <chrono>
#include <functional>
#include <iostream>
#include <map>
#include <stdexcept>
#include <thread>
#include <algorithm>
#include <string>

#include <omniORB4/CORBA.h>

#include "base/errors.hpp"
#include "client/cycle/healing.hpp"
#include "client/cycle/skill_errors.hpp"
#include "client/skill_client/server_allow_list.hpp"
#include "client/skill_client/skills_address.hpp"
#include "idl/corba/orb_runtime.hpp"

namespace fv {

/// A CORBA system exception that is neither a timeout nor a connection
/// fault (INTERNAL, NO_MEMORY, BAD_PARAM, MARSHAL, ...): no typed answer.
class SystemFailure : public RuntimeFailure {
 public:
  explicit SystemFailure(std::string name)
      : RuntimeFailure("the skill failed: " + name), name_(std::move(name)) {}
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

class SkillDirectory {
 public:
  /// Heals within kHealWithin.
  SkillDirectory(CORBA::ORB_ptr orb, std::string root);

  /// Connection faults are retried for at least `window` after a call's
  /// first one (besides its attempts). Zero: attempts only (doctor, which
  /// reports rather than waits; the load benchmark, where no retry may
  /// hide an error).
  void healWithin(std::chrono::milliseconds window) { healing_.within(window); }
  /// Only servers of `allowed` are called: a name bound to another's
  /// object is refused before any call (and retried as a fault, since a
  /// genuine server binds its name again every 2 s), saying where it was.
  void allowOnly(ServerAllowList allowed) { allowed_ = std::move(allowed); }
  /// Who hears of a retry when a call names no one (`onRetry` empty): a
  /// command's standard error, so that a user sees why it waits.
  void tellRetriesTo(std::function<void(const std::string&)> notice) { notice_ = std::move(notice); }

  /// Runs `call` on the skill's object (narrowed to T) with `timeoutMs`.
  /// Connection faults: re-resolve and retry, `attempts` times and for
  /// healWithin, with a growing pause (up to 1 s), then RuntimeFailure.
  /// A peer of another interface version: corba::InterfaceVersionMismatch
  /// (an InvalidInput). FrameGone: FrameLost. TIMEOUT: OperationTimeout. The
  /// skill's own exceptions become InvalidInput (InvalidArgument), NotFound,
  /// SkillFailure (CameraFailure, SkillBusy, FrameGone, StoreFailed), with
  /// their reasons; other system exceptions SystemFailure.
  /// `onRetry` is told of each retry, for the event log.
  template <class T, class Call>
  auto call(const std::string& skill, int timeoutMs, int attempts, Call&& call,
            const std::function<void(const std::string&)>& onRetry = {}) -> decltype(call(typename T::_ptr_type())) {
    return healing_.run(
        skill, attempts,
        [&] {
          typename T::_var_type object = T::_narrow(resolve(skill, T::_PD_repoId, timeoutMs));
          if (CORBA::is_nil(object)) throw RuntimeFailure(skill + " is bound, but is not a " + skill);
          omniORB::setClientCallTimeout(object, static_cast<CORBA::ULong>(timeoutMs));
          return translate(skill, timeoutMs, [&] { return call(object.in()); });
        },
        onRetry ? onRetry : notice_, [&] { forget(skill); });
  }

 private:
  /// The cached reference of `skill`, else resolved by name and checked to
  /// speak this client's interface version of `repoId` (first contact,
  /// within `timeoutMs`: corba::InterfaceVersionMismatch for a peer of
  /// another version).
  CORBA::Object_ptr resolve(const std::string& skill, const char* repoId, int timeoutMs);
  void forget(const std::string& skill) { cache_.erase(skill); }
  /// Runs a remote call of `skill`, mapping CORBA exceptions as described
  /// above; a timeout names the skill and the bound it missed.
  template <class Work>
  static auto translate(const std::string& skill, int timeoutMs, Work&& work) -> decltype(work()) {
    try {
      return work();
    } catch (const CORBA::TIMEOUT&) {
      throw OperationTimeout(skill + " did not answer within " + std::to_string(timeoutMs) + " ms");
    } catch (const CORBA::TRANSIENT& e) {
      throw ConnectionFault(std::string("TRANSIENT (") + e.NP_minorString() + ")");
    } catch (const CORBA::COMM_FAILURE& e) {
      throw ConnectionFault("COMM_FAILURE");
    } catch (const CORBA::OBJECT_NOT_EXIST&) {
      throw ConnectionFault("OBJECT_NOT_EXIST");
    } catch (const CORBA::UserException& e) {
      rethrowUserException(e);
    } catch (const CORBA::SystemException& e) {
      throw SystemFailure(e._name());
    }
  }
  [[noreturn]] static void rethrowUserException(const CORBA::UserException& e);

  CORBA::ORB_var orb_;
  std::string root_;
  std::map<std::string, CORBA::Object_var> cache_;
  Healing healing_;
  std::function<void(const std::string&)> notice_;
  ServerAllowList allowed_;
};

/// The one policy of every client for `skills`: heals within `address`'s
/// window, calls only `allowed` servers, and tells each retry on standard
/// error as "PROGRAM: ...".
inline void followPolicy(SkillDirectory& skills, const SkillsAddress& address, const ServerAllowList& allowed,
                         const std::string& program) {
  skills.healWithin(address.healWithin);
  skills.allowOnly(allowed);
  skills.tellRetriesTo([program](const std::string& retry) { std::cerr << program << ": " << retry << std::endl; });
}

/// Runs `work(skills)` with an ORB of this process on `address`'s naming
/// service, its skills following the clients' policy (followPolicy),
/// destroying the ORB after, also when `work` throws.
template <class Work>
void withSkills(const SkillsAddress& address, const char* program, Work&& work) {
  corba::OrbConfig config;
  config.naming = address.naming;
  config.tls = address.tls;
  CORBA::ORB_var orb = corba::initOrb(config, program);
  try {
    SkillDirectory skills(orb, address.root);
    followPolicy(skills, address, ServerAllowList(address.allowedServers), program);
    work(skills);
  } catch (...) {
    orb->destroy();
    throw;
  }
  orb->destroy();
}

}  // namespace fv
