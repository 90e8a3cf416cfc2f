#pragma once
// Processes this program starts and stops itself: a private omniNames on a
// free loopback port with a data folder of its own, and friend-vision skill
// servers (`friend-vision demo`, and the integration tests). Each child is
// stopped by its pid (SIGTERM, then SIGKILL after 5 s) and reaped, never by
// name; children also die with their parent (PR_SET_PDEATHSIG).
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace fv {

/// A free TCP port on 127.0.0.1 (bound and released; the caller binds it
/// right after, so a race with another process is unlikely but possible).
inline int freeLoopbackPort() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(s);
  return ntohs(a.sin_port);
}

inline bool canConnect(const std::string& host, int port) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  ::inet_pton(AF_INET, host.c_str(), &a.sin_addr);
  const bool ok = ::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

class ChildProcess {
 public:
  ChildProcess() = default;
  /// Starts argv[0] with `argv`; its stdout is readable through readLine().
  explicit ChildProcess(const std::vector<std::string>& argv, const std::string& stderrFile = "/dev/null") {
    int out[2];
    if (::pipe(out) != 0) throw std::runtime_error("pipe failed");
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ > 0) started().push_back(pid_);
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      ::dup2(out[1], STDOUT_FILENO);
      const int err = ::open(stderrFile.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (err >= 0) ::dup2(err, STDERR_FILENO);
      ::close(out[0]);
      ::close(out[1]);
      // Signals blocked by the test's ORB setup must not stay blocked here.
      sigset_t none;
      sigemptyset(&none);
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      ::_exit(127);
    }
    ::close(out[1]);
    stdout_ = out[0];
  }
  ChildProcess(ChildProcess&& o) noexcept { *this = std::move(o); }
  ChildProcess& operator=(ChildProcess&& o) noexcept {
    stop();
    pid_ = o.pid_;
    stdout_ = o.stdout_;
    exitCode_ = o.exitCode_;
    buffer_ = std::move(o.buffer_);
    o.pid_ = -1;
    o.stdout_ = -1;
    return *this;
  }
  ~ChildProcess() { stop(); }

  pid_t pid() const { return pid_; }
  /// Whether it still runs; an exited child is reaped here and its exit
  /// code kept for waitForExit().
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) reaped(status);
    return r == 0;
  }

  /// The exit code (-1 when killed by a signal), or nothing after `timeout`.
  std::optional<int> waitForExit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (pid_ > 0) return std::nullopt;
    return exitCode_;
  }

  /// The next line of stdout, or "" after `timeout` or at end of output.
  std::string readLine(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      const auto nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0 || stdout_ < 0) return "";
      pollfd p{stdout_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return "";
      char chunk[512];
      const ssize_t n = ::read(stdout_, chunk, sizeof chunk);
      if (n <= 0) return "";
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  /// Waits for a line starting with `prefix`; returns it, or "" on timeout.
  std::string waitForLine(const std::string& prefix, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      const std::string line = readLine(std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now()));
      if (line.rfind(prefix, 0) == 0) return line;
      if (line.empty() && !running()) return "";
    }
    return "";
  }

  /// Every child started and not stopped yet, for a signal handler that
  /// must stop them all (kill() is async-signal-safe).
  static std::vector<pid_t>& started() {
    static std::vector<pid_t> pids;
    return pids;
  }

  /// Sends `signal` and reaps the child; SIGKILL if it is still there after 5 s.
  void stop(int signal = SIGTERM) {
    if (pid_ > 0) {
      auto& pids = started();
      pids.erase(std::remove(pids.begin(), pids.end(), pid_), pids.end());
      ::kill(pid_, signal);
      for (int k = 0; k < 500; ++k) {
        if (::waitpid(pid_, nullptr, WNOHANG) == pid_) { pid_ = -1; break; }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      if (pid_ > 0) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
        pid_ = -1;
      }
    }
    if (stdout_ >= 0) { ::close(stdout_); stdout_ = -1; }
  }
  /// Freezes the child (a hung server) or lets it go on.
  void pause() { ::kill(pid_, SIGSTOP); }
  void resume() { ::kill(pid_, SIGCONT); }

 private:
  void reaped(int status) {
    auto& pids = started();
    pids.erase(std::remove(pids.begin(), pids.end(), pid_), pids.end());
    exitCode_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
  }

  pid_t pid_ = -1;
  int stdout_ = -1;
  int exitCode_ = -1;
  std::string buffer_;
};

/// A private omniNames on 127.0.0.1:port with its own data folder.
class NamingService {
 public:
  explicit NamingService(const std::filesystem::path& dataDir, int port = freeLoopbackPort())
      : dir_(dataDir), port_(port) {
    std::filesystem::create_directories(dir_);
    start(true);
  }
  int port() const { return port_; }
  std::string address() const { return "corbaname::127.0.0.1:" + std::to_string(port_); }
  /// Stops it (its data stays) and starts it again on the same port.
  void restart() {
    process_.stop();
    start(false);
  }
  /// Stops it and starts an empty one on the same port, as after a crash
  /// that lost its data: every binding is gone.
  void restartEmpty(const std::filesystem::path& newDataDir) {
    process_.stop();
    dir_ = newDataDir;
    std::filesystem::create_directories(dir_);
    start(true);
  }
  /// Stops it with `signal` (SIGKILL: a crash); its data stays for restart().
  void stop(int signal = SIGTERM) { process_.stop(signal); }

 private:
  void start(bool first) {
    std::vector<std::string> argv{"omniNames"};
    if (first) argv.insert(argv.end(), {"-start", std::to_string(port_)});
    argv.insert(argv.end(), {"-datadir", dir_.string(), "-errlog", (dir_ / "err.log").string(), "-ORBendPoint",
                             "giop:tcp:127.0.0.1:" + std::to_string(port_)});
    process_ = ChildProcess(argv);
    for (int k = 0; k < 500 && !canConnect("127.0.0.1", port_); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!canConnect("127.0.0.1", port_)) throw std::runtime_error("omniNames did not start on port " + std::to_string(port_));
  }
  std::filesystem::path dir_;
  int port_;
  ChildProcess process_;
};

}  // namespace fv
