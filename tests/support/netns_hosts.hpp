#pragma once
// Test hosts made of Linux network namespaces: each host is a namespace
// with lo up and one veth interface `eth0` whose peer is a port of a bridge
// `br0` in a 'switch' namespace of the test's own. Every interface lives in
// a namespace this helper made (none in the machine's own namespace), the
// addresses are from the benchmarking range 198.18.0.0/15 and no namespace
// has a default route, so nothing can leave the test's network.
// Needs root and iproute2 (`ip netns`). Namespace names carry the pid, so
// parallel runs do not collide; remove() (and the destructor) deletes them.
#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "client/processes/local_processes.hpp"

namespace fv::test {

struct ShellResult {
  int code = -1;
  std::string output;  // stdout and stderr together
};

/// Runs `command` in /bin/sh, capturing its output (stderr included).
inline ShellResult shell(const std::string& command) {
  ShellResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class TestNetwork {
 public:
  struct Host {
    std::string role;       ///< "naming", "skills", ...
    std::string address;    ///< e.g. 198.18.0.1
    std::string namespace_; ///< e.g. fv-xhost-1234-naming
  };

  /// `prefix` names the namespaces (`<prefix>-<role>`, `<prefix>-switch`).
  explicit TestNetwork(std::string prefix) : prefix_(std::move(prefix)) {}
  TestNetwork(const TestNetwork&) = delete;
  TestNetwork& operator=(const TestNetwork&) = delete;
  ~TestNetwork() { remove(); }

  /// Why network namespaces cannot be used here, or "" when they can.
  static std::string unavailableReason() {
    if (::geteuid() != 0) return "needs root to create network namespaces (ip netns add)";
    if (shell("ip -V").code != 0) return "iproute2's `ip` is not installed";
    // Root in a container may still lack CAP_SYS_ADMIN or a writable /run/netns.
    const std::string probe = "fv-probe-" + std::to_string(::getpid());
    const ShellResult r = shell("ip netns add " + probe);
    if (r.code != 0) return "ip netns add failed: " + r.output;
    shell("ip netns del " + probe);
    return "";
  }

  /// Makes the switch and one host per (role, address), all on a /24 of
  /// 198.18.0.0/15. Throws with ip's message when a step fails.
  void create(const std::vector<std::pair<std::string, std::string>>& hosts) {
    const std::string sw = prefix_ + "-switch";
    addNamespace(sw);
    ip("-n " + sw + " link add br0 type bridge");
    ip("-n " + sw + " link set br0 up");
    int port = 0;
    for (const auto& [role, address] : hosts) {
      if (address.rfind("198.18.", 0) != 0 && address.rfind("198.19.", 0) != 0)
        throw std::invalid_argument("test hosts take addresses from 198.18.0.0/15 only, not " + address);
      const std::string ns = prefix_ + "-" + role;
      const std::string p = "p" + std::to_string(++port);
      addNamespace(ns);
      // Both ends are created straight inside namespaces of ours.
      ip("-n " + sw + " link add " + p + " type veth peer name eth0 netns " + ns);
      ip("-n " + sw + " link set " + p + " master br0");
      ip("-n " + sw + " link set " + p + " up");
      ip("-n " + ns + " addr add " + address + "/24 dev eth0");
      ip("-n " + ns + " link set eth0 up");
      hosts_.push_back({role, address, ns});
    }
  }

  const Host& host(const std::string& role) const {
    for (const auto& h : hosts_)
      if (h.role == role) return h;
    throw std::invalid_argument("no test host " + role);
  }

  /// `argv` prefixed so that it runs on `role`'s host (ip netns exec execs
  /// the command, so a ChildProcess's pid is the command's own).
  std::vector<std::string> on(const std::string& role, std::vector<std::string> argv) const {
    argv.insert(argv.begin(), {"ip", "netns", "exec", host(role).namespace_});
    return argv;
  }
  /// A shell command line run on `role`'s host.
  std::string onShell(const std::string& role, const std::string& command) const {
    return "ip netns exec " + host(role).namespace_ + " " + command;
  }

  /// Whether a TCP connect from inside `role`'s namespace to host:port
  /// succeeds (setns on a thread of its own: it changes only that thread).
  bool canConnectFrom(const std::string& role, const std::string& address, int port) const {
    const std::string file = "/run/netns/" + host(role).namespace_;
    bool ok = false;
    std::thread([&] {
      const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0) return;
      if (::setns(fd, CLONE_NEWNET) == 0) ok = canConnect(address, port);
      ::close(fd);
    }).join();
    return ok;
  }

  /// Deletes every namespace made (their veth pairs and the bridge go with
  /// them). Stop the processes inside first: a namespace lives on while a
  /// process is in it.
  void remove() {
    for (auto it = made_.rbegin(); it != made_.rend(); ++it) shell("ip netns del " + *it);
    made_.clear();
    hosts_.clear();
  }
  const std::vector<std::string>& namespaces() const { return made_; }

 private:
  void addNamespace(const std::string& ns) {
    // A namespace of this name is a leftover of a killed run with our pid.
    if (shell("ip netns list | grep -qw '^" + ns + "'").code == 0) shell("ip netns del " + ns);
    ip("netns add " + ns);
    made_.push_back(ns);
    ip("-n " + ns + " link set lo up");
  }
  static void ip(const std::string& args) {
    const ShellResult r = shell("ip " + args);
    if (r.code != 0) throw std::runtime_error("ip " + args + ": " + r.output);
  }

  std::string prefix_;
  std::vector<std::string> made_;
  std::vector<Host> hosts_;
};

}  // namespace fv::test
