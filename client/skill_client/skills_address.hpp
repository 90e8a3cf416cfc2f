#pragma once
// Where a client finds its skills and how it heals: the one policy of
// every client of the naming service (run, ask, click, evaluate --naming,
// scene export --naming, the web HMI), docs/operations.md, Faults.
#include <chrono>
#include <string>
#include <vector>

#include "idl/corba/tls_transport.hpp"

namespace fv {

/// How long a call's connection faults (a server or the naming service
/// down or restarting) are retried after its first one, besides its
/// attempts: long enough for a killed server to be started again (READY in
/// 1-2 s) or a naming service restarted empty to be bound again (servers
/// rebind every 2 s), with room for a loaded machine.
constexpr std::chrono::seconds kHealWithin{30};

struct SkillsAddress {
  std::string naming;           ///< corbaname::HOST:PORT
  std::string root = "FRIEND";  ///< the naming service's first context
  corba::TlsConfig tls;         ///< empty: plain TCP
  std::chrono::milliseconds healWithin = kHealWithin;
  /// The servers it trusts, "HOST" or "HOST:PORT" (server_allow_list.hpp);
  /// empty: any the naming service names.
  std::vector<std::string> allowedServers;
};

}  // namespace fv
