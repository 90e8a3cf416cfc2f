#include "idl/corba/connection_guard.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <vector>

#include <omniORB4/CORBA.h>
#include <omniORB4/omniInterceptors.h>

#include "idl/corba/giop_address.hpp"

namespace fv::corba {
namespace {

std::atomic<unsigned> limit{0};

/// "[::ffff:198.18.0.3]" and "198.18.0.3" alike: brackets and the IPv4
/// mapping taken off, so that either family's reading compares.
std::string plainHost(std::string host) {
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host.rfind("::ffff:", 0) == 0 && host.find('.') != std::string::npos) host = host.substr(7);
  return host;
}

/// The host and port of a socket address; false for another family.
bool readAddress(const sockaddr_storage& a, std::string& host, int& port) {
  char text[INET6_ADDRSTRLEN] = {};
  if (a.ss_family == AF_INET) {
    const auto& v4 = reinterpret_cast<const sockaddr_in&>(a);
    inet_ntop(AF_INET, &v4.sin_addr, text, sizeof text);
    port = ntohs(v4.sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto& v6 = reinterpret_cast<const sockaddr_in6&>(a);
    inet_ntop(AF_INET6, &v6.sin6_addr, text, sizeof text);
    port = ntohs(v6.sin6_port);
  } else {
    return false;
  }
  host = plainHost(text);
  return true;
}

/// The peer ports of the connections into this process's listening port
/// `localPort` from `host`, read from its open sockets.
std::vector<int> incomingPortsFrom(const std::string& host, int localPort) {
  std::vector<int> ports;
  DIR* fds = ::opendir("/proc/self/fd");
  if (!fds) return ports;
  for (dirent* entry; (entry = ::readdir(fds)) != nullptr;) {
    char* end = nullptr;
    const int fd = static_cast<int>(std::strtol(entry->d_name, &end, 10));
    struct stat st {};
    if (*end != '\0' || fd == ::dirfd(fds) || ::fstat(fd, &st) != 0 || !S_ISSOCK(st.st_mode)) continue;
    sockaddr_storage local{}, remote{};
    socklen_t localSize = sizeof local, remoteSize = sizeof remote;
    std::string localHost, remoteHost;
    int localAt = 0, remoteAt = 0;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &localSize) != 0 ||
        ::getpeername(fd, reinterpret_cast<sockaddr*>(&remote), &remoteSize) != 0)
      continue;  // a listening socket, or not connected
    if (readAddress(local, localHost, localAt) && localAt == localPort && readAddress(remote, remoteHost, remoteAt) &&
        remoteHost == host)
      ports.push_back(remoteAt);
  }
  ::closedir(fds);
  return ports;
}

/// What the guard knows of one host's connections. Reading a process's
/// sockets costs a few system calls each, so they are read only when the
/// count says the host is at its limit, and then at most once a second:
/// 1100 connections from one host, each counted afresh, took seconds of
/// the accepting thread while a good client's connection waited behind
/// them.
///
/// Its refusals are said on standard error at most once in 10 s: a flood
/// of connections must not become a flood of lines.
struct HostConnections {
  int held = 0;  ///< kept: at the last reading, and accepted since
  std::chrono::steady_clock::time_point read{};  ///< of the last reading
  std::set<int> refusedPorts;  ///< refused and maybe not yet closed: not held
  std::chrono::steady_clock::time_point told{};  ///< when its refusals were last said
  unsigned long refusedUntold = 0;                ///< refused since
};
constexpr std::chrono::seconds kReadEvery{1}, kTellEvery{10};

void tellRefused(const std::string& host, HostConnections& h, unsigned perHost,
                 std::chrono::steady_clock::time_point now) {
  ++h.refusedUntold;
  if (h.told != std::chrono::steady_clock::time_point{} && now - h.told < kTellEvery) return;
  std::cerr << "friend-vision: closed " << h.refusedUntold << " connection" << (h.refusedUntold == 1 ? "" : "s")
            << " from " << host << ": it already holds " << perHost << " (the limit of connections from one host)"
            << std::endl;
  h.told = now;
  h.refusedUntold = 0;
}

/// The connections `host` holds into `localPort`, read from this process's
/// sockets. omniORB closes a connection refused here a little later, so
/// its socket may still be open: the ports refused and still open are not
/// counted, and forgotten once closed.
int readHeld(const std::string& host, int localPort, std::set<int>& refusedPorts) {
  std::set<int> stillOpen;
  int held = 0;
  for (const int port : incomingPortsFrom(host, localPort)) {
    if (refusedPorts.count(port) != 0)
      stillOpen.insert(port);
    else
      ++held;
  }
  refusedPorts.swap(stillOpen);
  return held;
}

/// Whether `host` may hold its new connection, from `port`, into
/// `localPort`; when not, the port is remembered as refused and the
/// refusal told.
bool admits(const std::string& host, int port, int localPort, unsigned perHost) {
  static std::mutex mutex;
  static std::map<std::string, HostConnections> hosts;
  std::lock_guard<std::mutex> lock(mutex);
  if (hosts.size() > 1024) hosts.clear();  // bounded, whatever the hosts
  HostConnections& h = hosts[host];
  const auto now = std::chrono::steady_clock::now();
  if (h.held >= static_cast<int>(perHost) && now - h.read >= kReadEvery) {
    h.held = readHeld(host, localPort, h.refusedPorts) - 1;  // the reading holds the new one too
    h.read = now;
  }
  if (h.held < static_cast<int>(perHost)) {
    ++h.held;
    return true;
  }
  if (h.refusedPorts.size() < 65536) h.refusedPorts.insert(port);
  tellRefused(host, h, perHost, now);
  return false;
}

CORBA::Boolean onAccept(omni::omniInterceptors::serverAcceptConnection_T::info_T& info) {
  const unsigned perHost = limit.load();
  const std::string peer = info.peeraddress() ? info.peeraddress() : "";
  const std::string own = info.myaddress() ? info.myaddress() : "";
  GiopAddress from, to;
  if (perHost == 0 || isOnThisHost(peer, own) || !parseGiopAddress(peer, from) || !parseGiopAddress(own, to))
    return true;
  const std::string host = plainHost(from.host);
  if (admits(host, from.port, to.port, perHost)) return true;
  info.reject = 1;
  info.why = "too many connections from one host";
  return true;
}

}  // namespace

void limitConnectionsPerHost(unsigned perHost) {
  static std::once_flag installed;
  limit = perHost;
  std::call_once(installed, [] { omniORB::getInterceptors()->serverAcceptConnection.add(&onAccept); });
}

}  // namespace fv::corba
