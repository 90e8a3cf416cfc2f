#include "camera/thread_priority.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace fv {

bool runThisThreadAheadOfNeed() {
  // On Linux, PRIO_PROCESS with a thread id sets that one thread's nice
  // value (setpriority(2), "Bugs": threads do not share it).
  const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
  return ::setpriority(PRIO_PROCESS, tid, kAheadOfNeedNice) == 0;
}

}  // namespace fv
