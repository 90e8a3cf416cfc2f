#pragma once
// Processes this program starts and stops itself: a private omniNames on a
// free loopback port with a data folder of its own, and friend-vision skill
// servers (`friend-vision demo`, and the integration tests). Each child is
// stopped by its pid (SIGTERM, then SIGKILL after 5 s) and reaped, never by
// name; children also die with their parent (PR_SET_PDEATHSIG).
#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fv {

/// A free TCP port on 127.0.0.1 (bound and released; the caller binds it
/// right after, so a race with another process is unlikely but possible).
int freeLoopbackPort();

/// Whether a TCP connection to host:port is accepted now.
bool canConnect(const std::string& host, int port);

class ChildProcess {
 public:
  ChildProcess() = default;
  /// Starts argv[0] with `argv`; its stdout is readable through readLine().
  explicit ChildProcess(const std::vector<std::string>& argv, const std::string& stderrFile = "/dev/null");
  ChildProcess(ChildProcess&& o) noexcept { *this = std::move(o); }
  ChildProcess& operator=(ChildProcess&& o) noexcept;
  ~ChildProcess() { stop(); }

  pid_t pid() const { return pid_; }
  /// Whether it still runs; an exited child is reaped here and its exit
  /// code kept for waitForExit().
  bool running();

  /// The exit code (-1 when killed by a signal), or nothing after `timeout`.
  std::optional<int> waitForExit(std::chrono::milliseconds timeout);

  /// The next line of stdout, or "" after `timeout` or at end of output.
  std::string readLine(std::chrono::milliseconds timeout);

  /// Waits for a line starting with `prefix`; returns it, or "" on timeout.
  std::string waitForLine(const std::string& prefix, std::chrono::milliseconds timeout);

  /// Every child started and not stopped yet, for a signal handler that
  /// must stop them all (kill() is async-signal-safe).
  static std::vector<pid_t>& started();

  /// Sends `signal` and reaps the child; SIGKILL if it is still there after 5 s.
  void stop(int signal = SIGTERM);
  /// Freezes the child (a hung server) or lets it go on.
  void pause();
  void resume();

 private:
  void reaped(int status);

  pid_t pid_ = -1;
  int stdout_ = -1;
  int exitCode_ = -1;
  std::string buffer_;
};

/// A private omniNames on 127.0.0.1:port with its own data folder.
class NamingService {
 public:
  explicit NamingService(const std::filesystem::path& dataDir, int port = freeLoopbackPort());
  int port() const { return port_; }
  std::string address() const { return "corbaname::127.0.0.1:" + std::to_string(port_); }
  /// Stops it (its data stays) and starts it again on the same port.
  void restart();
  /// Stops it and starts an empty one on the same port, as after a crash
  /// that lost its data: every binding is gone.
  void restartEmpty(const std::filesystem::path& newDataDir);
  /// Stops it with `signal` (SIGKILL: a crash); its data stays for restart().
  void stop(int signal = SIGTERM) { process_.stop(signal); }

 private:
  void start(bool first);
  std::filesystem::path dir_;
  int port_;
  ChildProcess process_;
};

}  // namespace fv
