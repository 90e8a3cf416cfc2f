#include "camera/thread_priority.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

namespace fv {

int aheadOfNeedNice(int nice) { return std::min(kLowestNice, nice + kAheadOfNeedNice); }

bool runThisThreadAheadOfNeed() {
  // On Linux, PRIO_PROCESS with a thread id reads and sets that one
  // thread's nice value (setpriority(2), "Bugs": threads do not share it).
  const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
  errno = 0;
  const int now = ::getpriority(PRIO_PROCESS, tid);
  if (now == -1 && errno != 0) return false;
  return ::setpriority(PRIO_PROCESS, tid, aheadOfNeedNice(now)) == 0;
}

}  // namespace fv
