#include "idl/corba/orb_runtime.hpp"

#include <pthread.h>
#include <sys/resource.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>

#include <memory>
#include <string>
#include <utility>

#include "base/errors.hpp"
#include "idl/corba/connection_guard.hpp"

namespace fv::corba {
namespace {

CosNaming::Name toName(const std::vector<std::string>& path, std::size_t count) {
  CosNaming::Name name;
  name.length(static_cast<CORBA::ULong>(count));
  for (std::size_t k = 0; k < count; ++k) {
    name[k].id = path[k].c_str();
    name[k].kind = "";
  }
  return name;
}

void requirePrefix(const std::string& value, const std::string& prefix, const char* what) {
  if (value.rfind(prefix, 0) != 0)
    throw InvalidInput(std::string(what) + " '" + value + "' must start with " + prefix);
}

/// Runs a naming-service call, again after a short pause when it fails on
/// the connection: a naming service that restarted leaves a dead connection
/// behind, the first call on it fails at once and the next one reconnects.
template <class Call>
auto retryOnDeadConnection(Call&& call) -> decltype(call()) {
  constexpr int kAttempts = 3;
  for (int attempt = 1;; ++attempt) {
    try {
      return call();
    } catch (const CORBA::TRANSIENT&) {
      if (attempt == kAttempts) throw;
    } catch (const CORBA::COMM_FAILURE&) {
      if (attempt == kAttempts) throw;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100 * attempt));
  }
}

}  // namespace

namespace {

/// The endpoint `config` listens on (see OrbConfig::endpoint).
std::string listenEndpoint(const OrbConfig& config) {
  if (!config.endpoint.empty()) return config.endpoint;
  return config.tls.enabled() ? "giop:ssl:127.0.0.1:" : "giop:tcp:127.0.0.1:";
}

/// With TLS the only endpoint is an SSL one: a second, plain one would
/// take any caller, certificate or not.
void requireTransportOfTls(const std::string& endpoint, const TlsConfig& tls) {
  requirePrefix(endpoint, "giop:", "endpoint");
  const bool ssl = endpoint.rfind("giop:ssl:", 0) == 0;
  if (tls.enabled() && !ssl)
    throw InvalidInput("endpoint '" + endpoint + "' is not SSL: with --tls-ca a server listens on giop:ssl:HOST:PORT only");
  if (!tls.enabled() && ssl)
    throw InvalidInput("endpoint '" + endpoint + "' is SSL: give --tls-ca and --tls-cert (docs/operations.md, Who may call)");
}

using Options = std::vector<std::pair<std::string, std::string>>;

Options orbOptions(const OrbConfig& config, const std::string& endpoint) {
  // Threads are bounded: a thread per connection up to the limit, then a
  // pool (omniORB switches when the connections pass the upper limit and
  // back below the lower one), so 2000 connections do not make 2000
  // threads. Incoming connections idle for 5 s are closed (checked every
  // second): a connection that sent half a request and no more holds its
  // thread until then (omniORB has no deadline for a request's header).
  // With 64 threads, 200 of them opened again as fast as they were closed
  // kept every new client waiting past its timeout (slowloris, issue 23);
  // with 1024 each blocks only its own thread, and a remote host may hold
  // maxConnectionsPerHost of them (connection_guard.hpp). Every ORB of ours
  // closes its own idle outgoing connections sooner (3 s), so that a
  // client never sends on a connection the server is closing; it opens
  // another at its next call.
  Options options{{"endPoint", endpoint},
                  {"giopMaxMsgSize", std::to_string(config.maxMessageBytes)},
                  {"clientCallTimeOutPeriod", std::to_string(config.callTimeoutMs)},
                  // A dead host should fail a call, not hang it.
                  {"clientConnectTimeOutPeriod", "3000"},
                  {"threadPerConnectionUpperLimit", std::to_string(config.maxConnectionThreads)},
                  {"threadPerConnectionLowerLimit", std::to_string(config.maxConnectionThreads * 3 / 4)},
                  {"maxServerThreadPoolSize", std::to_string(config.maxPoolThreads)},
                  {"inConScanPeriod", "5"},
                  {"outConScanPeriod", "3"},
                  {"scanGranularity", "1"}};
  if (!config.naming.empty()) options.emplace_back("InitRef", "NameService=" + config.naming);
  if (config.tls.enabled())
    for (auto& rule : tlsOrbOptions(config.naming)) options.push_back(std::move(rule));
  return options;
}

/// Raises this process's soft limit of open files (Debian's is 1024) to
/// fit a connection for each connection thread and as many again for the
/// pool, files and outgoing connections, within the hard limit.
void allowDescriptorsFor(unsigned connectionThreads) {
  rlimit files{};
  if (::getrlimit(RLIMIT_NOFILE, &files) != 0) return;
  const rlim_t wanted = std::min<rlim_t>(files.rlim_max, rlim_t{connectionThreads} * 2 + 256);
  if (files.rlim_cur >= wanted) return;
  files.rlim_cur = wanted;
  ::setrlimit(RLIMIT_NOFILE, &files);
}

}  // namespace

