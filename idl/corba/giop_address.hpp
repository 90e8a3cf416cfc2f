#pragma once
// The addresses omniORB names a connection's two ends by ("giop:tcp:
// 198.18.0.3:40112", "giop:ssl:[fe80::1]:7001", "giop:unix:/tmp/..."):
// their host and port, and whether a peer runs on this host. One reading
// for the servants' callers (caller_identity) and the connection guard.
#include <string>

namespace fv::corba {

struct GiopAddress {
  std::string host;  ///< "198.18.0.3"; an IPv6 host keeps its brackets, "[::1]"
  int port = 0;
};

/// The host and port of a giop:tcp: or giop:ssl: address; false for
/// another transport or a malformed one.
bool parseGiopAddress(const std::string& address, GiopAddress& out);

/// Whether `peer` is a connection from this host: over a Unix socket, from
/// a loopback address, or from the very host of this end `own` (a client
/// of this host that reached one of its other addresses). An empty peer
/// is a call in process.
bool isOnThisHost(const std::string& peer, const std::string& own);

}  // namespace fv::corba
