#pragma once
// Who calls a servant over SSL: the subject of the certificate the caller
// presented in the handshake (docs/operations.md, Who may call). A servant
// that checks roles remembers the caller in its _dispatch, which omniORB
// runs in the thread of the upcall, and its operations ask for a role.
#include <optional>
#include <string>
#include <vector>

#include <omniORB4/CORBA.h>

namespace fv::corba {

/// The OU a client certificate carries to store into the World Model
/// (scripts/make-certs sequencer=world-model-writer).
constexpr const char* kWorldModelWriter = "world-model-writer";

struct Caller {
  std::string subject;             ///< of its verified certificate: "CN=hmi,OU=world-model-reader,O=friend-vision"
  std::vector<std::string> units;  ///< the subject's OUs: the roles
};

/// Keeps the caller (and its address) of the call `handle` dispatches for
/// this thread while it lives, and the one before it after (a call in process dispatches
/// inside another's upcall). A call in process, or over a connection
/// without a verified certificate, has no caller.
class CallerScope {
 public:
  explicit CallerScope(omniCallHandle& handle);
  ~CallerScope();
  CallerScope(const CallerScope&) = delete;
  CallerScope& operator=(const CallerScope&) = delete;

 private:
  std::optional<Caller> outer_;
  std::string outerAddress_, outerOwnAddress_;
};

/// Why the current caller may not do `operation`, which needs `role`; ""
/// when it may.
std::string refusalOf(const std::string& operation, const std::string& role);

/// The current caller's address as omniORB names it ("giop:tcp:
/// 198.18.0.3:40112"); "" for a call in process.
std::string callerAddress();

/// The current caller's host: "this host" for a caller on this host (see
/// callerOnThisHost), else its address's host ("198.18.0.3"); what a lease
/// remembers of who took it.
std::string callerHost();

/// Whether the current caller runs on this host: a call in process, over
/// a Unix socket, from a loopback address, or from the very address of
/// this end of its connection.
bool callerOnThisHost();

}  // namespace fv::corba