CORBA::ORB_ptr initOrb(const OrbConfig& config, const char* programName) {
  if (!config.naming.empty()) requirePrefix(config.naming, "corbaname::", "naming service address");
  const std::string endpoint = listenEndpoint(config);
  requireTransportOfTls(endpoint, config.tls);
  configureTls(config.tls);
  const Options options = orbOptions(config, endpoint);
  allowDescriptorsFor(config.maxConnectionThreads);
  // ORB_init's table of {name, value}, ending in {nullptr, nullptr}.
  std::unique_ptr<const char* [][2]> table(new const char* [options.size() + 1][2]);
  for (std::size_t k = 0; k < options.size(); ++k) {
    table[k][0] = options[k].first.c_str();
    table[k][1] = options[k].second.c_str();
  }
  table[options.size()][0] = table[options.size()][1] = nullptr;
  int argc = 1;
  char* argv[] = {const_cast<char*>(programName), nullptr};
  try {
    CORBA::ORB_ptr orb = CORBA::ORB_init(argc, argv, "omniORB4", table.get());
    limitConnectionsPerHost(config.maxConnectionsPerHost);
    return orb;
  } catch (const CORBA::INITIALIZE& e) {
    throw InvalidInput("cannot start the ORB with endpoint '" + endpoint + "' and naming service '" +
                       config.naming + "': " + e._name());
  }
}

std::vector<std::string> skillPath(const std::string& root, const std::string& skill) {
  return {root, "Vision", skill};
}

std::vector<std::string> worldModelPath(const std::string& root) { return {root, "WorldModel"}; }

std::string joinPath(const std::vector<std::string>& path) {
  std::string out;
  for (const std::string& part : path) out += (out.empty() ? "" : "/") + part;
  return out;
}

CosNaming::NamingContext_ptr namingRoot(CORBA::ORB_ptr orb) {
  try {
    CORBA::Object_var object = orb->resolve_initial_references("NameService");
    CosNaming::NamingContext_var context =
        retryOnDeadConnection([&] { return CosNaming::NamingContext::_narrow(object); });
    if (CORBA::is_nil(context)) throw RuntimeFailure("the NameService reference is not a naming context");
    return context._retn();
  } catch (const CORBA::ORB::InvalidName&) {
    throw InvalidInput("no naming service configured: give --naming corbaname::HOST:PORT");
  } catch (const CORBA::SystemException& e) {
    throw RuntimeFailure(std::string("the naming service does not answer (") + e._name() + ")");
  }
}

void bindPath(CosNaming::NamingContext_ptr root, const std::vector<std::string>& path, CORBA::Object_ptr object) {
  CosNaming::NamingContext_var context = CosNaming::NamingContext::_duplicate(root);
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const CosNaming::Name step = toName({path[k]}, 1);
    try {
      context = context->bind_new_context(step);
    } catch (const CosNaming::NamingContext::AlreadyBound&) {
      CORBA::Object_var existing = context->resolve(step);
      context = CosNaming::NamingContext::_narrow(existing);
      if (CORBA::is_nil(context))
        throw RuntimeFailure("'" + path[k] + "' is bound in the naming service, but not as a context");
    }
  }
  context->rebind(toName({path.back()}, 1), object);
}

