#pragma once
// The failures a skill call ends with besides base/errors.hpp's, told apart
// by type so that the Sequencer can follow each to its event: a timeout, a
// typed run-time answer of a skill, a pair that is gone, a connection that
// is down. Every implementation of client/cycle/cycle_skills.hpp throws these.
#include <stdexcept>
#include <string>

#include "base/errors.hpp"

namespace fv {

/// The call did not answer within its timeout (the `timeout` event).
class OperationTimeout : public RuntimeFailure {
 public:
  using RuntimeFailure::RuntimeFailure;
};

/// A skill's typed answer that is a run-time failure, not bad input
/// (SkillBusy, CameraFailure, FrameGone, StoreFailed): `type()` names the
/// IDL exception, so that a caller can tell them apart (the load benchmark
/// counts each kind); the Sequencer treats them all as a failure event.
class SkillFailure : public RuntimeFailure {
 public:
  SkillFailure(std::string type, const std::string& what) : RuntimeFailure(what), type_(std::move(type)) {}
  const std::string& type() const { return type_; }

 private:
  std::string type_;
};

/// A held pair is gone (FrameGone): the AcquireStereo that held it was
/// restarted, or the pair left its ring. Only a new acquire helps.
class FrameLost : public SkillFailure {
 public:
  explicit FrameLost(const std::string& what) : SkillFailure("FrameGone", what) {}
};

/// Every pair AcquireStereo may lease is held by running cycles (SkillBusy
/// with PAIRS_LEASED): a lease ends when its cycle releases it, or once
/// the pair went unread for its length (a cycle that died).
class PairsLeased : public SkillFailure {
 public:
  explicit PairsLeased(const std::string& what) : SkillFailure("SkillBusy", what) {}
};

/// The skill cannot be reached (its server down, killed during the call or
/// restarted without its objects, its name not bound): healed by
/// re-resolving and retrying (client/cycle/healing.hpp). Not a
/// RuntimeFailure: it never reaches a caller as itself.
class ConnectionFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fv
