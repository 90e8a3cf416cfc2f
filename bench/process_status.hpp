#pragma once
// A process's memory and threads, read from /proc/PID/status, for the
// benchmarks that watch a real serve.
#include <sys/types.h>

#include <fstream>
#include <string>

namespace fv::bench {

struct ProcessStatus {
  double rssMiB = 0, hwmMiB = 0;  ///< VmRSS, and its peak VmHWM
  int threads = 0;
};

inline ProcessStatus readProcessStatus(pid_t pid) {
  ProcessStatus s;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) s.rssMiB = std::stod(line.substr(6)) / 1024.0;
    if (line.rfind("VmHWM:", 0) == 0) s.hwmMiB = std::stod(line.substr(6)) / 1024.0;
    if (line.rfind("Threads:", 0) == 0) s.threads = std::stoi(line.substr(8));
  }
  return s;
}

}  // namespace fv::bench
