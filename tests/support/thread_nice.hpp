#pragma once
// The nice value of each thread of this process, as the kernel reports it
// (/proc/self/task/<tid>/stat, field 19): what the tests of work done
// ahead of need (camera/thread_priority.hpp) check.
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "camera/thread_priority.hpp"
#include "proc_files.hpp"

namespace fv::test {

/// How many threads of this process run at `nice` now.
inline int threadsAtNice(int nice) {
  int count = 0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    const std::string stat = readProcFileOrEmpty(task.path() / "stat");
    const std::size_t afterName = stat.rfind(')');  // the name may hold spaces
    if (afterName == std::string::npos) continue;   // the thread ended while read
    std::istringstream fields(stat.substr(afterName + 2));
    std::string field;
    for (int k = 3; k < 19 && fields >> field; ++k) {
    }
    int value = 0;
    if (fields >> value && value == nice) ++count;
  }
  return count;
}

/// The calling thread's nice value.
inline int niceOfThisThread() { return ::getpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid))); }

/// How many threads of this process run ahead of need of this thread's
/// priority (runThisThreadAheadOfNeed called on a thread it started).
inline int threadsAheadOfNeed() { return threadsAtNice(aheadOfNeedNice(niceOfThisThread())); }

}  // namespace fv::test