CORBA::Object_ptr resolvePath(CORBA::ORB_ptr orb, const std::vector<std::string>& path) {
  CosNaming::NamingContext_var root = namingRoot(orb);
  try {
    return retryOnDeadConnection([&] { return root->resolve(toName(path, path.size())); });
  } catch (const CosNaming::NamingContext::NotFound&) {
    throw NotFound(joinPath(path) + " is not bound in the naming service");
  } catch (const CORBA::SystemException& e) {
    throw RuntimeFailure("the naming service does not answer while resolving " + joinPath(path) + " (" +
                         e._name() + ")");
  }
}

Server::Server(CORBA::ORB_ptr orb, const OrbConfig& config) : orb_(CORBA::ORB::_duplicate(orb)), config_(config) {
  CORBA::Object_var object = orb_->resolve_initial_references("RootPOA");
  PortableServer::POA_var root = PortableServer::POA::_narrow(object);
  CORBA::PolicyList policies;
  policies.length(2);
  policies[0] = root->create_lifespan_policy(PortableServer::PERSISTENT);
  policies[1] = root->create_id_assignment_policy(PortableServer::USER_ID);
  PortableServer::POAManager_var manager = root->the_POAManager();
  poa_ = root->create_POA("FriendVision", manager, policies);
  for (CORBA::ULong k = 0; k < policies.length(); ++k) policies[k]->destroy();
  manager->activate();
}

Server::~Server() { stopRebinding(); }

CORBA::Object_ptr Server::serve(PortableServer::Servant servant, const std::string& id,
                                const std::vector<std::string>& path) {
  PortableServer::ObjectId_var oid = PortableServer::string_to_ObjectId(id.c_str());
  poa_->activate_object_with_id(oid, servant);
  entries_.push_back({path, poa_->id_to_reference(oid)});
  return CORBA::Object::_duplicate(entries_.back().object.in());
}

void Server::rebindAll() {
  CosNaming::NamingContext_var root = namingRoot(orb_);
  // The first call after the naming service restarted fails at once on
  // the dead connection; retried here, a restarted (empty) naming service
  // is filled again at the next period instead of the one after.
  for (const Entry& e : entries_) retryOnDeadConnection([&] {
      bindPath(root, e.path, e.object);
      return true;
    });
}

void Server::publish() {
  rebindAll();
  rebinder_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, config_.rebindEvery, [this] { return stopping_; })) {
      lock.unlock();
      try {
        rebindAll();
      } catch (...) {
        // The naming service is down or restarting: try again next period.
      }
      lock.lock();
    }
  });
}

void Server::stopRebinding() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (rebinder_.joinable()) rebinder_.join();
}

namespace {

sigset_t terminationSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

void blockTerminationSignals() {
  const sigset_t set = terminationSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

void waitForTerminationSignal() {
  const sigset_t set = terminationSignals();
  int signal = 0;
  sigwait(&set, &signal);
}

TerminationWatch::TerminationWatch(std::string program) : program_(std::move(program)) {
  blockTerminationSignals();  // before the thread: it inherits the mask sigwait needs
  thread_ = std::thread([this] { watch(); });
}

TerminationWatch::~TerminationWatch() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  // No signal came (the start failed, or the ORB stopped otherwise): wake
  // the watcher with one of its own, which it now ignores.
  pthread_kill(thread_.native_handle(), SIGTERM);
  thread_.join();
}

void TerminationWatch::serving(CORBA::ORB_ptr orb) {
  std::lock_guard<std::mutex> lock(mutex_);
  orb_ = CORBA::ORB::_duplicate(orb);
}

void TerminationWatch::watch() {
  const sigset_t set = terminationSignals();
  int signal = 0;
  sigwait(&set, &signal);
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) return;
  if (CORBA::is_nil(orb_)) {
    const std::string said = program_ + ": stopped by signal " + std::to_string(signal) + " while starting\n";
    [[maybe_unused]] const ssize_t written = ::write(2, said.data(), said.size());
    std::_Exit(128 + signal);
  }
  orb_->shutdown(false);
}

void runUntilSignal(CORBA::ORB_ptr orb) {
  CORBA::ORB_var keep = CORBA::ORB::_duplicate(orb);
  std::thread waiter([keep] {
    waitForTerminationSignal();
    keep->shutdown(false);
  });
  orb->run();
  // run() returned: either the signal came, or something else shut the ORB
  // down; wake the waiter in the second case so it can be joined.
  pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
}

}  // namespace fv::corba
