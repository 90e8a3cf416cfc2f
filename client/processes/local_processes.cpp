#include "client/processes/local_processes.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace fv {

int freeLoopbackPort() {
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

bool canConnect(const std::string& host, int port) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  ::inet_pton(AF_INET, host.c_str(), &a.sin_addr);
  const bool ok = ::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& stderrFile) {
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

ChildProcess& ChildProcess::operator=(ChildProcess&& o) noexcept {
  stop();
  pid_ = o.pid_;
  stdout_ = o.stdout_;
  exitCode_ = o.exitCode_;
  buffer_ = std::move(o.buffer_);
  o.pid_ = -1;
  o.stdout_ = -1;
  return *this;
}

bool ChildProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) reaped(status);
  return r == 0;
}

std::optional<int> ChildProcess::waitForExit(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (pid_ > 0) return std::nullopt;
  return exitCode_;
}

std::string ChildProcess::readLine(std::chrono::milliseconds timeout) {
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

std::string ChildProcess::waitForLine(const std::string& prefix, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string line = readLine(std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now()));
    if (line.rfind(prefix, 0) == 0) return line;
    if (line.empty() && !running()) return "";
  }
  return "";
}

std::vector<pid_t>& ChildProcess::started() {
  static std::vector<pid_t> pids;
  return pids;
}

void ChildProcess::stop(int signal) {
  if (pid_ > 0) {
    auto& pids = started();
    pids.erase(std::remove(pids.begin(), pids.end(), pid_), pids.end());
    ::kill(pid_, signal);
    for (int k = 0; k < 500; ++k) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  if (stdout_ >= 0) {
    ::close(stdout_);
    stdout_ = -1;
  }
}

void ChildProcess::pause() { ::kill(pid_, SIGSTOP); }
void ChildProcess::resume() { ::kill(pid_, SIGCONT); }

void ChildProcess::reaped(int status) {
  auto& pids = started();
  pids.erase(std::remove(pids.begin(), pids.end(), pid_), pids.end());
  exitCode_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  pid_ = -1;
}

NamingService::NamingService(const std::filesystem::path& dataDir, int port) : dir_(dataDir), port_(port) {
  std::filesystem::create_directories(dir_);
  start(true);
}

void NamingService::restart() {
  process_.stop();
  start(false);
}

void NamingService::restartEmpty(const std::filesystem::path& newDataDir) {
  process_.stop();
  dir_ = newDataDir;
  std::filesystem::create_directories(dir_);
  start(true);
}

void NamingService::start(bool first) {
  std::vector<std::string> argv{"omniNames"};
  if (first) argv.insert(argv.end(), {"-start", std::to_string(port_)});
  argv.insert(argv.end(), {"-datadir", dir_.string(), "-errlog", (dir_ / "err.log").string(), "-ORBendPoint",
                           "giop:tcp:127.0.0.1:" + std::to_string(port_)});
  process_ = ChildProcess(argv);
  for (int k = 0; k < 500 && !canConnect("127.0.0.1", port_); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!canConnect("127.0.0.1", port_))
    throw std::runtime_error("omniNames did not start on port " + std::to_string(port_));
}

}  // namespace fv
