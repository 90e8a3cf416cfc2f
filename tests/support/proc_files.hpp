#pragma once
// Reading a file under /proc of a process or thread that may end while it
// is read. The kernel then answers the read with ESRCH, which std::ifstream
// turns into an exception ("basic_filebuf::underflow error reading the
// file: No such process"); a process that ended is simply not there.
#include <fcntl.h>
#include <unistd.h>

#include <string>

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

}  // namespace fv::test
