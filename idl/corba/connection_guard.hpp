#pragma once
// How many connections one remote host may hold into this process's ORB at
// once. A connection that has sent half a request holds a server thread
// until its idle close (5 s); a host that opened connections without end
// would hold every thread the ORB has (slowloris, issue 23). Past the
// limit, a remote host's next connection is closed as soon as it is
// accepted. This host's own clients (loopback, a Unix socket, this host's
// own address) are not limited here: they are bounded by the ORB's
// connection threads (OrbConfig::maxConnectionThreads), and a process on
// the robot's own computer is inside its trust (docs/operations.md,
// Connections that never finish a request).
#include <string>

namespace fv::corba {

/// Installs the guard on the ORB's accept (once per process; a later call
/// changes the limit). 0 lifts it.
void limitConnectionsPerHost(unsigned perHost);

}  // namespace fv::corba
