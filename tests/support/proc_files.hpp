#pragma once
// Reading a file under /proc of a process or thread that may end while it
// is read, and what a process has waiting on its sockets. The kernel then answers the read with ESRCH, which std::ifstream
// turns into an exception ("basic_filebuf::underflow error reading the
// file: No such process"); a process that ended is simply not there.
#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <system_error>

namespace fv::test {

/// The whole file at `path`, or "" when it cannot be opened or read
/// because its process or thread has ended.
inline std::string readProcFileOrEmpty(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return "";
  std::string text;
  char chunk[4096];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n <= 0) {
      if (n < 0) text.clear();  // ended while read: nothing half-read
      break;
    }
    text.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

/// The bytes that have reached the TCP sockets of process `pid` and that
/// it has not read yet (the receive queues of /proc/net/tcp and tcp6, of
/// the sockets among its file descriptors): a request sent to a stopped
/// server waits there, which tells a test that it has arrived.
inline std::size_t bytesWaitingForProcess(pid_t pid) {
  std::set<std::string> inodes;
  std::error_code ignored;
  const std::string fds = "/proc/" + std::to_string(pid) + "/fd";
  for (const auto& fd : std::filesystem::directory_iterator(fds, ignored)) {
    const std::string target = std::filesystem::read_symlink(fd.path(), ignored).string();
    if (target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::size_t waiting = 0;
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::istringstream lines(readProcFileOrEmpty(table));
    std::string line;
    std::getline(lines, line);  // the header
    while (std::getline(lines, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
      if (!(fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >> timeout >> inode))
        continue;
      if (!inodes.count(inode)) continue;
      const std::size_t colon = queues.find(':');
      if (colon != std::string::npos) waiting += std::stoul(queues.substr(colon + 1), nullptr, 16);
    }
  }
  return waiting;
}

/// A process's memory and threads, from /proc/PID/status (zero when it
/// has ended): for the tests and benchmarks that watch a real serve.
struct ProcessStatus {
  double rssMiB = 0, hwmMiB = 0;  ///< VmRSS, and its peak VmHWM
  int threads = 0;
};

inline ProcessStatus processStatus(pid_t pid) {
  ProcessStatus s;
  std::istringstream status(readProcFileOrEmpty("/proc/" + std::to_string(pid) + "/status"));
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) s.rssMiB = std::stod(line.substr(6)) / 1024.0;
    if (line.rfind("VmHWM:", 0) == 0) s.hwmMiB = std::stod(line.substr(6)) / 1024.0;
    if (line.rfind("Threads:", 0) == 0) s.threads = std::stoi(line.substr(8));
  }
  return s;
}

}  // namespace fv::test
