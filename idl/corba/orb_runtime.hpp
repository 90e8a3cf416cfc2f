#pragma once
// The ORB, the persistent POA and the naming service, set up as
// docs/architecture.md and docs/operations-hosts.md describe them (the
// endpoint, giopMaxMsgSize, the naming root): a fixed endpoint on 127.0.0.1 unless
// configured, giopMaxMsgSize raised to fit a 1024x768 stereo pair with room
// to spare, PERSISTENT + USER_ID object keys (so a client's reference
// survives a server restart on the same port), names bound with rebind
// under <root>/Vision/<Skill> and re-bound periodically, so a restarted
// naming service heals without restarting the skills.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <omniORB4/CORBA.h>

#include "idl/corba/tls_transport.hpp"

namespace fv::corba {

/// 32 MiB: a 1024x768 BGR pair is 4.7 MB.
constexpr unsigned long kMaxMessageBytes = 32ul * 1024 * 1024;

struct OrbConfig {
  std::string naming;    ///< corbaname::HOST:PORT of the naming service
  /// Where it listens and what its references advertise; empty: loopback
  /// on a free port, giop:tcp:127.0.0.1: or, with TLS, giop:ssl:127.0.0.1:
  /// (an empty port is any free one).
  std::string endpoint;
  TlsConfig tls;  ///< empty: plain TCP
  std::string root = "FRIEND";                   ///< first naming context
  unsigned long maxMessageBytes = kMaxMessageBytes;
  unsigned long callTimeoutMs = 0;  ///< client side; 0 waits forever
  /// Server threads: one per connection up to this many connections, then
  /// a pool of at most maxPoolThreads for all of them. A thread blocked on
  /// a connection that sent half a request holds its own, not another
  /// client's: 1024 leave a new client its thread beside hundreds of them
  /// (slowloris, issue 23), at about 40 KiB of memory each when used.
  unsigned maxConnectionThreads = 1024;
  unsigned maxPoolThreads = 32;
  /// Connections one remote host may hold at once (connection_guard.hpp);
  /// 0: no limit. This host's own clients are bounded by the threads above.
  unsigned maxConnectionsPerHost = 64;
  std::chrono::milliseconds rebindEvery{2000};
};

/// Initialises an ORB with `config` (one per process). Throws
/// fv::InvalidInput for a malformed naming or endpoint string, a plain
/// endpoint with TLS (callers without a certificate would get in there) or
/// an SSL one without, and TLS files that are not right.
CORBA::ORB_ptr initOrb(const OrbConfig& config, const char* programName);

/// The naming context path of a skill: {root, "Vision", skill}; the World
/// Model is {root, "WorldModel"}.
std::vector<std::string> skillPath(const std::string& root, const std::string& skill);
std::vector<std::string> worldModelPath(const std::string& root);
/// "FRIEND/Vision/ClosedLoopSegment"
std::string joinPath(const std::vector<std::string>& path);

/// Binds `object` under `path`, creating the contexts along it and
/// replacing a stale leaf (rebind).
void bindPath(CosNaming::NamingContext_ptr root, const std::vector<std::string>& path, CORBA::Object_ptr object);

/// Resolves `path` in the naming service of `orb`. Throws fv::NotFound with
/// the path when it is not bound, fv::RuntimeFailure when the naming
/// service does not answer.
CORBA::Object_ptr resolvePath(CORBA::ORB_ptr orb, const std::vector<std::string>& path);

/// The naming service's root context; fv::RuntimeFailure when unreachable.
CosNaming::NamingContext_ptr namingRoot(CORBA::ORB_ptr orb);

/// Serves objects: activates servants on a PERSISTENT/USER_ID POA, binds
/// them, re-binds them every `rebindEvery` in a thread of its own.
class Server {
 public:
  Server(CORBA::ORB_ptr orb, const OrbConfig& config);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Activates `servant` (the Server does not own it) under the object id
  /// `id` and binds it at `path`; its object reference (the caller owns it).
  CORBA::Object_ptr serve(PortableServer::Servant servant, const std::string& id, const std::vector<std::string>& path);
  /// Binds everything once now (throws if the naming service is down), then
  /// keeps re-binding in the background.
  void publish();
  /// Runs the ORB until shutdown() or SIGTERM/SIGINT (see runUntilSignal).
  void stopRebinding();

 private:
  void rebindAll();
  CORBA::ORB_var orb_;
  PortableServer::POA_var poa_;
  OrbConfig config_;
  struct Entry { std::vector<std::string> path; CORBA::Object_var object; };
  std::vector<Entry> entries_;
  std::thread rebinder_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
};

/// Blocks SIGINT and SIGTERM in this and every later thread; call before
/// initOrb so no ORB thread takes them.
void blockTerminationSignals();
/// Waits for SIGINT or SIGTERM (blocked first with blockTerminationSignals).
void waitForTerminationSignal();
/// Runs the ORB until SIGINT or SIGTERM, then shuts it down cleanly.
void runUntilSignal(CORBA::ORB_ptr orb);

/// SIGINT and SIGTERM, waited for from the moment this exists (it blocks
/// them first, in this and every later thread). Before serving(orb) a
/// signal ends the process at once with 128 + the signal, saying so on
/// stderr: nothing is served or stored yet, and a start that hangs (a
/// camera, a file OpenCV's reader loops on) must still stop. After, it
/// shuts the ORB down, so that orb->run() returns and the caller stops in
/// order.
class TerminationWatch {
 public:
  explicit TerminationWatch(std::string program);
  ~TerminationWatch();
  TerminationWatch(const TerminationWatch&) = delete;
  TerminationWatch& operator=(const TerminationWatch&) = delete;
  void serving(CORBA::ORB_ptr orb);

 private:
  void watch();
  std::string program_;
  std::mutex mutex_;
  CORBA::ORB_var orb_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace fv::corba
